# The learning algorithms (docs/spec.md 2): no ZeroMQ, no simulator.
add_library(copo_learner STATIC batch.cc gae.cc losses.cc algorithm.cc synthetic_batch.cc
  fragment_codec.cc npz_policy.cc checkpoint.cc batch_assembler.cc thread_pair.cc
  meta_gradient.cc published_lcf.cc)
find_package(Threads REQUIRED)
target_link_libraries(copo_learner PUBLIC copo_common copo_proto copo_setting_ranges Threads::Threads)

# The learner process: the same algorithms behind sockets.
add_library(copo_learner_service STATIC server.cc results_files.cc replay.cc training_success.cc)
target_link_libraries(copo_learner_service PUBLIC copo_learner copo_transport copo_config copo_logging)
add_executable(copo-learner learner_main.cc)
target_link_libraries(copo-learner PRIVATE copo_learner_service copo_config copo_results_lock)
