# Rollout side: policies that drive the sim, the episode runner, the fragment sampler, and
# the worker process that streams fragments to the learner.
add_library(copo_worker STATIC policy.cc episode_runner.cc sampler.cc)
target_link_libraries(copo_worker PUBLIC copo_sim copo_learner)
add_library(copo_worker_service STATIC worker_service.cc)
target_link_libraries(copo_worker_service PUBLIC copo_worker copo_transport copo_logging)
add_executable(copo-worker worker_main.cc)
target_link_libraries(copo-worker PRIVATE copo_worker_service copo_config)
