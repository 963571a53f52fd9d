# The user-facing `copo` command: every subcommand, and the supervisor of a trial's processes.
add_library(copo_coordinator STATIC commands.cc bench_sim.cc bench_learner.cc process.cc
  trial_runner.cc sweep.cc bench_train.cc experiment.cc transplant.cc launcher.cc shorthands.cc
  cli.cc cli_eval.cc cli_train.cc cli_transplant.cc cli_tools.cc cli_bench.cc)
# Where `copo plot` and `copo experiment` find plot/ and experiments/ when not installed.
target_compile_definitions(copo_coordinator PRIVATE COPO_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
find_package(yaml-cpp REQUIRED)
target_link_libraries(copo_coordinator PUBLIC copo_worker copo_render copo_evaluation copo_learner_service
  copo_config copo_logging yaml-cpp)
add_executable(copo main.cc)
target_link_libraries(copo PRIVATE copo_coordinator)
# `copo --version`: the one version string, from project(copo VERSION ...) at the top.
target_compile_definitions(copo PRIVATE COPO_VERSION="${copo_VERSION}")
target_link_libraries(copo_coordinator PUBLIC copo_results_lock)
