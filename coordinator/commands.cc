#include "coordinator/commands.h"

#include <google/protobuf/text_format.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <vector>

#include "common/config/trial_file.h"
#include "common/logging/log.h"
#include "common/strings.h"
#include "learner/npz_policy.h"
#include "learner/server.h"
#include "render/render.h"
#include "rollout_worker/episode_runner.h"
#include "rollout_worker/policy.h"
#include "sim/env.h"
#include "sim/episode_log.h"

namespace copo::coordinator {
namespace {

struct Setup {
  std::unique_ptr<sim::MultiAgentEnv> env;
  std::unique_ptr<worker::Policy> policy;
};

// The env and the policy: a built-in one by name, the population of a results folder's
// latest checkpoint (then the scenario defaults to the checkpoint's), or a .npz policy.
StatusOr<Setup> MakeSetup(std::string scenario, int agents, const PopulationSource& src,
                          bool cross_scenario, int max_steps = 0, double heuristic_fraction = 0,
                          double lcf_degrees = std::nan("")) {
  if (!(heuristic_fraction >= 0 && heuristic_fraction <= 1))
    return Status::Invalid("--heuristic-fraction must be in [0, 1]");
  if (!std::isnan(lcf_degrees) && !(lcf_degrees >= -90 && lcf_degrees <= 90))
    return Status::Invalid("--lcf must be in [-90, 90] degrees");
  const int sources = !src.policy.empty() + !src.checkpoint.empty() + !src.policy_npz.empty();
  if (sources > 1) return Status::Invalid("give one of --policy, --checkpoint and --policy-npz");
  if (sources == 0)
    return Status::Invalid(
        "give --policy (heuristic, random), --checkpoint DIR or --policy-npz FILE");
  if (!src.policy.empty() && (heuristic_fraction > 0 || !std::isnan(lcf_degrees)))
    return Status::Invalid("--heuristic-fraction and --lcf need --checkpoint or --policy-npz");
  if (src.policy_npz.empty() && (!std::isnan(src.lcf_mean) || !std::isnan(src.lcf_std)))
    return Status::Invalid("--lcf-mean and --lcf-std need --policy-npz");
  if (!std::isnan(lcf_degrees) && (!std::isnan(src.lcf_mean) || !std::isnan(src.lcf_std)))
    return Status::Invalid("give --lcf or --lcf-mean / --lcf-std, not both");
  StatusOr<proto::Checkpoint> ckpt = Status::NotFound("");
  if (!src.checkpoint.empty()) {
    ckpt = learner::ReadCheckpoint(src.checkpoint);
    if (!ckpt.ok()) return ckpt.status();
    if (scenario.empty()) scenario = ckpt->scenario();
    // Testing a population outside the scenario it learned is a deliberate choice.
    if (scenario != ckpt->scenario() && !cross_scenario)
      return Status::Invalid(src.checkpoint + ": its population was trained on '" +
                             ckpt->scenario() + "', not '" + scenario +
                             "' (add --cross-scenario to test it there)");
  }
  if (scenario.empty()) return Status::Invalid("--env is required");
  auto world = PopulationWorld(src);
  if (!world.ok()) return world.status();
  proto::EnvConfig config = world.value();
  config.set_scenario(scenario);
  config.set_num_agents(agents);
  if (max_steps > 0) config.set_max_episode_steps(max_steps);
  auto env = sim::MultiAgentEnv::Create(config);
  if (!env.ok()) return env.status();
  Setup s;
  s.env = std::move(env.value());
  if (!src.policy.empty()) {
    s.policy = worker::MakeBuiltinPolicy(src.policy, *s.env);
    if (!s.policy)
      return Status::Invalid("unknown policy '" + src.policy +
                             "'; valid: " + JoinNames(worker::BuiltinPolicyNames()));
    return s;
  }
  StatusOr<std::unique_ptr<worker::LearnedPolicy>> learned = Status::NotFound("");
  if (ckpt.ok()) {
    learned = worker::LearnedPolicy::FromCheckpoint(ckpt.value(), *s.env);
    if (!learned.ok()) return Status::Invalid(src.checkpoint + ": " + learned.status().message());
  } else {
    auto opt = [](double v) { return std::isnan(v) ? std::nullopt : std::optional<double>(v); };
    learned =
        worker::LearnedPolicy::FromNpz(src.policy_npz, *s.env, opt(src.lcf_mean), opt(src.lcf_std));
    if (!learned.ok()) return learned.status();
  }
  if (!std::isnan(lcf_degrees)) learned.value()->set_fixed_lcf(lcf_degrees / 90.0);
  s.policy = std::move(learned.value());
  if (heuristic_fraction > 0)
    s.policy =
        std::make_unique<worker::MixedPolicy>(std::move(s.policy), *s.env, heuristic_fraction);
  return s;
}

}  // namespace

std::vector<std::string> WorldVersionNames() { return {"auto", "metadrive", "pgdrive2021"}; }
std::vector<std::string> LidarMaskNames() { return {"auto", "metadrive", "every-beam"}; }
std::vector<std::string> ParkingSpacesNames() { return {"auto", "metadrive", "copo"}; }

StatusOr<proto::EnvConfig> PopulationWorld(const PopulationSource& src) {
  const auto versions = WorldVersionNames();
  for (const auto& [flag, value] :
       {std::pair{"--world", &src.world}, std::pair{"--obs-encoding", &src.obs_encoding},
        std::pair{"--vehicle", &src.vehicle}, std::pair{"--rules", &src.rules},
        std::pair{"--line-cut", &src.line_cut}})
    if (std::find(versions.begin(), versions.end(), *value) == versions.end())
      return Status::Invalid(std::string("unknown ") + flag + " '" + *value +
                             "'; valid: " + JoinNames(versions));
  for (const auto& [flag, value, names] :
       {std::tuple{"--lidar-mask", &src.lidar_mask, LidarMaskNames()},
        std::tuple{"--parking-spaces", &src.parking_spaces, ParkingSpacesNames()}})
    if (std::find(names.begin(), names.end(), *value) == names.end())
      return Status::Invalid(std::string("unknown ") + flag + " '" + *value +
                             "'; valid: " + JoinNames(names));
  // "auto" is the world the population trained in; built-in policies drive MetaDrive's.
  proto::EnvConfig w = learner::WorldSettings(src.world == "pgdrive2021");
  if (src.world == "auto" && !src.policy_npz.empty()) {
    auto npz = learner::ReadPolicyNpz(src.policy_npz);
    if (!npz.ok()) return npz.status();
    w = learner::TrainedWorld(npz.value());
  } else if (src.world == "auto" && !src.checkpoint.empty()) {
    w = learner::WorldSettingsOf(TrialEnvConfig(src.checkpoint));
  }
  if (src.obs_encoding != "auto")
    w.set_pgdrive_2021_state_encoding(src.obs_encoding == "pgdrive2021");
  if (src.vehicle != "auto") w.set_pgdrive_2021_vehicle(src.vehicle == "pgdrive2021");
  if (src.rules != "auto") w.set_pgdrive_2021_rules(src.rules == "pgdrive2021");
  if (src.line_cut != "auto") w.set_pgdrive_2021_line_cut(src.line_cut == "pgdrive2021");
  for (const std::string& item : src.env_set) {
    const size_t eq = item.find('=');
    const std::string field = item.substr(0, eq);
    if (eq == std::string::npos || !proto::EnvConfig::descriptor()->FindFieldByName(field) ||
        !google::protobuf::TextFormat::MergeFromString(field + ": " + item.substr(eq + 1), &w))
      return Status::Invalid("--env-set '" + item +
                             "': expected FIELD=VALUE with an env setting (copo settings lists "
                             "them as env.FIELD)");
  }
  if (src.lidar_mask != "auto") w.set_lidar_cast_every_beam(src.lidar_mask == "every-beam");
  if (src.parking_spaces != "auto")
    w.set_parking_space_reserve_on_spawn(src.parking_spaces == "copo");
  return w;
}

proto::EnvConfig TrialEnvConfig(const std::string& checkpoint) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path p = fs::absolute(checkpoint, ec);
  if (!p.has_filename()) p = p.parent_path();
  // DIR, DIR/checkpoints or DIR/checkpoints/<file>.
  for (int up = 0; up < 3 && !p.empty(); ++up, p = p.parent_path()) {
    if (!fs::is_regular_file(p / "params.txtpb", ec)) continue;
    auto trial = config::ReadStoredTrial((p / "params.txtpb").string());
    return trial.ok() ? trial->env() : proto::EnvConfig();
  }
  return proto::EnvConfig();
}

