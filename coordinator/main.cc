// The user-facing `copo` command.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "common/config/trial_file.h"
#include "common/config/trial_settings.h"
#include "common/logging/log.h"
#include "common/nn/blas_bench.h"
#include "common/strings.h"
#include "common/transport/keys.h"
#include "coordinator/bench_learner.h"
#include "coordinator/bench_sim.h"
#include "coordinator/bench_train.h"
#include "coordinator/commands.h"
#include "coordinator/experiment.h"
#include "coordinator/launcher.h"
#include "coordinator/shorthands.h"
#include "coordinator/sweep.h"
#include "coordinator/transplant.h"
#include "coordinator/trial_runner.h"
#include "learner/replay.h"
#include "learner/server.h"

#ifndef COPO_VERSION  // set from project(copo VERSION ...) in the top-level CMakeLists.txt
#define COPO_VERSION "unknown"
#endif

namespace {

copo::Status RunKeygen(const std::string& dir, const std::vector<std::string>& clients) {
  if (copo::Status s = copo::transport::GenerateKeysDir(dir, clients); !s.ok()) return s;
  std::printf(
      "wrote CURVE keys to %s: learner.key/.pub and %zu client pair(s), authorised in %s/%s\n"
      "copy learner.pub and a client's .key/.pub to each worker machine; keep learner.key on the "
      "learner\n",
      dir.c_str(), clients.size(), dir.c_str(), copo::transport::kAuthorisedDir);
  return copo::Status::Ok();
}

copo::Status RunReplay(const std::string& stream, const std::string& trial_path,
                       const std::string& compare) {
  auto trial = copo::config::ReadStoredTrial(trial_path);
  if (!trial.ok()) return trial.status();
  // The live learner's BLAS threading (learner_main.cc), or the sums come out otherwise.
  copo::nn::SetBlasThreads(1);
  auto r = copo::learner::Replay(trial.value(), stream, [](int64_t it, const auto& s) {
    std::printf("iteration %lld: %d samples, kl %.5f, policy loss %.4f, lcf mu %.2f deg\n",
                static_cast<long long>(it), s.samples, s.kl, s.policy_loss, s.lcf_mu * 90);
  });
  if (!r.ok()) return r.status();
  std::printf(
      "replayed %lld iterations, %lld env steps, %lld fragment messages dropped; batch hash "
      "%016llx, policy hash %016llx\n",
      static_cast<long long>(r->iterations), static_cast<long long>(r->env_steps),
      static_cast<long long>(r->dropped), static_cast<unsigned long long>(r->batch_hash),
      static_cast<unsigned long long>(r->policy_hash));
  if (compare.empty()) return copo::Status::Ok();
  auto ckpt = copo::learner::ReadLatestCheckpoint(compare);
  if (!ckpt.ok()) return ckpt.status();
  auto algo =
      copo::learner::Algorithm::Create(ckpt->algorithm(), ckpt->obs_dim(), ckpt->extra_dim());
  if (!algo.ok()) return algo.status();
  if (copo::Status s = algo.value()->Load(ckpt.value()); !s.ok()) return s;
  const uint64_t live = copo::learner::PolicyHash(*algo.value());
  if (live != r->policy_hash)
    return copo::Status::Invalid("the replay's policy differs from " + compare + "'s checkpoint");
  std::printf("the replay ends with exactly the learner's policy (%016llx)\n",
              static_cast<unsigned long long>(live));
  return copo::Status::Ok();
}

// A whole number in lo .. hi, checked on the text: CLI11 itself clamps a value beyond the
// type's range (strtoll) and wraps a negative one into an unsigned option.
CLI::Validator IntegerIn(int64_t lo, uint64_t hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        const std::string range = std::to_string(lo) + " .. " + std::to_string(hi);
        const bool negative = !text.empty() && text[0] == '-';
        const size_t digits = negative ? 1 : 0;
        if (text.size() == digits ||
            text.find_first_not_of("0123456789", digits) != std::string::npos)
          return "'" + text + "' is not a whole number in " + range;
        errno = 0;
        bool in_range;
        if (negative) {
          const long long v = std::strtoll(text.c_str(), nullptr, 10);
          in_range = errno != ERANGE && v >= lo;
        } else {
          const unsigned long long v = std::strtoull(text.c_str(), nullptr, 10);
          in_range = errno != ERANGE && v <= hi && (lo <= 0 || v >= static_cast<uint64_t>(lo));
        }
        return in_range ? "" : text + " is out of range " + range;
      },
      "INT in " + std::to_string(lo) + " .. " + std::to_string(hi));
}
constexpr uint64_t kMaxSeed = std::numeric_limits<uint64_t>::max();

