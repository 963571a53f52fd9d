#include "coordinator/sweep.h"

#include <google/protobuf/util/message_differencer.h>
#include <signal.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <thread>

#include "common/config/profiles.h"
#include "common/config/trial_file.h"
#include "common/config/trial_settings.h"
#include "common/strings.h"
#include "coordinator/process.h"
#include "coordinator/shorthands.h"
#include "learner/algorithm.h"
#include "sim/scenario.h"

namespace copo::coordinator {
namespace {

namespace fs = std::filesystem;

}  // namespace

std::vector<std::string> TrainArgv(const TrainOptions& t, const std::string& copo) {
  std::vector<std::string> argv = {copo, "train"};
  for (const auto& [flag, value] : t.shorthands) argv.insert(argv.end(), {flag, value});
  argv.insert(argv.end(), {"--out", t.out});
  if (!t.settings.empty()) argv.insert(argv.end(), {"--settings", t.settings});
  for (const std::string& a : t.sets) argv.insert(argv.end(), {"--set", a});
  return argv;
}

int64_t StepsDone(const std::string& out_dir) {
  const fs::path out(out_dir);
  std::ifstream f(out / "progress.csv");
  std::string line, last;
  std::getline(f, line);
  while (std::getline(f, line))
    if (!line.empty()) last = line;
  if (last.empty()) return 0;
  const size_t comma = last.find(',');
  return comma == std::string::npos ? 0 : std::atoll(last.c_str() + comma + 1);
}

StatusOr<YAML::Node> LoadYamlMapping(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return Status::Invalid(path + " is a folder, not a .yaml file");
  if (!fs::exists(path, ec)) return Status::NotFound("no such file: " + path);
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    return Status::Invalid(path + ": " + e.what());
  }
  if (!root.IsMap()) return Status::Invalid(path + ": expected a mapping of settings");
  return root;
}

StatusOr<SweepPlan> ReadSweepFile(const std::string& path) {
  auto loaded = LoadYamlMapping(path);
  if (!loaded.ok()) return loaded.status();
  const YAML::Node& root = loaded.value();
  auto plan = ParseSweep(root, path, fs::path(path).parent_path().string(), {"name"});
  if (!plan.ok()) return plan.status();
  plan->name = root["name"] ? root["name"].as<std::string>() : fs::path(path).stem().string();
  plan->resume_command = "copo sweep " + ShellQuote(path) + " --resume";
  return plan;
}

