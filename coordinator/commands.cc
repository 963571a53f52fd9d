#include "coordinator/commands.h"

#include <cstdio>
#include <memory>
#include <vector>

#include "common/strings.h"
#include "learner/server.h"
#include "render/episode_log.h"
#include "render/render.h"
#include "rollout_worker/episode_runner.h"
#include "rollout_worker/policy.h"
#include "sim/env.h"

namespace copo::coordinator {
namespace {

struct Setup {
  std::unique_ptr<sim::MultiAgentEnv> env;
  std::unique_ptr<worker::Policy> policy;
};

// The env and the policy: a built-in one by name, or the population of a results
// folder's latest checkpoint (then the scenario defaults to the checkpoint's).
StatusOr<Setup> MakeSetup(std::string scenario, int agents, const std::string& policy,
                          const std::string& checkpoint, int max_steps = 0,
                          double heuristic_fraction = 0, double lcf_degrees = std::nan("")) {
  if (!(heuristic_fraction >= 0 && heuristic_fraction <= 1))
    return Status::Invalid("--heuristic-fraction must be in [0, 1]");
  if (!std::isnan(lcf_degrees) && !(lcf_degrees >= -90 && lcf_degrees <= 90))
    return Status::Invalid("--lcf must be in [-90, 90] degrees");
  if (checkpoint.empty() && (heuristic_fraction > 0 || !std::isnan(lcf_degrees)))
    return Status::Invalid("--heuristic-fraction and --lcf need --checkpoint");
  StatusOr<proto::Checkpoint> ckpt = Status::NotFound("");
  if (!checkpoint.empty()) {
    if (!policy.empty()) return Status::Invalid("give --policy or --checkpoint, not both");
    ckpt = learner::ReadLatestCheckpoint(checkpoint);
    if (!ckpt.ok()) return ckpt.status();
    if (scenario.empty()) scenario = ckpt->scenario();
  } else if (policy.empty()) {
    return Status::Invalid("give --policy (heuristic, random) or --checkpoint DIR");
  }
  if (scenario.empty()) return Status::Invalid("--env is required");
  proto::EnvConfig config;
  config.set_scenario(scenario);
  config.set_num_agents(agents);
  if (max_steps > 0) config.set_max_episode_steps(max_steps);
  auto env = sim::MultiAgentEnv::Create(config);
  if (!env.ok()) return env.status();
  Setup s;
  s.env = std::move(env.value());
  if (ckpt.ok()) {
    auto learned = worker::LearnedPolicy::FromCheckpoint(ckpt.value(), *s.env);
    if (!learned.ok()) return Status::Invalid(checkpoint + ": " + learned.status().message());
    if (!std::isnan(lcf_degrees)) learned.value()->set_fixed_lcf(lcf_degrees / 90.0);
    s.policy = std::move(learned.value());
    if (heuristic_fraction > 0)
      s.policy =
          std::make_unique<worker::MixedPolicy>(std::move(s.policy), *s.env, heuristic_fraction);
    return s;
  }
  s.policy = worker::MakeBuiltinPolicy(policy, *s.env);
  if (!s.policy)
    return Status::Invalid("unknown policy '" + policy +
                           "'; valid: " + JoinNames(worker::BuiltinPolicyNames()));
  return s;
}

}  // namespace

Status RunEval(const EvalOptions& opt) {
  auto setup = MakeSetup(opt.scenario, opt.agents, opt.policy, opt.checkpoint, 0,
                         opt.heuristic_fraction, opt.lcf_degrees);
  if (!setup.ok()) return setup.status();
  sim::MultiAgentEnv& env = *setup->env;
  const std::string label = opt.checkpoint.empty() ? opt.policy : "checkpoint " + opt.checkpoint;
  std::vector<double> success, efficiency, safety, length, agents;
  uint64_t combined = 0;
  for (int i = 0; i < opt.episodes; ++i) {
    const worker::EpisodeResult r = worker::RunEpisode(env, *setup->policy, opt.seed + i);
    combined = combined * 1099511628211ULL ^ r.hash;
    success.push_back(r.success_rate());
    efficiency.push_back(r.efficiency());
    safety.push_back(r.safety());
    length.push_back(r.steps);
    agents.push_back(r.agents);
    if (opt.json) {
      std::printf(
          "{\"episode\":%d,\"seed\":%llu,\"success_rate\":%.6f,\"efficiency\":%.6f,"
          "\"safety\":%d,\"length\":%d,\"agents\":%d,\"successes\":%d,\"crash_vehicle\":%d,"
          "\"crash_object\":%d,\"out_of_road\":%d,\"horizon\":%d,\"hash\":\"%016llx\"}\n",
          i, static_cast<unsigned long long>(r.seed), r.success_rate(), r.efficiency(),
          r.failures(), r.steps, r.agents, r.successes, r.crash_vehicle, r.crash_object,
          r.out_of_road, r.horizon, static_cast<unsigned long long>(r.hash));
    } else {
      std::printf(
          "episode %d (seed %llu): success %.3f  efficiency %.4f  safety %d  length %d  agents %d"
          "  [crash_vehicle %d crash_object %d out_of_road %d horizon %d]  hash %016llx\n",
          i, static_cast<unsigned long long>(r.seed), r.success_rate(), r.efficiency(),
          r.failures(), r.steps, r.agents, r.crash_vehicle, r.crash_object, r.out_of_road,
          r.horizon, static_cast<unsigned long long>(r.hash));
    }
  }
  const auto s = worker::Summarize(success), e = worker::Summarize(efficiency),
             f = worker::Summarize(safety), l = worker::Summarize(length),
             a = worker::Summarize(agents);
  if (opt.json) {
    std::printf(
        "{\"summary\":true,\"scenario\":\"%s\",\"policy\":\"%s\",\"episodes\":%d,"
        "\"success_rate_mean\":%.6f,\"success_rate_std\":%.6f,\"efficiency_mean\":%.6f,"
        "\"efficiency_std\":%.6f,\"safety_mean\":%.4f,\"safety_std\":%.4f,\"length_mean\":%.2f,"
        "\"agents_mean\":%.2f,\"hash\":\"%016llx\"}\n",
        env.config().scenario().c_str(), label.c_str(), opt.episodes, s.mean, s.std, e.mean, e.std,
        f.mean, f.std, l.mean, a.mean, static_cast<unsigned long long>(combined));
  } else {
    std::printf(
        "%s / %s over %d episodes: success rate %.3f +- %.3f, efficiency %.4f +- %.4f, "
        "safety %.2f +- %.2f, length %.0f, agents %.1f, hash %016llx\n",
        env.config().scenario().c_str(), label.c_str(), opt.episodes, s.mean, s.std, e.mean, e.std,
        f.mean, f.std, l.mean, a.mean, static_cast<unsigned long long>(combined));
  }
  return Status::Ok();
}

Status RunRender(const RenderCommandOptions& opt) {
  auto setup = MakeSetup(opt.scenario, opt.agents, opt.policy, opt.checkpoint, opt.max_steps);
  if (!setup.ok()) return setup.status();
  sim::MultiAgentEnv& env = *setup->env;
  render::EpisodeRecorder recorder;
  worker::EpisodeHooks hooks;
  hooks.after_reset = [&](const sim::MultiAgentEnv& e) { recorder.Begin(e); };
  hooks.after_step = [&](const sim::MultiAgentEnv& e) { recorder.Record(e); };
  const worker::EpisodeResult r = worker::RunEpisode(env, *setup->policy, opt.seed, hooks);
  render::EpisodeLog log = recorder.Take();
  render::RenderOptions ro;
  ro.seed = opt.seed;
  ro.note = opt.checkpoint.empty() ? "policy " + opt.policy : "checkpoint " + opt.checkpoint;
  if (Status st = render::RenderTrajectories(env.map(), env.vehicle_params(), log, ro, opt.png);
      !st.ok())
    return st;
  std::printf("wrote %s (%d steps, %d agents, success rate %.3f)\n", opt.png.c_str(), r.steps,
              r.agents, r.success_rate());
  if (!opt.snapshot_png.empty()) {
    if (Status st = render::RenderSnapshot(env.map(), env.vehicle_params(), log,
                                           std::min(opt.snapshot_step, log.num_steps), ro,
                                           opt.snapshot_png);
        !st.ok())
      return st;
    std::printf("wrote %s\n", opt.snapshot_png.c_str());
  }
  if (!opt.mp4.empty()) {
    if (Status st = render::RenderVideo(env.map(), env.vehicle_params(), log, ro, opt.mp4);
        !st.ok())
      return st;
    std::printf("wrote %s\n", opt.mp4.c_str());
  }
  return Status::Ok();
}

}  // namespace copo::coordinator