// --policy-npz and its LCF settings, shared by eval and render.
void AddNpzOptions(CLI::App* cmd, copo::coordinator::PopulationSource* src) {
  cmd->add_option("--policy-npz", src->policy_npz,
                  "a .npz policy (CoPO-repo TensorFlow or torch layout, or copo export)");
  cmd->add_option("--lcf-mean", src->lcf_mean,
                  "with a CoPO .npz: every agent's LCF, phi units (1 = 90 deg; default: the "
                  "file's copo/lcf_mean, else the authors' published mean for their file, "
                  "else 0)");
  cmd->add_option("--lcf-std", src->lcf_std,
                  "with a CoPO .npz: draw each agent's LCF from N(mean, std) instead");
  cmd->add_option(
         "--world", src->world,
         "metadrive (0.2.5), pgdrive2021 (pgdrive's multi-agent envs of mid 2021, where "
         "the CoPO authors' populations learned: its ego-state encoding, vehicle, "
         "per-agent toll counter and rules), or auto (a .npz's markers, else pgdrive2021; a "
         "checkpoint's trial settings)")
      ->check(CLI::IsMember(copo::coordinator::WorldVersionNames()));
  cmd->add_option("--obs-encoding", src->obs_encoding,
                  "only the ego-state encoding: metadrive (0.2.5) or pgdrive2021, over --world; "
                  "auto: the world's")
      ->check(CLI::IsMember(copo::coordinator::WorldVersionNames()));
  cmd->add_option("--vehicle", src->vehicle,
                  "only the vehicle: metadrive (0.2.5) or pgdrive2021, over --world; auto: the "
                  "world's")
      ->check(CLI::IsMember(copo::coordinator::WorldVersionNames()));
  cmd->add_option("--rules", src->rules,
                  "only the rules (env.pgdrive_2021_rules: speed reward, slot jitter, lane "
                  "heading test, line width, parking spaces): metadrive (0.2.5) or pgdrive2021, "
                  "over --world; auto: the world's")
      ->check(CLI::IsMember(copo::coordinator::WorldVersionNames()));
  cmd->add_option("--line-cut", src->line_cut,
                  "only the lane-line boxes (env.pgdrive_2021_line_cut): pgdrive2021 (pgdrive's "
                  "before 2021-07-29: straight broken lines unbroken) or metadrive (both "
                  "worlds' default); auto: the population's")
      ->check(CLI::IsMember(copo::coordinator::WorldVersionNames()));
  cmd->add_option("--env-set", src->env_set,
                  "FIELD=VALUE: an env setting over the world (repeatable), e.g. "
                  "reference_lane_nearest=true");
  cmd->add_option("--lidar-mask", src->lidar_mask,
                  "only the lidar (env.lidar_cast_every_beam): metadrive (MetaDrive 0.2.5's "
                  "detector mask, pgdrive's in the world of 2021: booths half seen) or "
                  "every-beam (copo's before issue 22); auto: the population's")
      ->check(CLI::IsMember(copo::coordinator::LidarMaskNames()));
  cmd->add_option("--parking-spaces", src->parking_spaces,
                  "only the Parking Lot's spaces (env.parking_space_reserve_on_spawn): metadrive "
                  "(held only as destinations) or copo (a starting car holds its space; before "
                  "issue 22); auto: the population's")
      ->check(CLI::IsMember(copo::coordinator::ParkingSpacesNames()));
}