StatusOr<SweepPlan> ParseSweep(const YAML::Node& root, const std::string& path,
                               const std::string& dir, const std::set<std::string>& other_keys) {
  if (!root.IsMap()) return Status::Invalid(path + ": expected a mapping of settings");
  // The sweep's own keys, then the shorthands of the trial's settings (coordinator/shorthands.h):
  // three as the grid's lists, the others as one value for every trial.
  std::set<std::string> keys = {"concurrent", "out", "set", "grid", "settings"};
  for (const Shorthand& s : Shorthands())
    keys.insert(s.sweep_list.empty() ? s.SweepKey() : s.sweep_list);
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (!keys.count(key) && !other_keys.count(key))
      return Status::Invalid(path + ": unknown key '" + key + "' (line " +
                             std::to_string(kv.first.Mark().line + 1) + ")");
  }
  auto list = [&](const std::string& key, std::vector<std::string>* out) -> Status {
    const YAML::Node n = root[key];
    if (!n || !n.IsSequence() || n.size() == 0)
      return Status::Invalid(path + ": '" + key + "' must be a non-empty list");
    for (const auto& v : n) out->push_back(v.as<std::string>());
    return Status::Ok();
  };
  SweepPlan plan;
  // The shorthands with one value for the whole grid, each checked now, naming its key.
  std::vector<std::pair<std::string, std::string>> fixed_shorthands;
  for (const Shorthand& s : Shorthands()) {
    const YAML::Node n = root[s.SweepKey()];
    if (!s.sweep_list.empty() || !n) continue;
    if (!n.IsScalar()) return Status::Invalid(path + ": '" + s.SweepKey() + "' must be one value");
    if (auto sets = ShorthandSets(s, n.Scalar(), s.SweepKey()); !sets.ok())
      return Status::Invalid(path + ": " + sets.status().message());
    fixed_shorthands.push_back({s.flag, n.Scalar()});
  }
  std::vector<std::string> algorithms, scenarios, seeds;
  for (Status s :
       {list("algorithms", &algorithms), list("scenarios", &scenarios), list("seeds", &seeds)})
    if (!s.ok()) return s;
  for (const auto& a : algorithms)
    if (auto t = learner::TraitsOf(a); !t.ok())
      return Status::Invalid(path + ": " + t.status().message());
  const auto names = sim::ScenarioNames();
  for (const auto& s : scenarios)
    if (std::find(names.begin(), names.end(), s) == names.end())
      return Status::Invalid(path + ": " + UnknownName("scenario", s, names));
  for (const auto& seed : seeds)
    if (auto sets = ShorthandSets(*FindShorthand("--seed"), seed, "seeds"); !sets.ok())
      return Status::Invalid(path + ": " + sets.status().message());
  int64_t concurrent = 1;
  if (const YAML::Node n = root["concurrent"]) {
    try {
      concurrent = n.as<int64_t>();
    } catch (const YAML::Exception&) {
      concurrent = 0;
    }
    if (concurrent < 1 || concurrent > 64)
      return Status::Invalid(path + ": 'concurrent' must be a whole number in 1 .. 64");
  }
  // `settings`: a settings profile (common/config/profiles.h) under every trial's settings.
  std::string settings;
  if (const YAML::Node n = root["settings"]) {
    settings = n.IsScalar() ? n.Scalar() : std::string();
    if (auto p = config::ProfilePath(settings); !p.ok())
      return Status::Invalid(path + ": settings: " + p.status().message());
  }
  if (!root["out"]) return Status::Invalid(path + ": 'out' is required");
  const fs::path base = fs::path(dir) / root["out"].as<std::string>();
  plan.concurrent = static_cast<int>(concurrent);
  plan.out = base.lexically_normal().string();
  // `set`: settings of every trial; `grid`: settings whose values are crossed with the
  // rest (common/config/trial_settings.h paths, e.g. algorithm.lcf_learning_rate).
  auto scalar = [](const YAML::Node& n) { return n.IsScalar() ? n.Scalar() : std::string(); };
  std::vector<std::string> fixed;
  if (const YAML::Node n = root["set"]) {
    if (!n.IsMap()) return Status::Invalid(path + ": 'set' must be a mapping of settings");
    for (const auto& kv : n) fixed.push_back(kv.first.as<std::string>() + "=" + scalar(kv.second));
  }
  plan.fixed_sets = fixed;
  // Every combination of the grid's values: a list of (label, assignments).
  std::vector<std::pair<std::string, std::vector<std::string>>> points = {{"", {}}};
  if (const YAML::Node n = root["grid"]) {
    if (!n.IsMap()) return Status::Invalid(path + ": 'grid' must map settings to lists of values");
    for (const auto& kv : n) {
      const std::string key = kv.first.as<std::string>();
      if (!kv.second.IsSequence() || kv.second.size() == 0)
        return Status::Invalid(path + ": grid '" + key + "' must be a non-empty list");
      const std::string leaf = key.substr(key.rfind('.') + 1);
      std::vector<std::pair<std::string, std::vector<std::string>>> crossed;
      for (const auto& [label, sets] : points)
        for (const auto& v : kv.second) {
          auto more = sets;
          more.push_back(key + "=" + scalar(v));
          crossed.push_back({label + (label.empty() ? "" : ",") + leaf + "=" + scalar(v), more});
        }
      points = std::move(crossed);
    }
  }
  // Each setting is checked here, so that a typo names its key before anything runs.
  for (const auto& [label, sets] : points) {
    proto::TrialConfig probe;
    for (const auto& a : fixed)
      if (Status st = config::SetField(&probe, a); !st.ok())
        return Status::Invalid(path + ": set: " + st.message());
    for (const auto& a : sets)
      if (Status st = config::SetField(&probe, a); !st.ok())
        return Status::Invalid(path + ": grid: " + st.message());
  }
  for (const auto& scenario : scenarios)
    for (const auto& seed : seeds)
      for (const auto& [point, point_sets] : points)
        for (const auto& algo : algorithms) {
          SweepTrial t;
          t.shorthands = {{"--env", scenario}, {"--algo", algo}, {"--seed", seed}};
          t.shorthands.insert(t.shorthands.end(), fixed_shorthands.begin(), fixed_shorthands.end());
          t.settings = settings;
          t.sets.insert(t.sets.end(), fixed.begin(), fixed.end());
          t.sets.insert(t.sets.end(), point_sets.begin(), point_sets.end());
          const fs::path folder =
              point.empty() ? base / scenario / algo : base / scenario / algo / point;
          t.out = (folder / ("seed_" + seed)).lexically_normal().string();
          t.label = scenario + "/" + algo + (point.empty() ? "" : "/" + point) + "/" + seed;
          plan.trials.push_back(t);
        }
  // Each trial resolved as copo train will resolve it, so that what the real run would
  // refuse (more agents than the scenario holds) is refused now, and so that two entries
  // of the grid that are one trial (seeds 1 and 01, a name listed twice) are caught.
  std::vector<proto::TrialConfig> resolved;
  for (SweepTrial& t : plan.trials) {
    auto trial = ResolveTrial(t);
    if (!trial.ok())
      return Status::Invalid(path + ": trial " + t.label + ": " + trial.status().message());
    t.scenario = trial->env().scenario();
    t.algorithm = trial->algorithm().name();
    t.seed = trial->algorithm().seed();
    t.steps = trial->total_env_steps();
    t.workers = trial->workers();
    t.learner_threads = trial->algorithm().threads();
    trial->clear_out_dir();
    for (size_t k = 0; k < resolved.size(); ++k)
      if (google::protobuf::util::MessageDifferencer::Equals(resolved[k], trial.value()))
        return Status::Invalid(path + ": trials " + plan.trials[k].label + " and " + t.label +
                               " are the same trial (same settings and seed); list each once");
    resolved.push_back(std::move(trial.value()));
  }
  return plan;
}

