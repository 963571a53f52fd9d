// `copo experiment NAME`: one of the paper's experiments, end to end. An experiment file
// (experiments/NAME.yaml) names the trials to train, in a full profile (the paper's
// protocol, for a cluster) and a reduced one (this 2-core machine, a few hours), and the
// tests to run on every trained population. The command trains what is missing (like
// `copo sweep --resume`), tests every population (like `copo eval --checkpoint`, results in
// TRIAL/eval/), then draws the figures and writes the Markdown tables (`copo plot`).
//
// The file (unknown keys and bad values are errors naming the key and the file):
//   title: "Paper Table 1: ..."     # the report's title
//   episodes: 20                    # test episodes per population and test
//   tests:                          # each population is tested with each of these
//     - {}                          # as trained
//     - {heuristic_fraction: 0.25}  # a share of the vehicles driven by the heuristic
//     - {agents: 20}                # another number of agents
//     - {lcf: 30}                   # one fixed LCF (degrees) for every agent
//     - {agents: 5, scenarios: [parkinglot]}   # only for these scenarios
//   profiles:
//     full:    {algorithms: [...], scenarios: [...], seeds: [...], steps: ..., out: ...}
//     reduced: {...}                # the keys of a sweep file (coordinator/sweep.h)
// Experiments may share an `out` folder: then they share the trained populations.
#pragma once

#include <string>
#include <vector>

#include "common/status.h"
#include "coordinator/commands.h"
#include "coordinator/launcher.h"
#include "coordinator/sweep.h"

namespace copo::coordinator {

struct ExperimentTest {
  int agents = 0;
  double heuristic_fraction = 0;
  double lcf_degrees = std::nan("");
  std::vector<std::string> scenarios;  // only for these scenarios (empty: all)
  // Test the checkpoint of the highest training success instead of the final one: the
  // population the CoPO repository's benchmark evaluates.
  bool best_checkpoint = false;
  std::string name;  // as copo eval labels it: "default", "agents=20", "checkpoint=best", ...
};

struct ExperimentPlan {
  std::string name, profile, title, file;
  int episodes = 20;
  std::vector<ExperimentTest> tests;
  SweepPlan sweep;
  std::string out;  // the profile's results folder
};

// Reads experiments/NAME.yaml from `dir` (NAME may also be a path to a .yaml file). A
// non-empty `out` replaces the profile's `out` folder (which is relative to the file).
StatusOr<ExperimentPlan> ReadExperiment(const std::string& name, const std::string& profile,
                                        const std::string& dir, const std::string& out = "");
// The experiment names in `dir`.
std::vector<std::string> ExperimentNames(const std::string& dir);

struct ExperimentOptions {
  std::string name;
  std::string profile = "reduced";
  std::string dir;  // default: ./experiments, else the source tree's
  std::string out;  // results folder (trials, report, figures); default: the profile's `out`
  std::vector<std::string> only_algorithms;  // restrict the grid
  std::vector<std::string> only_scenarios;
  std::vector<std::string> only_seeds;
  bool dry_run = false;  // list trials and tests, run nothing
  bool retest = false;   // rerun tests that already have results
  // Where the trials run (coordinator/launcher.h): here, or on a cluster's scheduler.
  LaunchOptions launch;
  // Train nothing: test what is trained and write the report; NotFound (exit 4), naming
  // them, while some trial is unfinished (the cluster's report job).
  bool no_train = false;
};
Status RunExperiment(const ExperimentOptions& opt);

// `copo plot RESULTS_DIR...`: the figures (and with `report`, the Markdown tables) of
// results folders, drawn by plot/copo_plot.py with Debian's python3-matplotlib; `tests`,
// if given, are the only test results it reads (an experiment's own). With `table1` it
// writes only the paper's Table 1 there (every cell, the untrained ones saying so) and draws
// nothing.
Status RunPlot(const std::vector<std::string>& results, const std::string& out,
               const std::string& report, const std::string& title,
               const std::vector<std::string>& tests = {}, const std::string& table1 = "");

}  // namespace copo::coordinator