// Where the trials of an experiment or a sweep run (coordinator/launcher.h).
void AddLaunchOptions(CLI::App* cmd, copo::coordinator::LaunchOptions* l) {
  cmd->add_option("--launcher", l->launcher,
                  "local (here, the default), slurm (a job array of the trials not yet done, "
                  "then a report job) or k8s (an Indexed Job, printed with --dry-run); "
                  "deploy/README.md")
      ->check(CLI::IsMember(copo::coordinator::LauncherNames()));
  cmd->add_option("--partition", l->partition, "slurm: the partition of every job");
  cmd->add_option("--max-concurrent", l->max_concurrent,
                  "slurm, k8s: trials running at once (0: as many as the cluster gives)")
      ->check(CLI::Range(0, 100000));
  cmd->add_option("--time", l->time_limit, "slurm: each task's time limit (sbatch --time)");
  cmd->add_option("--slurm-arg", l->slurm_args,
                  "slurm: one more sbatch option for the trials, e.g. --slurm-arg=--mem=8G "
                  "(repeatable)");
  cmd->add_option("--image", l->image, "k8s: the container image (deploy/Dockerfile)");
  cmd->add_option("--claim", l->claim, "k8s: the shared results PersistentVolumeClaim");
}

// The words before the first option name subcommands (`copo bench sim ...`): an unknown
// one is refused here, with the nearest command name, before CLI11 would call it an
// unexpected argument. Returns an empty string when every such word is a command.
std::string UnknownCommand(CLI::App& app, int argc, char** argv) {
  CLI::App* at = &app;
  std::string path = "copo";
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word.empty() || word[0] == '-') continue;
    const auto subcommands = at->get_subcommands([](CLI::App*) { return true; });
    if (subcommands.empty()) break;  // a command's own arguments from here on
    CLI::App* next = nullptr;
    std::string nearest, names;
    size_t best = std::string::npos;
    for (CLI::App* sub : subcommands) {
      const std::string& name = sub->get_name();
      if (name == word) next = sub;
      names += (names.empty() ? "" : ", ") + name;
      if (const size_t d = copo::EditDistance(word, name); d < best) best = d, nearest = name;
    }
    if (next) {
      at = next;
      path += " " + word;
      continue;
    }
    std::string message = "unknown command '" + word + "'";
    if (path != "copo") message = "unknown '" + path + "' command '" + word + "'";
    if (best <= 2 && best < word.size())
      message += " (did you mean '" + nearest + "'?)";
    else
      message += " (commands: " + names + ")";
    return message;
  }
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  using namespace copo::coordinator;
  {
    auto flag = copo::logging::TakeLevelOption(&argc, argv);
    auto level = flag.ok() ? copo::logging::LevelFrom(flag.value()) : flag.status();
    if (!level.ok()) {
      std::fprintf(stderr, "copo: error: %s\n", level.status().message().c_str());
      return copo::ExitCode(level.status());
    }
    copo::logging::Start("copo", level.value());
  }
  CLI::App app{"copo: CoPO traffic simulation and multi-agent learning", "copo"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("copo ") + COPO_VERSION,
                       "print the version and exit");
  app.footer(
      "--log-level LEVEL, anywhere on the line (default: COPO_LOG_LEVEL, else info): "
      "trace, debug, info, warn, error or off");

  EvalOptions eval;
  CLI::App* eval_cmd =
      app.add_subcommand("eval", "run whole episodes and print the test metrics of docs/spec.md 3");
  eval_cmd->add_option("--env", eval.scenario, "scenario name (default with --checkpoint: its)");
  eval_cmd->add_option("--policy", eval.policy, "heuristic | random");
  eval_cmd->add_option("--checkpoint", eval.checkpoint,
                       "a results folder: its trained population drives every agent");
  AddNpzOptions(eval_cmd, &eval);
  eval_cmd->add_option("--heuristic-fraction", eval.heuristic_fraction,
                       "with --checkpoint: this share of the agents driven by the heuristic");
  eval_cmd->add_option("--lcf", eval.lcf_degrees,
                       "with --checkpoint: every agent's LCF, degrees (paper Fig. 3)");
  eval_cmd->add_flag("--cross-scenario", eval.cross_scenario,
                     "with --checkpoint and --env: test the population in another scenario");
  eval_cmd->add_option("--episodes", eval.episodes, "test episodes (stochastic actions)")
      ->check(CLI::Range(1, 100000));
  eval_cmd->add_option("--seed", eval.seed, "seed of the first episode (then seed + 1, ...)")
      ->check(IntegerIn(0, kMaxSeed));
  eval_cmd->add_option("--agents", eval.agents, "num_agents (0: the scenario's default)");
  eval_cmd->add_flag("--json", eval.json, "one JSON object per episode and a summary");
  eval_cmd->add_option("--csv", eval.csv, "also write one row per episode, then mean and std");
  eval_cmd->add_option("--agents-csv", eval.agents_csv,
                       "also write one row per agent: spawn, route, end event, place and step, "
                       "and a crash's nearest other car");
  eval_cmd->add_flag("--reference-stats", eval.reference_stats,
                     "also print how often MetaDrive's reference lane is not the route road's "
                     "nearest lane, and which lanes it takes");

  RenderCommandOptions render;
  CLI::App* render_cmd =
      app.add_subcommand("render", "draw one episode: trajectories PNG, optional MP4");
  render_cmd->add_option("--env", render.scenario,
                         "scenario name (default with --checkpoint: its)");
  render_cmd->add_option("--policy", render.policy, "heuristic | random");
  render_cmd->add_option("--checkpoint", render.checkpoint,
                         "a results folder: its trained population drives every agent");
  AddNpzOptions(render_cmd, &render);
  render_cmd->add_flag("--cross-scenario", render.cross_scenario,
                       "with --checkpoint and --env: draw the population in another scenario");
  render_cmd->add_option("--seed", render.seed, "episode seed")->check(IntegerIn(0, kMaxSeed));
  render_cmd->add_option("--agents", render.agents, "num_agents (0: the scenario's default)");
  render_cmd->add_option("--out", render.png, "trajectories picture (.png)")->required();
  render_cmd->add_option("--video", render.mp4, "also write the episode as a video (.mp4)");
  render_cmd->add_option("--snapshot", render.snapshot_png,
                         "also write the 25-past / 25-future view at --snapshot-step (.png)");
  render_cmd->add_option("--snapshot-step", render.snapshot_step, "step of the snapshot view");
  render_cmd->add_option("--max-steps", render.max_steps,
                         "stop the episode after this many env steps (0: run it whole)");

  TrainOptions train;
  std::vector<std::string> train_sets;
  CLI::App* train_cmd = app.add_subcommand(
      "train",
      "one trial: learner and workers on this box. Any setting of the trial (see "
      "docs/settings.md) with --set PATH=VALUE or --config FILE; --resume needs only --out");
  // Each shorthand (coordinator/shorthands.h) stands for settings of the trial; those given
  // are applied after --config, as --set would be, with the schema's defaults and ranges.
  std::vector<std::pair<const Shorthand*, std::string>> shorthand_values;
  shorthand_values.reserve(Shorthands().size());
  for (const Shorthand& s : Shorthands()) {
    shorthand_values.push_back({&s, ""});
    train_cmd->add_option(s.flag, shorthand_values.back().second, s.help)->type_name(s.value_name);
  }
  train_cmd->add_option("--set", train_sets,
                        "PATH=VALUE: any setting of the trial, e.g. env.neighbour_radius_m=40, "
                        "algorithm.lcf_learning_rate=3e-4 (repeatable; after --config)");
  train_cmd->add_option(
      "--settings", train.settings,
      "a settings profile: paper (the paper's text, the defaults) or reference (the CoPO "
      "repository's scripts), docs/spec.md 2.5; under --config, the flags and --set");
  train_cmd
      ->add_option("--config", train.config,
                   "a settings file: a TrialConfig as text proto (.txtpb) or YAML / JSON "
                   "(.yaml, .json) with the same field names")
      ->check(CLI::ExistingFile);
  train_cmd->add_option("--out", train.out, "results folder")->required();
  train_cmd->add_option("--record", train.record, "tee the fragment stream to this file");
  train_cmd->add_flag("--resume", train.resume, "continue the trial in --out");
  train_cmd->add_option("--keys", train.keys, "CURVE keys directory (copo keygen)");
  train_cmd->add_flag("!--no-picture", train.picture, "skip the final trajectories picture");

  std::string export_checkpoint, export_npz;
  CLI::App* export_cmd = app.add_subcommand(
      "export", "a trained policy as .npz in the CoPO authors' TensorFlow layout");
  export_cmd->add_option("--checkpoint", export_checkpoint, "a results folder or checkpoint file")
      ->required();
  export_cmd->add_option("--npz", export_npz, "output file (.npz)")->required();

  TransplantOptions transplant;
  CLI::App* transplant_cmd = app.add_subcommand(
      "transplant",
      "every .npz population in a folder drives its scenario; a table beside MetaDrive's figures");
  transplant_cmd->add_option("dir", transplant.dir, "folder of .npz policies")->required();
  transplant_cmd->add_option("--out", transplant.out, "also write the Markdown table here");
  transplant_cmd->add_option("--episodes", transplant.episodes, "test episodes per population")
      ->check(CLI::Range(1, 10000));
  transplant_cmd->add_option("--seed", transplant.seed, "seed of the first episode")
      ->check(IntegerIn(0, kMaxSeed));
  transplant_cmd
      ->add_option("--world", transplant.world,
                   "the world, as for eval (auto: each file's markers, else pgdrive2021)")
      ->check(CLI::IsMember(copo::coordinator::WorldVersionNames()));
  transplant_cmd
      ->add_option("--obs-encoding", transplant.obs_encoding,
                   "only the ego-state encoding, as for eval")
      ->check(CLI::IsMember(copo::coordinator::WorldVersionNames()));
  transplant_cmd->add_option("--vehicle", transplant.vehicle, "only the vehicle, as for eval")
      ->check(CLI::IsMember(copo::coordinator::WorldVersionNames()));
  transplant_cmd->add_option("--rules", transplant.rules, "only the rules, as for eval")
      ->check(CLI::IsMember(copo::coordinator::WorldVersionNames()));
  transplant_cmd
      ->add_option("--line-cut", transplant.line_cut, "only the lane-line boxes, as for eval")
      ->check(CLI::IsMember(copo::coordinator::WorldVersionNames()));
  transplant_cmd->add_option("--env-set", transplant.env_set,
                             "FIELD=VALUE: an env setting over the world, as for eval");
  transplant_cmd->add_option("--lidar-mask", transplant.lidar_mask, "only the lidar, as for eval")
      ->check(CLI::IsMember(copo::coordinator::LidarMaskNames()));
  transplant_cmd
      ->add_option("--parking-spaces", transplant.parking_spaces,
                   "only the Parking Lot's spaces, as for eval")
      ->check(CLI::IsMember(copo::coordinator::ParkingSpacesNames()));

  std::string sweep_file;
  bool sweep_dry = false, sweep_resume = false, sweep_no_train = false;
  CLI::App* sweep_cmd = app.add_subcommand("sweep", "a grid of trials from a YAML file");
  sweep_cmd->add_option("file", sweep_file, "sweep file (.yaml)")->required();
  sweep_cmd->add_flag("--dry-run", sweep_dry,
                      "list the trials and stop (with --launcher: print the jobs instead)");
  sweep_cmd->add_flag("--resume", sweep_resume, "continue unfinished trials, skip finished ones");
  sweep_cmd->add_flag("--no-train", sweep_no_train,
                      "train nothing: tell which trials are done (exit 4 while some are not)");
  LaunchOptions sweep_launch;
  AddLaunchOptions(sweep_cmd, &sweep_launch);

  ExperimentOptions experiment;
  CLI::App* experiment_cmd = app.add_subcommand(
      "experiment", "one of the paper's experiments end to end: train, test, tables, figures");
  experiment_cmd
      ->add_option("name", experiment.name,
                   "experiment name (experiments/NAME.yaml) or a .yaml file")
      ->required();
  experiment_cmd->add_option("--profile", experiment.profile, "full | reduced");
  experiment_cmd->add_option("--dir", experiment.dir,
                             "folder of experiment files (default: ./experiments)");
  experiment_cmd->add_option("--out", experiment.out,
                             "results folder: trials, report and figures (default: the "
                             "profile's out, beside the experiment file)");
  experiment_cmd->add_option("--algorithms", experiment.only_algorithms, "only these algorithms")
      ->delimiter(',');
  experiment_cmd->add_option("--scenarios", experiment.only_scenarios, "only these scenarios")
      ->delimiter(',');
  experiment_cmd->add_option("--seeds", experiment.only_seeds, "only these seeds")->delimiter(',');
  experiment_cmd->add_flag("--dry-run", experiment.dry_run,
                           "list the trials and tests, run nothing");
  experiment_cmd->add_flag("--retest", experiment.retest, "rerun tests that have results");
  experiment_cmd->add_flag("--no-train", experiment.no_train,
                           "train nothing: test the trained populations and write the report "
                           "(exit 4 while a trial is unfinished)");
  AddLaunchOptions(experiment_cmd, &experiment.launch);

  std::vector<std::string> plot_dirs;
  std::string plot_out, plot_report, plot_title;
  CLI::App* plot_cmd =
      app.add_subcommand("plot", "learning curves, LCF, radar and test-sweep figures (PNG)");
  plot_cmd->add_option("results", plot_dirs, "results folders (trials or trees of trials)")
      ->required();
  plot_cmd->add_option("--out", plot_out, "folder for the figures (default: the first folder)");
  plot_cmd->add_option("--report", plot_report, "also write Markdown tables to this file");
  plot_cmd->add_option("--title", plot_title, "title of the report");

  std::string keys_out;
  std::vector<std::string> clients = {"worker"};
  CLI::App* settings_cmd = app.add_subcommand(
      "settings",
      "every setting of a trial (for --set, --config, sweep grids): path, type, default");
  CLI::App* keygen_cmd = app.add_subcommand("keygen", "CURVE keys for training across machines");
  keygen_cmd->add_option("--out", keys_out, "keys directory to create")->required();
  keygen_cmd->add_option("--client", clients, "client key pairs to make and authorise");

  std::string replay_trial, replay_stream, replay_checkpoint;
  CLI::App* replay_cmd =
      app.add_subcommand("replay", "feed a recorded fragment stream to a learner");
  replay_cmd->add_option("stream", replay_stream, "stream file (copo train --record)")->required();
  replay_cmd->add_option("--trial", replay_trial, "the trial's params.txtpb")->required();
  replay_cmd->add_option(
      "--compare", replay_checkpoint,
      "a results folder: check the replay ends with its latest checkpoint's policy");

  CLI::App* bench_cmd = app.add_subcommand("bench", "benchmarks");
  bench_cmd->require_subcommand(1);
  BenchSimOptions bench;
  CLI::App* bench_sim = bench_cmd->add_subcommand("sim", "single-thread simulator throughput");
  bench_sim->add_option("--env", bench.scenario, "scenario name");
  bench_sim->add_option("--agents", bench.agents, "num_agents (0: the scenario's default)");
  bench_sim->add_option("--steps", bench.steps, "env steps to time")
      ->check(CLI::Range(1, 10000000));
  bench_sim->add_flag("--json", bench.json, "print one JSON object");

  BenchLearnerOptions bench_learner;
  CLI::App* bench_learner_cmd =
      bench_cmd->add_subcommand("learner", "one update at the paper's scale, and inference");
  bench_learner_cmd->add_option("--algo", bench_learner.algorithm, "algorithm name");
  bench_learner_cmd->add_option("--transitions", bench_learner.transitions, "batch size")
      ->check(CLI::Range(512, 10000000));
  bench_learner_cmd->add_flag("--json", bench_learner.json, "print one JSON object");

  BenchTrainOptions bench_train;
  CLI::App* bench_train_cmd = bench_cmd->add_subcommand("train", "a real training run, end to end");
  std::vector<std::pair<std::string, std::string>> bench_train_values;
  bench_train_values.reserve(std::size(kBenchTrainShorthands));
  for (const char* flag : kBenchTrainShorthands) {
    bench_train_values.push_back({flag, ""});
    const Shorthand* s = FindShorthand(flag);
    bench_train_cmd->add_option(flag, bench_train_values.back().second, s->help)
        ->type_name(s->value_name);
  }
  bench_train_cmd->add_flag("--json", bench_train.json, "print one JSON object");

  const int kUsage = copo::ExitCode(copo::Status::Invalid(""));
  if (argc < 2) {  // no command: the usage and the list of commands
    std::fputs(app.help().c_str(), stderr);
    return kUsage;
  }
  if (const std::string unknown = UnknownCommand(app, argc, argv); !unknown.empty()) {
    std::fprintf(stderr, "copo: error: %s\n", unknown.c_str());
    return kUsage;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "copo: error: %s (see --help)\n", e.what());
    return copo::ExitCode(copo::Status::Invalid(""));
  }

  copo::Status status;
  if (*eval_cmd)
    status = RunEval(eval);
  else if (*render_cmd)
    status = RunRender(render);
  else if (*export_cmd)
    status = RunExport(export_checkpoint, export_npz);
  else if (*transplant_cmd)
    status = RunTransplant(transplant);
  else if (*train_cmd) {
    for (const auto& [shorthand, value] : shorthand_values)
      if (train_cmd->get_option(shorthand->flag)->count() > 0)
        train.shorthands.push_back({shorthand->flag, value});
    train.sets = train_sets;
    status = RunTrial(train);
  } else if (*sweep_cmd)
    status = RunSweep(sweep_file, sweep_dry, sweep_resume, sweep_launch, sweep_no_train);
  else if (*experiment_cmd)
    status = RunExperiment(experiment);
  else if (*plot_cmd)
    status = RunPlot(plot_dirs, plot_out, plot_report, plot_title);
  else if (*keygen_cmd)
    status = RunKeygen(keys_out, clients);
  else if (*settings_cmd)
    std::fputs(copo::config::DescribeSettings().c_str(), stdout);
  else if (*replay_cmd)
    status = RunReplay(replay_stream, replay_trial, replay_checkpoint);
  else if (*bench_sim)
    status = RunBenchSim(bench);
  else if (*bench_learner_cmd)
    status = RunBenchLearner(bench_learner);
  else if (*bench_train_cmd) {
    for (const auto& [flag, value] : bench_train_values)
      if (bench_train_cmd->get_option(flag)->count() > 0)
        bench_train.shorthands.push_back({flag, value});
    status = RunBenchTrain(bench_train);
  }
  if (!status.ok()) {
    copo::logging::Refusal("copo", status.message());
    return copo::ExitCode(status);
  }
  return 0;
}