std::string PopulationName(const PopulationSource& src) {
  if (!src.checkpoint.empty()) return "checkpoint " + src.checkpoint;
  if (!src.policy_npz.empty()) return "npz " + src.policy_npz;
  return src.policy;
}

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
  // A trial's checkpoints/best is a population of its own (copo experiment's checkpoint: best).
  if (!opt.checkpoint.empty() && std::filesystem::path(opt.checkpoint).filename() == "best")
    add("checkpoint=best");
  return t.empty() ? "default" : t;
}

static std::string ReferenceStatsText(const sim::MultiAgentEnv& env) {
  const auto& st = env.reference_stats();
  const sim::RoadNetwork& net = env.map().net;
  char buf[256];
  std::snprintf(buf, sizeof(buf),
                "reference lane: %lld localisations, %.2f %% not the route road's nearest lane "
                "(%.2f %% off the route road)\n",
                static_cast<long long>(st.steps), st.steps ? 100.0 * st.differ / st.steps : 0.0,
                st.steps ? 100.0 * st.off_route / st.steps : 0.0);
  std::string out = buf;
  std::vector<std::pair<int64_t, std::pair<int, int>>> picks;
  for (const auto& [key, n] : st.picks) picks.push_back({n, key});
  std::sort(picks.rbegin(), picks.rend());
  for (size_t i = 0; i < picks.size() && i < 24; ++i) {
    const auto [road, lane] = picks[i].second;
    std::snprintf(buf, sizeof(buf), "  on %-18s lane %s.%d: %.3f %% of localisations\n",
                  net.road(road).name.c_str(), net.road(net.lane(lane).road).name.c_str(),
                  net.lane(lane).index, 100.0 * picks[i].first / st.steps);
    out += buf;
  }
  return out;
}

