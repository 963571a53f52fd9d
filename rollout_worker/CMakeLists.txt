# Rollout side: policies that drive the sim and the episode runner (later: the worker
# process that streams fragments to the learner).
add_library(copo_worker STATIC policy.cc episode_runner.cc)
target_link_libraries(copo_worker PUBLIC copo_sim)
