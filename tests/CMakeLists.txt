find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per module, mirroring the source folders.
add_executable(sim_test
  sim/geometry_test.cc
  sim/lidar_test.cc
  sim/lidar_mask_test.cc
  sim/env_rules_test.cc
  sim/metadrive_rules_test.cc
  sim/reference_lane_test.cc
  sim/spawn_test.cc
  sim/conformance_test.cc
  sim/scenario_test.cc
  sim/parking_lot_test.cc
  sim/parking_spaces_test.cc
  sim/driver_unit_test.cc
  sim/observation_test.cc
  sim/vehicle_dynamics_test.cc
  sim/pgdrive_2021_vehicle_test.cc
  sim/pgdrive_2021_rules_test.cc
)
target_link_libraries(sim_test PRIVATE copo_sim copo_config GTest::gtest_main)
gtest_discover_tests(sim_test DISCOVERY_TIMEOUT 60)

add_executable(driver_test sim/heuristic_driver_test.cc)
target_link_libraries(driver_test PRIVATE copo_worker GTest::gtest_main)
gtest_discover_tests(driver_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS long)

add_test(NAME cli_policy_npz COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/policy_npz_test.sh
         $<TARGET_FILE:copo> ${CMAKE_CURRENT_SOURCE_DIR}/data/published)
add_test(NAME cli_bad_input COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_input_test.sh
         $<TARGET_FILE:copo>)

add_executable(render_test render/render_test.cc)
target_link_libraries(render_test PRIVATE copo_render copo_worker PkgConfig::CAIRO GTest::gtest_main)
gtest_discover_tests(render_test DISCOVERY_TIMEOUT 60)

add_executable(evaluation_test evaluation/metrics_test.cc)
target_link_libraries(evaluation_test PRIVATE copo_evaluation copo_worker GTest::gtest_main)
gtest_discover_tests(evaluation_test DISCOVERY_TIMEOUT 60)

add_executable(nn_test common/nn_test.cc)
target_link_libraries(nn_test PRIVATE copo_common GTest::gtest_main)
gtest_discover_tests(nn_test DISCOVERY_TIMEOUT 60)

add_executable(learner_test learner/gae_loss_test.cc learner/algorithm_test.cc
  learner/npz_policy_test.cc learner/meta_gradient_test.cc learner/lcf_step_test.cc)