Status RunSweep(const std::string& path, bool dry_run, bool resume, const LaunchOptions& launch,
                bool no_train) {
  auto plan = ReadSweepFile(path);
  if (!plan.ok()) return plan.status();
  if (launch.launcher != "local") {
    ClusterPlan cluster;
    cluster.name = plan->name;
    cluster.results = plan->out;
    cluster.trials = plan->trials;
    cluster.report_args = {"sweep", fs::absolute(path).lexically_normal().string(), "--no-train"};
    cluster.command = "copo sweep " + ShellQuote(path) + " --launcher " + launch.launcher;
    return launch.launcher == "slurm" ? LaunchOnSlurm(cluster, launch, dry_run)
                                      : PrintKubernetesJobs(cluster, launch, dry_run);
  }
  if (no_train) {
    size_t done = 0;
    for (const SweepTrial& t : plan->trials) {
      const bool finished = StepsDone(t.out) >= t.steps;
      done += finished;
      std::printf("  %-36s %s\n", t.label.c_str(),
                  finished ? "done"
                           : (std::to_string(StepsDone(t.out)) + " of " + std::to_string(t.steps) +
                              " env steps")
                                 .c_str());
    }
    if (done < plan->trials.size())
      return Status::NotFound(std::to_string(plan->trials.size() - done) + " of " +
                              std::to_string(plan->trials.size()) + " trials of sweep " +
                              plan->name + " are not done");
    std::printf("sweep %s: all %zu trials done\n", plan->name.c_str(), plan->trials.size());
    return Status::Ok();
  }
  return RunSweepPlan(plan.value(), dry_run, resume);
}

