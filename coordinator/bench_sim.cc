#include "coordinator/bench_sim.h"

#include <chrono>
#include <cstdio>

#include "rollout_worker/policy.h"
#include "sim/collision.h"
#include "sim/env.h"

namespace copo::coordinator {

Status RunBenchSim(const BenchSimOptions& opt) {
  proto::EnvConfig config;
  config.set_scenario(opt.scenario);
  config.set_num_agents(opt.agents);
  auto created = sim::MultiAgentEnv::Create(config);
  if (!created.ok()) return created.status();
  sim::MultiAgentEnv& env = *created.value();
  // The heuristic driver keeps traffic realistic (few early crashes); only env.Step is timed.
  worker::HeuristicPolicy policy(env);
  env.set_timing_enabled(true);
  env.Reset(1);
  std::vector<float> actions;
  double step_s = 0;
  long agent_steps = 0;
  sim::MultiAgentEnv::Timing total;
  uint64_t seed = 1;
  auto add_timing = [&total](const sim::MultiAgentEnv::Timing& t) {
    total.physics_s += t.physics_s;
    total.lidar_s += t.lidar_s;
    total.observation_s += t.observation_s;
    total.other_s += t.other_s;
    total.bullet_dynamics_s += t.bullet_dynamics_s;
    total.bullet_contacts_s += t.bullet_contacts_s;
  };
  for (int i = 0; i < opt.steps; ++i) {
    if (env.done()) {
      add_timing(env.timing());
      env.Reset(++seed);
    }
    actions.assign(env.agent_ids().size() * 2, 0.0f);
    policy.Act(env, actions);
    const auto t0 = std::chrono::steady_clock::now();
    const sim::StepBatch& b = env.Step(actions);
    step_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    agent_steps += static_cast<long>(b.ids.size());
  }
  add_timing(env.timing());

  const double ray_ns = sim::MeasureBulletRayTestNs(env.num_agents(), env.lidar_range(), 200000);
  const double env_rate = opt.steps / step_s;
  const double agent_rate = agent_steps / step_s;
  const double lidar_ns_per_agent = total.lidar_s * 1e9 / std::max(1L, agent_steps);
  const double beams = env.config().lidar_beams();
  const double obs_excl_lidar = total.observation_s - total.lidar_s;
  const double sum = total.physics_s + total.observation_s + total.other_s;
  if (opt.json) {
    std::printf(
        "{\"bench\":\"sim\",\"scenario\":\"%s\",\"agents\":%d,\"steps\":%d,"
        "\"env_steps_per_s\":%.1f,\"agent_steps_per_s\":%.1f,\"mean_live_agents\":%.2f,"
        "\"share_physics\":%.4f,\"share_lidar\":%.4f,\"share_observation\":%.4f,"
        "\"share_other\":%.4f,\"lidar_ns_per_agent_step\":%.1f,\"bullet_raytest_ns\":%.1f,"
        "\"lidar_cost_in_raytests\":%.2f,\"share_bullet_dynamics\":%.4f,"
        "\"share_bullet_contacts\":%.4f}\n",
        opt.scenario.c_str(), env.num_agents(), opt.steps, env_rate, agent_rate,
        double(agent_steps) / opt.steps, total.physics_s / sum, total.lidar_s / sum,
        obs_excl_lidar / sum, total.other_s / sum, lidar_ns_per_agent, ray_ns,
        lidar_ns_per_agent / ray_ns, total.bullet_dynamics_s / sum, total.bullet_contacts_s / sum);
  } else {
    std::printf("bench sim: %s, %d agents, %d env steps (heuristic driver, single thread)\n",
                opt.scenario.c_str(), env.num_agents(), opt.steps);
    std::printf("  env steps/s        %10.0f\n", env_rate);
    std::printf("  agent steps/s      %10.0f   (mean %.1f live agents)\n", agent_rate,
                double(agent_steps) / opt.steps);
    std::printf("  time in physics    %9.1f %%  (vehicle model + Bullet contacts, 5 substeps)\n",
                100 * total.physics_s / sum);
    std::printf("    of which Bullet  %9.1f %%  (%.1f %% raycast vehicles, %.1f %% contacts)\n",
                100 * (total.bullet_dynamics_s + total.bullet_contacts_s) / sum,
                100 * total.bullet_dynamics_s / sum, 100 * total.bullet_contacts_s / sum);
    std::printf("  time in lidar      %9.1f %%\n", 100 * total.lidar_s / sum);
    std::printf("  time in observation%9.1f %%  (without lidar)\n", 100 * obs_excl_lidar / sum);
    std::printf("  time in the rest   %9.1f %%  (events, rewards, respawn)\n",
                100 * total.other_s / sum);
    std::printf(
        "  reference: one Bullet rayTest costs %.0f ns here; our %d-beam lidar costs\n"
        "    %.0f ns per agent step = %.1f rayTests (%d plain rayTests would cost %.0f ns)\n",
        ray_ns, static_cast<int>(beams), lidar_ns_per_agent, lidar_ns_per_agent / ray_ns,
        static_cast<int>(beams), beams * ray_ns);
  }
  return Status::Ok();
}

}  // namespace copo::coordinator