target_compile_definitions(learner_test PRIVATE COPO_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
target_link_libraries(learner_test PRIVATE copo_learner GTest::gtest_main)
gtest_discover_tests(learner_test DISCOVERY_TIMEOUT 60)

# Whole-update goldens, once per pinned OpenBLAS kernel (Prescott runs on any x86-64,
# Haswell needs AVX2 and skips without it).
add_executable(update_golden_test learner/update_golden_test.cc)
target_link_libraries(update_golden_test PRIVATE copo_learner GTest::gtest_main)
foreach(kernel Prescott Haswell)
  gtest_discover_tests(update_golden_test DISCOVERY_TIMEOUT 60 TEST_PREFIX "${kernel}."
    PROPERTIES ENVIRONMENT "OPENBLAS_CORETYPE=${kernel}")
endforeach()

add_executable(checkpoint_test learner/checkpoint_test.cc)
target_link_libraries(checkpoint_test PRIVATE copo_learner copo_transport GTest::gtest_main)
gtest_discover_tests(checkpoint_test DISCOVERY_TIMEOUT 60)

add_executable(ppo_learns_test learner/ppo_learns_test.cc)
target_link_libraries(ppo_learns_test PRIVATE copo_learner GTest::gtest_main)
gtest_discover_tests(ppo_learns_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS long)

add_executable(worker_test rollout_worker/sampler_test.cc rollout_worker/policy_test.cc)
target_link_libraries(worker_test PRIVATE copo_worker GTest::gtest_main)
target_compile_definitions(worker_test PRIVATE COPO_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(worker_test DISCOVERY_TIMEOUT 60)

# TensorBoard event files: CRC-32C, framing, encoding, and tools/read_tfevents.py on a
# file the writer made.
add_executable(tfevents_test common/tfevents_test.cc)
target_compile_definitions(tfevents_test PRIVATE COPO_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(tfevents_test PRIVATE copo_common GTest::gtest_main)
gtest_discover_tests(tfevents_test DISCOVERY_TIMEOUT 60)

add_executable(logging_test common/logging_test.cc)
target_link_libraries(logging_test PRIVATE copo_logging GTest::gtest_main)
gtest_discover_tests(logging_test DISCOVERY_TIMEOUT 60)

add_executable(transport_test common/transport_test.cc)
target_link_libraries(transport_test PRIVATE copo_transport GTest::gtest_main)
gtest_discover_tests(transport_test DISCOVERY_TIMEOUT 60)

add_test(NAME cli_train COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/train_test.sh
         $<TARGET_FILE:copo>)
set_tests_properties(cli_train PROPERTIES LABELS long TIMEOUT 600)
add_test(NAME docs_links COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/links_test.py
         ${CMAKE_SOURCE_DIR})
add_test(NAME tools_seed_intervals COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/seed_intervals_test.sh
         ${CMAKE_SOURCE_DIR}/tools/seed_intervals.py)
add_test(NAME cli_demo COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/demo_test.sh
         $<TARGET_FILE:copo> ${CMAKE_SOURCE_DIR}/scripts/demo.sh)
set_tests_properties(cli_demo PROPERTIES LABELS long TIMEOUT 600)
add_test(NAME cli_tune_logs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/tune_logs_test.sh
         $<TARGET_FILE:copo> ${CMAKE_SOURCE_DIR}/tools/read_tfevents.py)
set_tests_properties(cli_tune_logs PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
add_test(NAME cli_supervision COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/supervision_test.sh
         $<TARGET_FILE:copo>)
set_tests_properties(cli_supervision PROPERTIES TIMEOUT 300)
# issue 24 part 4: what a trial with a killed worker and strangers at its sockets logs.
add_test(NAME cli_logs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/logs_test.sh
         $<TARGET_FILE:copo>)
set_tests_properties(cli_logs PROPERTIES LABELS long TIMEOUT 300)

add_test(NAME cli_experiment COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/experiment_test.sh
         $<TARGET_FILE:copo> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_experiment PROPERTIES TIMEOUT 300)
add_test(NAME cli_experiment_run COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/experiment_run_test.sh
         $<TARGET_FILE:copo>)
set_tests_properties(cli_experiment_run PROPERTIES LABELS long TIMEOUT 600)

add_test(NAME cli_determinism COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/determinism_test.sh
         $<TARGET_FILE:copo>)
set_tests_properties(cli_determinism PROPERTIES LABELS long TIMEOUT 600)
add_test(NAME cli_chaos COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/chaos_test.sh
         $<TARGET_FILE:copo>)
set_tests_properties(cli_chaos PROPERTIES LABELS long TIMEOUT 600)
add_test(NAME cli_surviving_workers COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/surviving_workers_test.sh
         $<TARGET_FILE:copo>)
set_tests_properties(cli_surviving_workers PROPERTIES LABELS long TIMEOUT 300)
add_test(NAME cli_settings COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/settings_test.sh
         $<TARGET_FILE:copo>)
set_tests_properties(cli_settings PROPERTIES TIMEOUT 300)
add_test(NAME cli_full_disk COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/full_disk_test.sh
         $<TARGET_FILE:copo>)
set_tests_properties(cli_full_disk PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
# issue 26's faults: strangers at the sockets, Hello floods, non-finite networks, folders
# left before checkpoint 0, a record shared by two trials, damaged progress, refusals.
add_test(NAME cli_faults COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/faults_test.sh
         $<TARGET_FILE:copo>)
set_tests_properties(cli_faults PROPERTIES LABELS long TIMEOUT 600)
add_test(NAME cli_replay COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/replay_test.sh
         $<TARGET_FILE:copo> ${CMAKE_CURRENT_SOURCE_DIR}/data)

# deploy/: learner and workers in separate network namespaces over 10.77.0.0/24 with
# CURVE (root; skips with 77 where the kernel refuses namespaces), the Kubernetes
# manifests and their pod scripts without a cluster, the Slurm script with srun stand-ins.
add_test(NAME deploy_netns COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deploy/netns_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(deploy_netns PROPERTIES LABELS long TIMEOUT 300 SKIP_RETURN_CODE 77)
add_test(NAME deploy_k8s COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deploy/k8s_check.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(deploy_k8s PROPERTIES LABELS long TIMEOUT 120 SKIP_RETURN_CODE 77)
add_test(NAME deploy_k8s_jobs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deploy/k8s_jobs_check.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(deploy_k8s_jobs PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)
add_test(NAME deploy_slurm COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deploy/slurm_check.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(deploy_slurm PROPERTIES LABELS long TIMEOUT 180 SKIP_RETURN_CODE 77)
add_test(NAME deploy_slurm_real COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deploy/slurm_real_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(deploy_slurm_real PROPERTIES LABELS long TIMEOUT 600 SKIP_RETURN_CODE 77)

add_executable(learner_server_test learner/server_test.cc learner/training_success_test.cc)
target_link_libraries(learner_server_test PRIVATE copo_learner_service GTest::gtest_main)
gtest_discover_tests(learner_server_test DISCOVERY_TIMEOUT 60)

# Settings profiles (profiles/, docs/spec.md 2.5) and the reference's reward bookkeeping.
add_executable(profiles_test common/profiles_test.cc rollout_worker/reference_rewards_test.cc)
target_include_directories(profiles_test PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(profiles_test PRIVATE copo_coordinator GTest::gtest_main)
gtest_discover_tests(profiles_test DISCOVERY_TIMEOUT 60)
# The world a tested population drives in (coordinator/commands.h PopulationWorld).
add_executable(world_test coordinator/world_test.cc)
target_include_directories(world_test PRIVATE ${CMAKE_SOURCE_DIR})
target_compile_definitions(world_test PRIVATE COPO_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
target_link_libraries(world_test PRIVATE copo_coordinator GTest::gtest_main)
gtest_discover_tests(world_test DISCOVERY_TIMEOUT 60)

add_test(NAME cli_profiles COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/profiles_test.sh
         $<TARGET_FILE:copo>)
set_tests_properties(cli_profiles PROPERTIES TIMEOUT 300)
