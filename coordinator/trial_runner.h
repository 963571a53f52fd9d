// `copo train`: one trial on this box. Resolves the trial config, keeps the results
// folder honest, starts the learner and the workers, restarts what dies, shows progress,
// and at the end draws one episode of the trained population.
#pragma once

#include <string>
#include <vector>

#include "common/status.h"
#include "proto/messages.pb.h"

namespace copo::coordinator {

// How to run one trial. Its settings are all the schema's (docs/settings.md): nothing here
// has a default of its own.
struct TrainOptions {
  std::string out;
  std::string record;  // tee the fragment stream to this file
  std::string keys;    // CURVE keys directory (copo keygen): encrypt and authenticate
  bool resume = false;
  bool progress = true;  // the live progress line
  bool picture = true;   // trajectories.png of one episode at the end
  std::string label;     // shown in the progress line (sweeps)
  // The trial's settings, applied in this order over the schema's defaults: a settings
  // profile (common/config/profiles.h: "paper", "reference"), a settings file, the
  // shorthands given (coordinator/shorthands.h: flag and value, "--steps", "2048"), then
  // PATH=VALUE assignments (common/config/trial_settings.h). On --resume, only the
  // shorthands and the assignments are compared with the stored trial.
  std::string settings;
  std::string config;
  std::vector<std::pair<std::string, std::string>> shorthands;
  std::vector<std::string> sets;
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
// another, fields unset taken at their defaults, the algorithm's settings compared as the
// update reads them (learner::ResolvedSettings: BY_ALGORITHM is CLIPPED_CHANGE for CoPO;
// cut_bootstrap_reference counts only for CoPO, copo_fixed_lcf and MFPO).
std::vector<std::string> SettingsThatDiffer(proto::TrialConfig was, proto::TrialConfig now);

// Runs (or resumes) the trial in opt.out until its env-step budget is spent.
Status RunTrial(const TrainOptions& opt);

}  // namespace copo::coordinator