Status RunSweepPlan(const SweepPlan& p, bool dry_run, bool resume) {
  const SweepPlan* plan = &p;
  std::printf("sweep %s: %zu trials, %d at once\n", plan->name.c_str(), plan->trials.size(),
              plan->concurrent);
  std::set<std::string> profiles;
  for (const auto& t : plan->trials) {
    std::printf("  %-36s %lld steps, %d workers -> %s%s\n", t.label.c_str(),
                static_cast<long long>(t.steps), t.workers, t.out.c_str(),
                t.settings.empty() ? "" : (" (settings " + t.settings + ")").c_str());
    if (!t.settings.empty()) profiles.insert(t.settings);
  }
  // What each profile sets differently from the defaults (docs/spec.md 2.5).
  for (const std::string& name : profiles) {
    auto differ = config::ProfileDifferences(name);
    if (!differ.ok()) return differ.status();
    std::string list;
    for (const std::string& d : differ.value()) list += (list.empty() ? "" : ", ") + d;
    std::printf("  settings %s: %s\n", name.c_str(), list.empty() ? "the defaults" : list.c_str());
  }
  if (!plan->fixed_sets.empty())
    std::printf("  set in every trial: %s\n", JoinNames(plan->fixed_sets).c_str());
  // A trial already in its folder, finished or not, must be the one asked for: one trained
  // in another world or with other settings is never mixed into the results.
  for (const SweepTrial& t : plan->trials) {
    const fs::path params = fs::path(t.out) / "params.txtpb";
    if (!fs::exists(params)) continue;
    auto stored = config::ReadStoredTrial(params.string());
    if (!stored.ok()) return stored.status();
    auto asked = ResolveTrial(t);
    if (!asked.ok()) return asked.status();
    if (const auto differ = SettingsThatDiffer(stored.value(), asked.value()); !differ.empty())
      return Status::Invalid("trial " + t.label + " in " + t.out + " was trained with " +
                             JoinNames(differ) + " other than " + plan->name +
                             " asks (another world or settings profile); move it away or "
                             "give the sweep another out folder");
  }
  if (dry_run) return Status::Ok();

  // A signal stops the running trials (each `copo train` stops its learner and workers and
  // keeps its last checkpoint) instead of killing the sweep with them still running.
  const StopSignals signals;
  const std::string copo = ExecutableDir() + "/copo";
  struct Running {
    pid_t pid;
    size_t trial;
  };
  std::vector<Running> running;
  size_t next = 0;
  int failures = 0;
  Status first_failure;
  auto stop_running = [&] {
    // All asked at once, then waited for: they wind down side by side.
    for (const Running& r : running) ::kill(-r.pid, SIGTERM);
    for (const Running& r : running) Stop(r.pid, 60000);
    running.clear();
  };
  // However this function returns, no trial outlives it.
  struct Guard {
    std::function<void()> f;
    ~Guard() { f(); }
  } guard{stop_running};
  auto launch = [&](size_t i) -> Status {
    const SweepTrial& t = plan->trials[i];
    std::error_code ec;
    fs::create_directories(t.out, ec);
    const bool started = fs::exists(fs::path(t.out) / "params.txtpb");
    if (started && !resume)
      return Status::Invalid("trial folder " + t.out + " already has results; use --resume");
    std::vector<std::string> argv = TrainArgv(t, copo);
    if (started) argv.push_back("--resume");
    auto pid = Spawn(argv, (fs::path(t.out) / "train.log").string());
    if (!pid.ok()) return pid.status();
    running.push_back({pid.value(), i});
    return Status::Ok();
  };
  auto last_print = std::chrono::steady_clock::now() - std::chrono::hours(1);
  while ((next < plan->trials.size() || !running.empty()) && !StopSignal()) {
    while (next < plan->trials.size() && static_cast<int>(running.size()) < plan->concurrent) {
      const SweepTrial& t = plan->trials[next];
      if (resume && StepsDone(t.out) >= t.steps) {
        std::printf("  %s: already done\n", t.label.c_str());
        ++next;
        continue;
      }
      if (Status s = launch(next++); !s.ok()) return s;
    }
    for (size_t k = 0; k < running.size();) {
      int code;
      if (Exited(running[k].pid, &code)) {
        const SweepTrial& t = plan->trials[running[k].trial];
        if (code != 0) {
          if (++failures == 1) first_failure = StatusOfExit(code, t.label + ": " + ExitKind(code));
          std::printf("  %s: FAILED (%s): %s\n", t.label.c_str(), ExitKind(code).c_str(),
                      Tail((fs::path(t.out) / "train.log").string(), 2).c_str());
        } else {
          std::printf("  %s: done\n", t.label.c_str());
        }
        running.erase(running.begin() + k);
      } else {
        ++k;
      }
    }
    // One progress line per running trial, every few seconds.
    if (std::chrono::steady_clock::now() - last_print > std::chrono::seconds(10)) {
      for (const auto& r : running) {
        const SweepTrial& t = plan->trials[r.trial];
        std::printf("  %s: %lld / %lld env steps\n", t.label.c_str(),
                    static_cast<long long>(StepsDone(t.out)), static_cast<long long>(t.steps));
      }
      std::fflush(stdout);
      last_print = std::chrono::steady_clock::now();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  if (const int sig = StopSignal()) {
    std::printf("  stopping %zu running trial(s) at their last checkpoints\n", running.size());
    std::fflush(stdout);
    stop_running();
    return Status::Interrupted(
        "sweep " + plan->name + " interrupted by " + SignalName(sig) +
        (plan->resume_command.empty() ? std::string() : "; resume with: " + plan->resume_command));
  }
  if (failures)
    return StatusOfExit(ExitCode(first_failure),
                        std::to_string(failures) + " trial(s) failed (the first: " +
                            first_failure.message() + "); see their train.log");
  std::printf("sweep %s: all %zu trials done\n", plan->name.c_str(), plan->trials.size());
  return Status::Ok();
}

}  // namespace copo::coordinator
