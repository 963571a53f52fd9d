# Shared by every process: status, rng, hashing, the neural networks, TensorBoard files;
# transport/ (ZeroMQ, CURVE keys) and config/ (trial settings) are libraries of their own.
find_package(Eigen3 CONFIG REQUIRED)
find_library(OPENBLAS_LIB openblas REQUIRED)
find_package(ZLIB REQUIRED)  # .npz members are deflated

add_library(copo_common STATIC
  nn/mlp.cc
  nn/adam.cc
  nn/gaussian.cc
  nn/serialize.cc
  nn/blas_bench.cc
  nn/npz.cc
  tfevents.cc
)
target_include_directories(copo_common PUBLIC ${CMAKE_SOURCE_DIR})
# Adam's square roots never set errno here; without it the loop vectorises (same results:
# sqrtps rounds as sqrtss does).
set_source_files_properties(nn/adam.cc PROPERTIES COMPILE_OPTIONS -fno-math-errno)
# Eigen hands its large products to OpenBLAS's sgemm / sgemv.
target_compile_definitions(copo_common PUBLIC EIGEN_USE_BLAS)
target_link_libraries(copo_common PUBLIC Eigen3::Eigen ${OPENBLAS_LIB} ZLIB::ZLIB copo_proto)

add_subdirectory(logging)
# The results-folder lock (results_lock.h), taken by copo train and by a copo-learner
# started by hand.
add_library(copo_results_lock STATIC results_lock.cc)
target_link_libraries(copo_results_lock PUBLIC copo_common copo_logging)

add_subdirectory(transport)
add_subdirectory(config)
