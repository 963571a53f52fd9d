#include "coordinator/commands.h"

#include <cstdio>
#include <functional>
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
                          const std::string& checkpoint, bool cross_scenario, int max_steps = 0,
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
    // Testing a population outside the scenario it learned is a deliberate choice.
    if (scenario != ckpt->scenario() && !cross_scenario)
      return Status::Invalid(checkpoint + ": its population was trained on '" + ckpt->scenario() +
                             "', not '" + scenario + "' (add --cross-scenario to test it there)");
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

std::string TestLabel(const EvalOptions& opt) {
  std::string t;
  auto add = [&](const std::string& part) { t += (t.empty() ? "" : ",") + part; };
  if (opt.agents > 0) add("agents=" + std::to_string(opt.agents));
  if (opt.heuristic_fraction > 0) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "heuristic_fraction=%g", opt.heuristic_fraction);
    add(buf);
  }
  if (!std::isnan(opt.lcf_degrees)) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "lcf=%g", opt.lcf_degrees);
    add(buf);
  }
  return t.empty() ? "default" : t;
}

StatusOr<EvalResult> Evaluate(const EvalOptions& opt,
                              const std::function<void(const evaluation::EpisodeScore&)>& each) {
  auto setup = MakeSetup(opt.scenario, opt.agents, opt.policy, opt.checkpoint, opt.cross_scenario,
                         0, opt.heuristic_fraction, opt.lcf_degrees);
  if (!setup.ok()) return setup.status();
  sim::MultiAgentEnv& env = *setup->env;
  EvalResult out;
  out.label.scenario = env.config().scenario();
  out.label.policy = opt.checkpoint.empty() ? opt.policy : "checkpoint " + opt.checkpoint;
  out.label.test = TestLabel(opt);
  // Each episode is recorded and scored from its log: the one counting path the metrics
  // tests check. In a mixed population only the learned vehicles count as learned.
  std::function<bool(sim::AgentId)> is_heuristic;
  if (opt.heuristic_fraction > 0)
    is_heuristic = [f = opt.heuristic_fraction](sim::AgentId id) {
      return worker::MixedPolicy::IsHeuristic(id, f);
    };
  render::EpisodeRecorder recorder;
  worker::EpisodeHooks hooks;
  hooks.after_reset = [&](const sim::MultiAgentEnv& e) { recorder.Begin(e); };
  hooks.after_step = [&](const sim::MultiAgentEnv& e) { recorder.Record(e); };
  for (int i = 0; i < opt.episodes; ++i) {
    const worker::EpisodeResult r = worker::RunEpisode(env, *setup->policy, opt.seed + i, hooks);
    evaluation::EpisodeScore s =
        evaluation::Score(evaluation::CountLog(recorder.Take(), is_heuristic));
    s.episode = i;
    s.seed = r.seed;
    s.hash = r.hash;
    if (each) each(s);
    out.scores.push_back(s);
  }
  out.summary = evaluation::Summarise(out.scores);
  return out;
}

Status RunEval(const EvalOptions& opt) {
  auto result = Evaluate(opt, [&](const evaluation::EpisodeScore& s) {
    const std::string line = opt.json ? evaluation::EpisodeJson(s) : evaluation::EpisodeText(s);
    std::printf("%s\n", line.c_str());
    std::fflush(stdout);
  });
  if (!result.ok()) return result.status();
  const EvalResult& r = result.value();
  const std::string line = opt.json ? evaluation::SummaryJson(r.label, r.summary)
                                    : evaluation::SummaryText(r.label, r.summary);
  std::printf("%s\n", line.c_str());
  if (!opt.csv.empty()) {
    if (Status st = evaluation::WriteCsv(opt.csv, r.scores, r.summary); !st.ok()) return st;
    if (!opt.json) std::printf("wrote %s\n", opt.csv.c_str());
  }
  return Status::Ok();
}

Status RunRender(const RenderCommandOptions& opt) {
  auto setup = MakeSetup(opt.scenario, opt.agents, opt.policy, opt.checkpoint, opt.cross_scenario,
                         opt.max_steps);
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
