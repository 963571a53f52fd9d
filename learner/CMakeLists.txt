# The learning algorithms (SPEC section 2); later also the learner process.
add_library(copo_learner STATIC batch.cc gae.cc losses.cc algorithm.cc synthetic_batch.cc)
target_link_libraries(copo_learner PUBLIC copo_common copo_proto)
find_package(Threads REQUIRED)
target_link_libraries(copo_learner PUBLIC Threads::Threads)