StatusOr<EvalResult> Evaluate(const EvalOptions& opt,
                              const std::function<void(const evaluation::EpisodeScore&)>& each) {
  auto setup = MakeSetup(opt.scenario, opt.agents, opt, opt.cross_scenario, 0,
                         opt.heuristic_fraction, opt.lcf_degrees);
  if (!setup.ok()) return setup.status();
  sim::MultiAgentEnv& env = *setup->env;
  EvalResult out;
  out.label.scenario = env.config().scenario();
  out.label.policy = PopulationName(opt);
  out.label.test = TestLabel(opt);
  // Each episode is recorded and scored from its log: the one counting path the metrics
  // tests check. In a mixed population only the learned vehicles count as learned.
  std::function<bool(sim::AgentId)> is_heuristic;
  if (opt.heuristic_fraction > 0)
    is_heuristic = [f = opt.heuristic_fraction](sim::AgentId id) {
      return worker::MixedPolicy::IsHeuristic(id, f);
    };
  sim::EpisodeRecorder recorder;
  worker::EpisodeHooks hooks;
  int episode = 0;
  const bool table = !opt.agents_csv.empty();
  hooks.after_reset = [&](const sim::MultiAgentEnv& e) {
    recorder.Begin(e);
    if (table) out.agents.Begin(e, episode, opt.seed + episode);
  };
  hooks.after_step = [&](const sim::MultiAgentEnv& e) {
    recorder.Record(e);
    if (table) out.agents.Record(e);
  };
  for (int i = 0; i < opt.episodes; ++i) {
    episode = i;
    const worker::EpisodeResult r = worker::RunEpisode(env, *setup->policy, opt.seed + i, hooks);
    evaluation::EpisodeScore s =
        evaluation::Score(evaluation::CountLog(recorder.Take(), is_heuristic));
    s.episode = i;
    s.seed = r.seed;
    s.hash = r.hash;
    if (env.respawns_without_space() > 0)
      logging::Warn(
          "episode %d (seed %llu): %d respawn draws found every parking space a destination, "
          "where MetaDrive 0.2.5 raises; the road ends were left out (docs/simulator.md)",
          i, static_cast<unsigned long long>(r.seed), env.respawns_without_space());
    if (each) each(s);
    out.scores.push_back(s);
  }
  out.summary = evaluation::Summarise(out.scores);
  if (opt.reference_stats) out.reference_stats = ReferenceStatsText(env);
  return out;
}

Status RunEval(const EvalOptions& opt) {
  // Refuse an unwritable table before the episodes run, not after.
  if (!opt.agents_csv.empty() && !std::ofstream(opt.agents_csv))
    return Status::IoError("--agents-csv: cannot write " + opt.agents_csv);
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
  if (opt.reference_stats) std::printf("%s", r.reference_stats.c_str());
  if (!opt.csv.empty()) {
    if (Status st = evaluation::WriteCsv(opt.csv, r.scores, r.summary); !st.ok()) return st;
    if (!opt.json) std::printf("wrote %s\n", opt.csv.c_str());
  }
  if (!opt.agents_csv.empty()) {
    if (Status st = r.agents.WriteCsv(opt.agents_csv); !st.ok()) return st;
    if (!opt.json) std::printf("wrote %s\n", opt.agents_csv.c_str());
  }
  return Status::Ok();
}

Status RunRender(const RenderCommandOptions& opt) {
  auto setup = MakeSetup(opt.scenario, opt.agents, opt, opt.cross_scenario, opt.max_steps);
  if (!setup.ok()) return setup.status();
  sim::MultiAgentEnv& env = *setup->env;
  sim::EpisodeRecorder recorder;
  worker::EpisodeHooks hooks;
  hooks.after_reset = [&](const sim::MultiAgentEnv& e) { recorder.Begin(e); };
  hooks.after_step = [&](const sim::MultiAgentEnv& e) { recorder.Record(e); };
  const worker::EpisodeResult r = worker::RunEpisode(env, *setup->policy, opt.seed, hooks);
  sim::EpisodeLog log = recorder.Take();
  render::RenderOptions ro;
  ro.seed = opt.seed;
  ro.note = opt.policy.empty() ? PopulationName(opt) : "policy " + opt.policy;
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
