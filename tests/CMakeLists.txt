find_package(GTest REQUIRED)
include(GoogleTest)

# copo_test(NAME SOURCE... [LIBS lib...] [ARGS arg...] [DEFINES def...] [LONG]
#           [TIMEOUT seconds] [SKIP_RETURN_CODE code])
# One line per test (docs/developer_guide.md):
#  - C++ sources (.cc): a GoogleTest executable NAME built from them and linked with LIBS,
#    each TEST in it a ctest test; DEFINES are its compile definitions.
#  - a script (.sh run by bash, .py by /usr/bin/python3): one ctest test NAME, given ARGS.
# LONG labels it `long` (the end-to-end tests that CI's sanitizer builds leave out);
# SKIP_RETURN_CODE is the exit that means "cannot run here" (77 by convention).
function(copo_test name)
  cmake_parse_arguments(T "LONG" "TIMEOUT;SKIP_RETURN_CODE" "LIBS;ARGS;DEFINES" ${ARGN})
  set(sources ${T_UNPARSED_ARGUMENTS})
  list(GET sources 0 first)
  set(properties)
  if(T_LONG)
    list(APPEND properties LABELS long)
  endif()
  if(T_TIMEOUT)
    list(APPEND properties TIMEOUT ${T_TIMEOUT})
  endif()
  if(T_SKIP_RETURN_CODE)
    list(APPEND properties SKIP_RETURN_CODE ${T_SKIP_RETURN_CODE})
  endif()
  if(first MATCHES "\\.cc$")
    add_executable(${name} ${sources})
    target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR})
    target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
    if(T_DEFINES)
      target_compile_definitions(${name} PRIVATE ${T_DEFINES})
    endif()
    if(properties)
      gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${properties})
    else()
      gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
    endif()
  elseif(first MATCHES "\\.sh$")
    add_test(NAME ${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${first} ${T_ARGS})
  elseif(first MATCHES "\\.py$")
    add_test(NAME ${name} COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/${first} ${T_ARGS})
  else()
    message(FATAL_ERROR "copo_test(${name}): ${first} is not a .cc, .sh or .py file")
  endif()
  if(properties AND NOT first MATCHES "\\.cc$")
    set_tests_properties(${name} PROPERTIES ${properties})
  endif()
endfunction()

set(COPO_BIN $<TARGET_FILE:copo>)
set(COPO_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)

# One executable per module, mirroring the source folders.
copo_test(sim_test sim/geometry_test.cc sim/lidar_test.cc sim/lidar_mask_test.cc
  sim/env_rules_test.cc sim/metadrive_rules_test.cc sim/reference_lane_test.cc
  sim/spawn_test.cc sim/conformance_test.cc sim/scenario_test.cc sim/parking_lot_test.cc
  sim/parking_spaces_test.cc sim/driver_unit_test.cc sim/observation_test.cc
  sim/vehicle_dynamics_test.cc sim/pgdrive_2021_vehicle_test.cc sim/pgdrive_2021_rules_test.cc
  sim/merge_split_centre_line_test.cc
  LIBS copo_sim copo_config)
copo_test(driver_test sim/heuristic_driver_test.cc LIBS copo_worker LONG)
copo_test(render_test render/render_test.cc LIBS copo_render copo_worker PkgConfig::CAIRO)
copo_test(evaluation_test evaluation/metrics_test.cc evaluation/agent_table_test.cc
  evaluation/published_success_test.cc LIBS copo_evaluation copo_worker
  DEFINES COPO_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
copo_test(nn_test common/nn_test.cc LIBS copo_common)
copo_test(learner_test learner/gae_loss_test.cc learner/algorithm_test.cc
  learner/npz_policy_test.cc learner/meta_gradient_test.cc learner/lcf_step_test.cc
  LIBS copo_learner DEFINES COPO_TEST_DATA_DIR="${COPO_DATA}")
copo_test(checkpoint_test learner/checkpoint_test.cc LIBS copo_learner copo_transport)
copo_test(ppo_learns_test learner/ppo_learns_test.cc LIBS copo_learner LONG)
copo_test(worker_test rollout_worker/sampler_test.cc rollout_worker/policy_test.cc
  LIBS copo_worker DEFINES COPO_TEST_DATA_DIR="${COPO_DATA}")
# TensorBoard event files: CRC-32C, framing, encoding, and tools/read_tfevents.py on a
# file the writer made.
copo_test(tfevents_test common/tfevents_test.cc LIBS copo_common
  DEFINES COPO_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
copo_test(logging_test common/logging_test.cc LIBS copo_logging)
copo_test(transport_test common/transport_test.cc LIBS copo_transport)
copo_test(learner_server_test learner/server_test.cc learner/training_success_test.cc
  LIBS copo_learner_service)
# The settings' ranges from the schema (proto/options.proto), read by every checker.
copo_test(setting_ranges_test common/setting_ranges_test.cc LIBS copo_config copo_sim copo_learner)
# Settings profiles (profiles/, docs/spec.md 2.5) and the reference's reward bookkeeping.
copo_test(profiles_test common/profiles_test.cc rollout_worker/reference_rewards_test.cc
  LIBS copo_coordinator)
# The world a tested population drives in (coordinator/commands.h PopulationWorld).
copo_test(world_test coordinator/world_test.cc LIBS copo_coordinator
  DEFINES COPO_TEST_DATA_DIR="${COPO_DATA}")
# Which stored trial is the one asked for (coordinator/trial_runner.h SettingsThatDiffer).
copo_test(same_trial_test coordinator/same_trial_test.cc LIBS copo_coordinator)

# Whole-update goldens, once per pinned OpenBLAS kernel (Prescott runs on any x86-64,
# Haswell needs AVX2 and skips without it): one executable discovered twice, so by hand.
add_executable(update_golden_test learner/update_golden_test.cc)
target_link_libraries(update_golden_test PRIVATE copo_learner GTest::gtest_main)
foreach(kernel Prescott Haswell)
  gtest_discover_tests(update_golden_test DISCOVERY_TIMEOUT 60 TEST_PREFIX "${kernel}."
    PROPERTIES ENVIRONMENT "OPENBLAS_CORETYPE=${kernel}")
endforeach()

# The copo command as a user runs it.
copo_test(cli_policy_npz cli/policy_npz_test.sh ARGS ${COPO_BIN} ${COPO_DATA}/published)
copo_test(cli_bad_input cli/bad_input_test.sh ARGS ${COPO_BIN})
copo_test(cli_train cli/train_test.sh ARGS ${COPO_BIN} LONG TIMEOUT 600)
copo_test(docs_links docs/links_test.py ARGS ${CMAKE_SOURCE_DIR})
# data/published_success.csv: copo plot, copo transplant and docs/spec.md show its figures.
copo_test(published_success docs/published_success_test.py ARGS ${CMAKE_SOURCE_DIR} ${COPO_BIN})
# docs/results/README.md's Table 1: copo plot --table1 of the trials it names.
copo_test(docs_table1 docs/table1_test.py ARGS ${CMAKE_SOURCE_DIR})
copo_test(tools_seed_intervals tools/seed_intervals_test.sh
  ARGS ${CMAKE_SOURCE_DIR}/tools/seed_intervals.py)
copo_test(tools_crash_table tools/crash_table_test.sh
  ARGS ${CMAKE_SOURCE_DIR}/tools/crash_table.py)
copo_test(tools_benchmark_evaluations tools/benchmark_evaluations_test.sh
  ARGS ${CMAKE_SOURCE_DIR}/tools/benchmark_evaluations.py)
copo_test(tools_endings_vs_benchmark tools/endings_vs_benchmark_test.sh
  ARGS ${CMAKE_SOURCE_DIR}/tools/endings_vs_benchmark.py)
copo_test(cli_demo cli/demo_test.sh ARGS ${COPO_BIN} ${CMAKE_SOURCE_DIR}/scripts/demo.sh
  LONG TIMEOUT 600)
copo_test(cli_tune_logs cli/tune_logs_test.sh ARGS ${COPO_BIN} ${CMAKE_SOURCE_DIR}/tools/read_tfevents.py
  TIMEOUT 300 SKIP_RETURN_CODE 77)
copo_test(cli_supervision cli/supervision_test.sh ARGS ${COPO_BIN} TIMEOUT 300)
# What a trial with a killed worker and strangers at its sockets logs.
copo_test(cli_logs cli/logs_test.sh ARGS ${COPO_BIN} LONG TIMEOUT 300)
# worker_silence_limit_s: a frozen worker is lost after the trial's limit, not a fixed 15 s.
copo_test(cli_worker_silence cli/worker_silence_test.sh ARGS ${COPO_BIN} TIMEOUT 300)
copo_test(cli_experiment cli/experiment_test.sh ARGS ${COPO_BIN} ${CMAKE_SOURCE_DIR} TIMEOUT 300)
copo_test(cli_experiment_run cli/experiment_run_test.sh ARGS ${COPO_BIN} LONG TIMEOUT 600)
copo_test(cli_determinism cli/determinism_test.sh ARGS ${COPO_BIN} LONG TIMEOUT 600)
copo_test(cli_chaos cli/chaos_test.sh ARGS ${COPO_BIN} LONG TIMEOUT 600)
copo_test(cli_surviving_workers cli/surviving_workers_test.sh ARGS ${COPO_BIN} LONG TIMEOUT 300)
copo_test(cli_settings cli/settings_test.sh ARGS ${COPO_BIN} TIMEOUT 300)
copo_test(cli_full_disk cli/full_disk_test.sh ARGS ${COPO_BIN} TIMEOUT 300 SKIP_RETURN_CODE 77)
# issue 26's faults: strangers at the sockets, Hello floods, non-finite networks, folders
# left before checkpoint 0, a record shared by two trials, damaged progress, refusals.
copo_test(cli_faults cli/faults_test.sh ARGS ${COPO_BIN} LONG TIMEOUT 600)
copo_test(cli_replay cli/replay_test.sh ARGS ${COPO_BIN} ${COPO_DATA})
copo_test(cli_profiles cli/profiles_test.sh ARGS ${COPO_BIN} TIMEOUT 300)

# deploy/: learner and workers in separate network namespaces over 10.77.0.0/24 with
# CURVE (root; skips with 77 where the kernel refuses namespaces), the Kubernetes
# manifests and their pod scripts without a cluster, the Slurm script with srun stand-ins.
set(COPO_BIN_DIR ${CMAKE_BINARY_DIR}/bin)
copo_test(deploy_netns deploy/netns_test.sh ARGS ${COPO_BIN_DIR} LONG TIMEOUT 300 SKIP_RETURN_CODE 77)
copo_test(deploy_k8s deploy/k8s_check.sh ARGS ${COPO_BIN_DIR} LONG TIMEOUT 120 SKIP_RETURN_CODE 77)
copo_test(deploy_k8s_jobs deploy/k8s_jobs_check.sh ARGS ${COPO_BIN_DIR} TIMEOUT 120 SKIP_RETURN_CODE 77)
copo_test(deploy_slurm deploy/slurm_check.sh ARGS ${COPO_BIN_DIR} LONG TIMEOUT 180 SKIP_RETURN_CODE 77)
copo_test(deploy_slurm_real deploy/slurm_real_test.sh ARGS ${COPO_BIN_DIR}
  LONG TIMEOUT 600 SKIP_RETURN_CODE 77)
