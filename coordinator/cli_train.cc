// `copo train`, `copo sweep`, `copo experiment` and `copo plot`: their options
// (coordinator/trial_runner.h, sweep.h and experiment.h run them).
#include <memory>

#include "coordinator/cli.h"
#include "coordinator/experiment.h"
#include "coordinator/sweep.h"
#include "coordinator/trial_runner.h"

namespace copo::coordinator {

Command AddTrainCommand(CLI::App& app) {
  struct Parsed {
    TrainOptions train;
    // Each shorthand and the value given for it (coordinator/shorthands.h).
    std::vector<std::pair<const Shorthand*, std::string>> shorthands;
  };
  auto p = std::make_shared<Parsed>();
  CLI::App* cmd = app.add_subcommand(
      "train",
      "one trial: learner and workers on this box. Any setting of the trial (see "
      "docs/settings.md) with --set PATH=VALUE or --config FILE; --resume needs only --out");
  // Each shorthand stands for settings of the trial; those given are applied after
  // --config, as --set would be, with the schema's defaults and ranges.
  p->shorthands.reserve(Shorthands().size());
  for (const Shorthand& s : Shorthands()) {
    p->shorthands.push_back({&s, ""});
    AddShorthandOption(cmd, s, &p->shorthands.back().second);
  }
  cmd->add_option("--set", p->train.sets,
                  "PATH=VALUE: any setting of the trial, e.g. env.neighbour_radius_m=40, "
                  "algorithm.lcf_learning_rate=3e-4 (repeatable; after --config)");
  cmd->add_option("--settings", p->train.settings,
                  "a settings profile: paper (the paper's text, the defaults) or reference (the "
                  "CoPO repository's scripts), docs/spec.md 2.5; under --config, the flags and "
                  "--set");
  cmd->add_option("--config", p->train.config,
                  "a settings file: a TrialConfig as text proto (.txtpb) or YAML / JSON "
                  "(.yaml, .json) with the same field names")
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", p->train.out, "results folder")->required();
  cmd->add_option("--record", p->train.record, "tee the fragment stream to this file");
  cmd->add_flag("--resume", p->train.resume, "continue the trial in --out");
  cmd->add_option("--keys", p->train.keys, "CURVE keys directory (copo keygen)");
  cmd->add_flag("!--no-picture", p->train.picture, "skip the final trajectories picture");
  return {cmd, [p, cmd] {
            for (const auto& [shorthand, value] : p->shorthands)
              if (cmd->get_option(shorthand->flag)->count() > 0)
                p->train.shorthands.push_back({shorthand->flag, value});
            return RunTrial(p->train);
          }};
}

Command AddSweepCommand(CLI::App& app) {
  struct Parsed {
    std::string file;
    bool dry_run = false, resume = false, no_train = false;
    LaunchOptions launch;
  };
  auto p = std::make_shared<Parsed>();
  CLI::App* cmd = app.add_subcommand("sweep", "a grid of trials from a YAML file");
  cmd->add_option("file", p->file, "sweep file (.yaml)")->required();
  cmd->add_flag("--dry-run", p->dry_run,
                "list the trials and stop (with --launcher: print the jobs instead)");
  cmd->add_flag("--resume", p->resume, "continue unfinished trials, skip finished ones");
  cmd->add_flag("--no-train", p->no_train,
                "train nothing: tell which trials are done (exit 4 while some are not)");
  AddLaunchOptions(cmd, &p->launch);
  return {cmd, [p] { return RunSweep(p->file, p->dry_run, p->resume, p->launch, p->no_train); }};
}

Command AddExperimentCommand(CLI::App& app) {
  auto opt = std::make_shared<ExperimentOptions>();
  CLI::App* cmd = app.add_subcommand(
      "experiment", "one of the paper's experiments end to end: train, test, tables, figures");
  cmd->add_option("name", opt->name, "experiment name (experiments/NAME.yaml) or a .yaml file")
      ->required();
  cmd->add_option("--profile", opt->profile, "full | reduced");
  cmd->add_option("--dir", opt->dir, "folder of experiment files (default: ./experiments)");
  cmd->add_option("--out", opt->out,
                  "results folder: trials, report and figures (default: the profile's out, "
                  "beside the experiment file)");
  cmd->add_option("--algorithms", opt->only_algorithms, "only these algorithms")->delimiter(',');
  cmd->add_option("--scenarios", opt->only_scenarios, "only these scenarios")->delimiter(',');
  cmd->add_option("--seeds", opt->only_seeds, "only these seeds")->delimiter(',');
  cmd->add_flag("--dry-run", opt->dry_run, "list the trials and tests, run nothing");
  cmd->add_flag("--retest", opt->retest, "rerun tests that have results");
  cmd->add_flag("--no-train", opt->no_train,
                "train nothing: test the trained populations and write the report (exit 4 "
                "while a trial is unfinished)");
  AddLaunchOptions(cmd, &opt->launch);
  return {cmd, [opt] { return RunExperiment(*opt); }};
}

Command AddPlotCommand(CLI::App& app) {
  struct Parsed {
    std::vector<std::string> results;
    std::string out, report, title, table1;
  };
  auto p = std::make_shared<Parsed>();
  CLI::App* cmd =
      app.add_subcommand("plot", "learning curves, LCF, radar and test-sweep figures (PNG)");
  cmd->add_option("results", p->results, "results folders (trials or trees of trials)")->required();
  cmd->add_option("--out", p->out, "folder for the figures (default: the first folder)");
  cmd->add_option("--report", p->report, "also write Markdown tables to this file");
  cmd->add_option("--title", p->title, "title of the report");
  cmd->add_option("--table1", p->table1,
                  "write only the paper's Table 1 (M1 and M2 beside the published figures, "
                  "every cell) to this file, and draw nothing");
  return {cmd, [p] { return RunPlot(p->results, p->out, p->report, p->title, {}, p->table1); }};
}

}  // namespace copo::coordinator
