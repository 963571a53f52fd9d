// Trials of an experiment or a sweep on a cluster's scheduler (deploy/README.md):
//   slurm: the trials not yet done (and not queued already) as one job array, each task one
//          `copo train` of one trial in its own folder, resumed from its checkpoint when the
//          task is requeued (--requeue; USR1 five minutes before the time limit); then a job
//          that waits for the array (afterany) and tests the populations and writes the
//          report (`copo experiment ... --no-train`, `copo sweep ... --no-train`).
//   k8s:   the same shape as an Indexed Job (the completion index picks the trial) and a
//          report Job, printed as manifests (--dry-run).
// The results folder is what the nodes share: the trials, their checkpoints and keys, and
// the launcher's own files in RESULTS/slurm/ (the scripts, which trial each task runs, the
// marker that proves a node sees the folder).
#pragma once

#include <string>
#include <vector>

#include "common/status.h"
#include "coordinator/trial_runner.h"

namespace copo::coordinator {

// One trial of a grid (a sweep, an experiment): the copo train it runs, and what that trial
// resolves to.
struct SweepTrial : TrainOptions {
  std::string scenario, algorithm;
  uint64_t seed = 0;
  int64_t steps = 0;  // its budget (total_env_steps)
  int workers = 0, learner_threads = 0;
};

struct LaunchOptions {
  std::string launcher = "local";  // local | slurm | k8s
  std::string partition;           // slurm: --partition (empty: the cluster's default)
  int max_concurrent = 0;          // tasks running at once (0: as many as fit)
  std::string time_limit = "24:00:00";
  std::vector<std::string> slurm_args;  // more sbatch options for the trials' array
  std::string image = "copo:latest";    // k8s: the image of deploy/Dockerfile
  std::string claim = "copo-results";   // k8s: the shared results claim, mounted at its path
};

// One experiment or sweep, as a cluster runs it.
struct ClusterPlan {
  std::string name;                // for job names: copo-NAME
  std::string results;             // the results folder all trials are under
  std::vector<SweepTrial> trials;  // all of them; done ones are not submitted
  // What tests the populations and writes the report, as arguments of copo (the local
  // executable under Slurm; the image's copo under Kubernetes).
  std::vector<std::string> report_args;
  std::string command;  // the submitting command, for messages
};

// Valid launcher names.
const std::vector<std::string>& LauncherNames();

// Submits what is missing (dry_run: prints the sbatch scripts instead). Refused, with one
// line and nothing submitted: no sbatch on PATH, a partition Slurm does not know (sbatch's
// own message), a results folder a compute node cannot see.
Status LaunchOnSlurm(const ClusterPlan& plan, const LaunchOptions& opt, bool dry_run);
// The Indexed Job and the report Job of the trials not yet done, as YAML (to stdout).
Status PrintKubernetesJobs(const ClusterPlan& plan, const LaunchOptions& opt, bool dry_run);

}  // namespace copo::coordinator
