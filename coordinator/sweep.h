// `copo sweep FILE.yaml`: a grid of trials (algorithms x scenarios x seeds), a set number
// running at once, each a `copo train` child with its own results folder
// (OUT/<scenario>/<algorithm>/seed_<s>), like a Ray Tune grid search.
//
// The file (unknown keys and bad values are errors that name the key and the file):
//   name: table1                # optional
//   algorithms: [ipo, copo]     # required
//   scenarios: [intersection]   # required
//   seeds: [0, 1, 2]            # required
//   concurrent: 1               # trials at once
//   out: results/table1         # required (relative to the file's folder)
//   steps: 300000               # any shorthand of copo train, by its flag's name
//   workers: 2                  #   (coordinator/shorthands.h: steps, workers, agents,
//   batch_steps: 1024           #   batch_steps, episode_steps, checkpoint_every,
//   learner_threads: 2          #   rollout_streams, keep_checkpoints, learner_threads);
//                               #   unset, a setting keeps the schema's default
//   settings: reference         # a settings profile (common/config/profiles.h) under all
//                               # of the trial's other settings: paper or reference
//   set:                        # any trial setting, by its path (docs/settings.md)
//     env.neighbour_radius_m: 40
//   grid:                       # settings crossed with the algorithms, scenarios and seeds:
//     algorithm.lcf_learning_rate: [1e-4, 3e-4]   # OUT/<scenario>/<algo>/lcf_learning_rate=
//                                                 #   0.0001/seed_<s>
#pragma once

#include <yaml-cpp/yaml.h>

#include <set>
#include <string>
#include <vector>

#include "common/status.h"
#include "coordinator/launcher.h"
#include "coordinator/trial_runner.h"

namespace copo::coordinator {

struct SweepPlan {
  std::string name;
  int concurrent = 1;
  std::vector<SweepTrial> trials;
  std::vector<std::string> fixed_sets;  // `set:`, every trial's settings (path=value)
  std::string resume_command;  // what continues it after an interruption ("copo sweep ...")
  std::string out;             // the folder all its trials are under
};

StatusOr<SweepPlan> ReadSweepFile(const std::string& path);
// A YAML file whose top level is a mapping; parse errors name the file and line.
StatusOr<YAML::Node> LoadYamlMapping(const std::string& path);
// The grid of one YAML mapping with the keys above (not `name`); `path` names it in errors,
// `out` is relative to `dir`, and `other_keys` are the caller's, allowed and left alone.
StatusOr<SweepPlan> ParseSweep(const YAML::Node& root, const std::string& path,
                               const std::string& dir, const std::set<std::string>& other_keys);

// dry_run: list the trials and stop. resume: continue unfinished trials, skip finished ones.
// launch: where the trials run (coordinator/launcher.h). no_train: only tell which trials are
// done; NotFound (exit 4) while some are not.
Status RunSweep(const std::string& path, bool dry_run, bool resume,
                const LaunchOptions& launch = {}, bool no_train = false);
Status RunSweepPlan(const SweepPlan& plan, bool dry_run, bool resume);

// The `copo train` command line of one trial of a grid (without --resume), for a child
// process here or a task on a cluster.
std::vector<std::string> TrainArgv(const TrainOptions& t, const std::string& copo);

// The last env_steps value of a trial folder's progress.csv (0 when none).
int64_t StepsDone(const std::string& out);

}  // namespace copo::coordinator
