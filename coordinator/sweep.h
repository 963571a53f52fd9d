// `copo sweep FILE.yaml`: a grid of trials (algorithms x scenarios x seeds), a set number
// running at once, each a `copo train` child with its own results folder
// (OUT/<scenario>/<algorithm>/seed_<s>), like a Ray Tune grid search.
//
// The file (unknown keys and bad values are errors that name the key and the file):
//   name: table1                # optional
//   algorithms: [ipo, copo]     # required
//   scenarios: [intersection]   # required
//   seeds: [0, 1, 2]            # required
//   steps: 300000               # env steps per trial
//   concurrent: 1               # trials at once
//   workers: 2                  # rollout workers per trial
//   out: results/table1         # required (relative to the file's folder)
//   agents: 0                   # optional trial settings passed to copo train
//   batch_steps: 1024
//   episode_steps: 0
//   checkpoint_every: 10
//   learner_threads: 2
#pragma once

#include <string>
#include <vector>

#include "common/status.h"
#include "coordinator/trial_runner.h"

namespace copo::coordinator {

struct SweepPlan {
  std::string name;
  int concurrent = 1;
  std::vector<TrainOptions> trials;
};

StatusOr<SweepPlan> ReadSweepFile(const std::string& path);

// dry_run: list the trials and stop. resume: continue unfinished trials, skip finished ones.
Status RunSweep(const std::string& path, bool dry_run, bool resume);

}  // namespace copo::coordinator
