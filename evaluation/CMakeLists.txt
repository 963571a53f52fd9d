# docs/spec.md 3 metrics of test episodes: per-episode scores, mean and std, text / JSON / CSV.
add_library(copo_evaluation STATIC metrics.cc agent_table.cc)
# Scores come from episode logs (sim/episode_log.h): no Cairo here.
target_link_libraries(copo_evaluation PUBLIC copo_sim copo_common)
