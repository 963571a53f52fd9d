// `copo train`: one trial on this box. Resolves the trial config, keeps the results
// folder honest, starts the learner and the workers, restarts what dies, shows progress,
// and at the end draws one episode of the trained population.
#pragma once

#include <string>
#include <vector>

#include "common/status.h"
#include "proto/messages.pb.h"

namespace copo::coordinator {

struct TrainOptions {
  std::string scenario = "intersection";
  std::string algorithm = "copo";
  uint64_t seed = 0;
  int64_t steps = 100000;
  int workers = 2;
  int agents = 0;          // 0: the scenario's default
  int batch_steps = 1024;  // env steps per train batch (docs/spec.md 2.2)
  int episode_steps = 0;   // > 0: shorter episodes (respawn stops and the hard cap), for tests
  int checkpoint_every = 10;
  int rollout_streams = 2;   // env streams behind each batch; results do not depend on workers
  int keep_checkpoints = 5;  // newest checkpoints kept on disk (0: all)
  int learner_threads = 2;
  std::string out;
  std::string record;  // tee the fragment stream to this file
  std::string keys;    // CURVE keys directory (copo keygen): encrypt and authenticate
  bool resume = false;
  bool progress = true;  // the live progress line
  bool picture = true;   // trajectories.png of one episode at the end
  std::string label;     // shown in the progress line (sweeps)
  // The trial's settings beyond the fields above: a settings file, then PATH=VALUE
  // assignments (common/config/trial_settings.h), applied in that order over them. The
  // command line puts its explicitly given flags here too, so that they win over the file;
  // on --resume, only what is here is compared with the stored trial.
  std::string config;
  std::vector<std::string> sets;
  // A settings profile (common/config/profiles.h: "paper", "reference"), applied under
  // everything above: profile < config < the command line's flags < sets.
  std::string settings;
};

// The resolved trial for these options (obs_dim and extras from the scenario), every field
// written out and every range checked.
StatusOr<proto::TrialConfig> ResolveTrial(const TrainOptions& opt);
// The stored trial of a folder with opt's settings applied over it; an error naming the
// fields that differ from it (beyond the budget and how it is run: workers, keep).
StatusOr<proto::TrialConfig> ResolveResume(const TrainOptions& opt,
                                           const proto::TrialConfig& stored);
// The settings in which two trials differ, beyond the budget and how they are run (workers,
// kept checkpoints, folder, keys, address): a stored trial read with ReadStoredTrial against
// another, fields unset taken at their defaults.
std::vector<std::string> SettingsThatDiffer(proto::TrialConfig was, proto::TrialConfig now);

// Runs (or resumes) the trial in opt.out until its env-step budget is spent.
Status RunTrial(const TrainOptions& opt);

}  // namespace copo::coordinator
