#include "coordinator/experiment.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include "common/strings.h"
#include "coordinator/process.h"
#include "evaluation/metrics.h"
#include "sim/env.h"
#include "sim/scenario.h"

#ifndef COPO_SOURCE_DIR
#define COPO_SOURCE_DIR ""
#endif

namespace copo::coordinator {
namespace {

namespace fs = std::filesystem;

// Where the checked-in files live: beside the binary once installed (share/copo), else in
// the source tree this binary was built from.
std::string SharedFile(const std::string& relative) {
  const fs::path installed = fs::path(ExecutableDir()) / ".." / "share" / "copo" / relative;
  if (fs::exists(installed)) return installed.lexically_normal().string();
  return (fs::path(COPO_SOURCE_DIR) / relative).string();
}

std::string DefaultExperimentDir() {
  if (fs::is_directory("experiments")) return "experiments";
  return SharedFile("experiments");
}

StatusOr<ExperimentTest> ParseTest(const YAML::Node& n, const std::string& where) {
  if (!n.IsMap()) return Status::Invalid(where + ": a test must be a mapping, e.g. {agents: 20}");
  ExperimentTest t;
  for (const auto& kv : n) {
    const std::string key = kv.first.as<std::string>();
    const std::string at = where + " (line " + std::to_string(kv.first.Mark().line + 1) + ")";
    try {
      if (key == "agents") {
        t.agents = kv.second.as<int>();
        if (t.agents < 1 || t.agents > 1000)
          return Status::Invalid(at + ": 'agents' must be in 1 .. 1000");
      } else if (key == "heuristic_fraction") {
        t.heuristic_fraction = kv.second.as<double>();
        if (!(t.heuristic_fraction >= 0 && t.heuristic_fraction <= 1))
          return Status::Invalid(at + ": 'heuristic_fraction' must be in [0, 1]");
      } else if (key == "lcf") {
        t.lcf_degrees = kv.second.as<double>();
        if (!(t.lcf_degrees >= -90 && t.lcf_degrees <= 90))
          return Status::Invalid(at + ": 'lcf' must be in [-90, 90] degrees");
      } else if (key == "scenarios") {
        if (!kv.second.IsSequence() || kv.second.size() == 0)
          return Status::Invalid(at + ": 'scenarios' must be a non-empty list");
        const auto known = sim::ScenarioNames();
        for (const auto& v : kv.second) {
          t.scenarios.push_back(v.as<std::string>());
          if (std::find(known.begin(), known.end(), t.scenarios.back()) == known.end())
            return Status::Invalid(at + ": " + UnknownName("scenario", t.scenarios.back(), known));
        }
      } else if (key == "checkpoint") {
        const std::string which = kv.second.as<std::string>();
        if (which != "best" && which != "latest")
          return Status::Invalid(at + ": 'checkpoint' must be best or latest, not '" + which + "'");
        t.best_checkpoint = which == "best";
      } else {
        return Status::Invalid(at + ": unknown test key '" + key +
                               "'; valid: agents, heuristic_fraction, lcf, scenarios, checkpoint");
      }
    } catch (const YAML::Exception&) {
      return Status::Invalid(at + ": '" + key + "' must be " +
                             (key == "checkpoint" ? "best or latest" : "a number"));
    }
  }
  // The same label copo eval gives these options, so results name their test alike.
  EvalOptions e;
  e.agents = t.agents;
  e.heuristic_fraction = t.heuristic_fraction;
  e.lcf_degrees = t.lcf_degrees;
  if (t.best_checkpoint) e.checkpoint = "checkpoints/best";
  t.name = TestLabel(e);
  return t;
}

// Keeps the trials whose field is in `only`; every value of `only` must occur.
Status Restrict(std::vector<SweepTrial>* trials, const std::vector<std::string>& only,
                const char* what, std::string (*field)(const SweepTrial&)) {
  if (only.empty()) return Status::Ok();
  std::set<std::string> present;
  for (const auto& t : *trials) present.insert(field(t));
  for (const auto& v : only)
    if (!present.count(v))
      return Status::Invalid("--" + std::string(what) + " " + v + " is not in this profile (" +
                             JoinNames(std::vector<std::string>(present.begin(), present.end())) +
                             ")");
  std::erase_if(*trials, [&](const SweepTrial& t) {
    return std::find(only.begin(), only.end(), field(t)) == only.end();
  });
  return Status::Ok();
}

std::string EvalPath(const SweepTrial& t, const ExperimentTest& test, const char* ext) {
  return (fs::path(t.out) / "eval" / (test.name + ext)).string();
}

// A test result is current when it is newer than the population it tested (the trial's
// latest checkpoint); or, once the trial has finished and its checkpoints were removed (an
// archived trial: progress.csv, settings and test results kept), whatever result it has.
bool TestIsCurrent(const SweepTrial& t, const ExperimentTest& test) {
  std::error_code ec;
  const auto result = fs::last_write_time(EvalPath(t, test, ".json"), ec);
  if (ec) return false;
  const fs::path checkpoints = fs::path(t.out) / "checkpoints";
  if (!fs::exists(checkpoints, ec) && StepsDone(t.out) >= t.steps) return true;
  const auto ckpt = fs::last_write_time(checkpoints / "latest", ec);
  return !ec && result >= ckpt;
}

bool TestApplies(const ExperimentTest& test, const SweepTrial& t) {
  return test.scenarios.empty() || std::find(test.scenarios.begin(), test.scenarios.end(),
                                             t.scenario) != test.scenarios.end();
}

// The grid filters given on the command line, as flag and comma-joined list: the resume
// command and the cluster's report job repeat them.
std::vector<std::pair<std::string, std::string>> FilterFlags(const ExperimentOptions& opt) {
  std::vector<std::pair<std::string, std::string>> flags;
  for (const auto& [flag, values] :
       {std::pair{"--algorithms", &opt.only_algorithms},
        std::pair{"--scenarios", &opt.only_scenarios}, std::pair{"--seeds", &opt.only_seeds}})
    if (!values->empty()) {
      std::string list;
      for (const auto& v : *values) list += (list.empty() ? "" : ",") + v;
      flags.emplace_back(flag, list);
    }
  return flags;
}

}  // namespace

std::vector<std::string> ExperimentNames(const std::string& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

StatusOr<ExperimentPlan> ReadExperiment(const std::string& name, const std::string& profile,
                                        const std::string& dir_in, const std::string& out) {
  const std::string dir = dir_in.empty() ? DefaultExperimentDir() : dir_in;
  std::string path = name;
  if (fs::path(name).extension() != ".yaml") {
    path = (fs::path(dir) / (name + ".yaml")).string();
    if (!fs::exists(path))
      return Status::NotFound("unknown experiment '" + name + "' (no " + path +
                              "); valid: " + JoinNames(ExperimentNames(dir)));
  }
  auto loaded = LoadYamlMapping(path);
  if (!loaded.ok()) return loaded.status();
  const YAML::Node& root = loaded.value();
  static const std::set<std::string> kKeys = {"title", "episodes", "tests", "profiles"};
  for (const auto& kv : root)
    if (!kKeys.count(kv.first.as<std::string>()))
      return Status::Invalid(path + ": unknown key '" + kv.first.as<std::string>() + "' (line " +
                             std::to_string(kv.first.Mark().line + 1) + ")");
  ExperimentPlan plan;
  plan.file = path;
  plan.name = fs::path(path).stem().string();
  plan.profile = profile;
  plan.title = root["title"] ? root["title"].as<std::string>() : plan.name;
  if (root["episodes"]) {
    try {
      plan.episodes = root["episodes"].as<int>();
    } catch (const YAML::Exception&) {
      plan.episodes = 0;
    }
    if (plan.episodes < 1 || plan.episodes > 100000)
      return Status::Invalid(path + ": 'episodes' must be an integer in 1 .. 100000");
  }
  const YAML::Node tests = root["tests"];
  if (!tests) {
    plan.tests.push_back(ParseTest(YAML::Node(YAML::NodeType::Map), path).value());
  } else {
    if (!tests.IsSequence() || tests.size() == 0)
      return Status::Invalid(path + ": 'tests' must be a non-empty list");
    for (const auto& n : tests) {
      auto t = ParseTest(n, path);
      if (!t.ok()) return t.status();
      plan.tests.push_back(t.value());
    }
  }
  const YAML::Node profiles = root["profiles"];
  if (!profiles || !profiles.IsMap() || profiles.size() == 0)
    return Status::Invalid(path + ": 'profiles' must map profile names (full, reduced) to grids");
  std::vector<std::string> names;
  for (const auto& kv : profiles) names.push_back(kv.first.as<std::string>());
  if (!profiles[profile])
    return Status::Invalid(path + ": no profile '" + profile + "'; valid: " + JoinNames(names));
  // --out replaces the profile's folder; a relative one is taken from the working folder.
  YAML::Node grid = YAML::Clone(profiles[profile]);
  const std::string base = out.empty() ? fs::path(path).parent_path().string() : "";
  if (!out.empty()) grid["out"] = out;
  auto sweep = ParseSweep(grid, path + " profile " + profile, base, {});
  if (!sweep.ok()) return sweep.status();
  plan.sweep = std::move(sweep.value());
  plan.sweep.name = plan.name + " (" + profile + ")";
  plan.out = (fs::path(base) / grid["out"].as<std::string>()).lexically_normal().string();
  return plan;
}

Status RunExperiment(const ExperimentOptions& opt) {
  auto read = ReadExperiment(opt.name, opt.profile, opt.dir, opt.out);
  if (!read.ok()) return read.status();
  ExperimentPlan& plan = read.value();
  auto& trials = plan.sweep.trials;
  if (Status s = Restrict(&trials, opt.only_algorithms, "algorithms",
                          [](const SweepTrial& t) { return t.algorithm; });
      !s.ok())
    return s;
  if (Status s = Restrict(&trials, opt.only_scenarios, "scenarios",
                          [](const SweepTrial& t) { return t.scenario; });
      !s.ok())
    return s;
  if (Status s = Restrict(&trials, opt.only_seeds, "seeds",
                          [](const SweepTrial& t) { return std::to_string(t.seed); });
      !s.ok())
    return s;
  // A test the scenario cannot hold (too many agents) fails now, not hours into the run.
  std::set<std::pair<std::string, int>> sizes;
  for (const auto& t : trials)
    for (const auto& test : plan.tests)
      if (test.agents > 0 && TestApplies(test, t)) sizes.insert({t.scenario, test.agents});
  for (const auto& [scenario, agents] : sizes) {
    proto::EnvConfig config;
    config.set_scenario(scenario);
    config.set_num_agents(agents);
    if (auto env = sim::MultiAgentEnv::Create(config); !env.ok())
      return Status::Invalid(plan.file + ": test agents=" + std::to_string(agents) + " on " +
                             scenario + ": " + env.status().message());
  }
  // An experiment always continues what it has: the same command resumes it.
  plan.sweep.resume_command =
      "copo experiment " + ShellQuote(opt.name) + " --profile " + ShellQuote(opt.profile);
  if (!opt.dir.empty()) plan.sweep.resume_command += " --dir " + ShellQuote(opt.dir);
  if (!opt.out.empty()) plan.sweep.resume_command += " --out " + ShellQuote(opt.out);
  for (const auto& [flag, list] : FilterFlags(opt))
    plan.sweep.resume_command += " " + flag + " " + ShellQuote(list);
  // (As a YAML comment when the output is the Kubernetes manifests.)
  std::printf("%sexperiment %s, profile %s (%s): %s\n", opt.launch.launcher == "k8s" ? "# " : "",
              plan.name.c_str(), plan.profile.c_str(), plan.file.c_str(), plan.title.c_str());
  if (opt.launch.launcher != "local") {
    ClusterPlan cluster;
    cluster.name = plan.name + "-" + plan.profile;
    cluster.results = plan.out;
    cluster.trials = trials;
    const std::string out = fs::absolute(plan.out).lexically_normal().string();
    // The image ships the experiments (share/copo): a pod names the experiment; a node of
    // a Slurm cluster reads the file this command read (it must be on shared storage too).
    const std::string file = fs::absolute(plan.file).lexically_normal().string();
    const bool shipped =
        fs::path(file).parent_path() == fs::absolute(DefaultExperimentDir()).lexically_normal();
    cluster.report_args = {"experiment", opt.launch.launcher == "k8s" && shipped ? plan.name : file,
                           "--profile",  opt.profile,
                           "--out",      out,
                           "--no-train"};
    for (const auto& [flag, list] : FilterFlags(opt))
      cluster.report_args.insert(cluster.report_args.end(), {flag, list});
    cluster.command = plan.sweep.resume_command + " --launcher " + opt.launch.launcher;
    return opt.launch.launcher == "slurm" ? LaunchOnSlurm(cluster, opt.launch, opt.dry_run)
                                          : PrintKubernetesJobs(cluster, opt.launch, opt.dry_run);
  }
  if (opt.no_train) {
    std::vector<std::string> unfinished;
    for (const SweepTrial& t : trials)
      if (StepsDone(t.out) < t.steps) unfinished.push_back(t.label);
    if (!unfinished.empty())
      return Status::NotFound(std::to_string(unfinished.size()) + " of " +
                              std::to_string(trials.size()) + " trials are not trained yet (" +
                              JoinNames(unfinished) + "); nothing is tested before all are");
  } else if (Status s = RunSweepPlan(plan.sweep, opt.dry_run, /*resume=*/true); !s.ok()) {
    return s;
  }
  std::vector<std::string> test_names;
  for (const auto& t : plan.tests) test_names.push_back(t.name);
  std::printf("tests of every population, %d episodes each: %s\n", plan.episodes,
              JoinNames(test_names).c_str());
  size_t evaluations = 0;
  for (const auto& t : trials)
    for (const auto& test : plan.tests) evaluations += TestApplies(test, t);
  std::printf("%zu evaluations; report -> %s/report_%s.md, figures -> %s/figures_%s/\n",
              evaluations, plan.out.c_str(), plan.name.c_str(), plan.out.c_str(),
              plan.name.c_str());
  if (opt.dry_run) return Status::Ok();

  std::vector<std::string> dirs;
  for (const SweepTrial& t : trials) {
    dirs.push_back(t.out);
    std::error_code ec;
    fs::create_directories(fs::path(t.out) / "eval", ec);
    if (ec) return Status::IoError("cannot create " + t.out + "/eval: " + ec.message());
    for (const ExperimentTest& test : plan.tests) {
      if (!TestApplies(test, t)) continue;
      if (!opt.retest && TestIsCurrent(t, test)) {
        std::printf("  %s / %s: tested already\n", t.label.c_str(), test.name.c_str());
        continue;
      }
      EvalOptions e;
      e.checkpoint =
          test.best_checkpoint ? (fs::path(t.out) / "checkpoints" / "best").string() : t.out;
      e.episodes = plan.episodes;
      // Test episodes use seeds no training episode of this trial used.
      e.seed = 1000000000ULL + t.seed * 100000ULL;
      e.agents = test.agents;
      e.heuristic_fraction = test.heuristic_fraction;
      e.lcf_degrees = test.lcf_degrees;
      auto r = Evaluate(e);
      if (!r.ok())
        return Status::Invalid(t.label + " / " + test.name + ": " + r.status().message());
      if (Status s =
              evaluation::WriteJson(EvalPath(t, test, ".json"), r->label, r->scores, r->summary);
          !s.ok())
        return s;
      if (Status s = evaluation::WriteCsv(EvalPath(t, test, ".csv"), r->scores, r->summary);
          !s.ok())
        return s;
      std::printf("  %s / %s: success rate %.3f +- %.3f, efficiency %.4f, safety %.2f\n",
                  t.label.c_str(), test.name.c_str(), r->summary.success_rate.mean,
                  r->summary.success_rate.std, r->summary.efficiency.mean, r->summary.safety.mean);
      std::fflush(stdout);
    }
  }
  const std::string report = (fs::path(plan.out) / ("report_" + plan.name + ".md")).string();
  const std::string figures = (fs::path(plan.out) / ("figures_" + plan.name)).string();
  if (Status s = RunPlot(dirs, figures, report, plan.title + " (" + plan.profile + " profile)",
                         test_names);
      !s.ok())
    return s;
  std::printf("wrote the report %s\n", report.c_str());
  return Status::Ok();
}

Status RunPlot(const std::vector<std::string>& results, const std::string& out,
               const std::string& report, const std::string& title,
               const std::vector<std::string>& tests, const std::string& table1) {
  const char* env_script = std::getenv("COPO_PLOT_SCRIPT");
  const std::string script = env_script ? env_script : SharedFile("plot/copo_plot.py");
  if (!fs::exists(script))
    return Status::NotFound("the plotting script " + script +
                            " is missing (set COPO_PLOT_SCRIPT to plot/copo_plot.py)");
  // Debian's python3: the one that has python3-matplotlib and python3-pandas.
  std::vector<std::string> argv = {"/usr/bin/python3", script};
  argv.insert(argv.end(), results.begin(), results.end());
  if (!out.empty()) argv.insert(argv.end(), {"--out", out});
  if (!report.empty()) argv.insert(argv.end(), {"--report", report});
  if (!title.empty()) argv.insert(argv.end(), {"--title", title});
  if (!table1.empty()) argv.insert(argv.end(), {"--table1", table1});
  if (!tests.empty()) {
    std::string list;
    for (const auto& t : tests) list += (list.empty() ? "" : ",") + t;
    argv.insert(argv.end(), {"--tests", list});
  }
  char err_path[] = "/tmp/copo-plot-XXXXXX";
  const int err_fd = mkstemp(err_path);
  if (err_fd < 0) return Status::IoError("cannot create a temporary file");
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(err_fd, 2);
    std::vector<char*> args;
    for (auto& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    execv(args[0], args.data());
    std::fprintf(stderr, "copo plot: error: cannot run /usr/bin/python3\n");
    _exit(127);
  }
  close(err_fd);
  int status = 0;
  if (pid < 0 || waitpid(pid, &status, 0) < 0) {
    unlink(err_path);
    return Status::IoError("cannot start the plotting script");
  }
  std::string last;
  {
    std::ifstream f(err_path);
    for (std::string line; std::getline(f, line);)
      if (!line.empty()) last = line;
  }
  unlink(err_path);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return Status::Ok();
  const std::string prefix = "copo plot: error: ";
  if (last.rfind(prefix, 0) == 0) last = last.substr(prefix.size());
  return Status::Invalid(last.empty() ? "the plotting script failed" : last);
}

}  // namespace copo::coordinator
