# SPEC 3 metrics of test episodes: per-episode scores, mean and std, text / JSON / CSV.
add_library(copo_evaluation STATIC metrics.cc)
target_link_libraries(copo_evaluation PUBLIC copo_render copo_common)
