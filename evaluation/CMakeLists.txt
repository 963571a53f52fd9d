# docs/spec.md 3 metrics of test episodes: per-episode scores, mean and std, text / JSON / CSV;
# and the published success rates they are compared with.
# data/published_success.csv goes into the binary as text, regenerated when the file changes.
set(published_csv ${CMAKE_SOURCE_DIR}/data/published_success.csv)
set(published_cc ${CMAKE_CURRENT_BINARY_DIR}/published_success_csv.cc)
add_custom_command(OUTPUT ${published_cc}
  COMMAND ${CMAKE_COMMAND} -DIN=${published_csv} -DOUT=${published_cc} -DNAME=kPublishedSuccessCsv
    -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
  DEPENDS ${published_csv} ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
  COMMENT "Embedding data/published_success.csv" VERBATIM)
add_library(copo_evaluation STATIC metrics.cc agent_table.cc published_success.cc ${published_cc})
# Scores come from episode logs (sim/episode_log.h): no Cairo here.
target_link_libraries(copo_evaluation PUBLIC copo_sim copo_common)
