// `copo eval` and `copo render`: whole episodes with a built-in policy.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "common/status.h"
#include "evaluation/metrics.h"
#include "proto/env_config.pb.h"

namespace copo::coordinator {

// Where the driving population comes from: a built-in policy, a results folder's latest
// checkpoint, or a CoPO-repo .npz (learner/npz_policy.h). Exactly one is given.
struct PopulationSource {
  std::string policy;              // heuristic | random
  std::string checkpoint;          // a results folder: its latest checkpoint drives every agent
  std::string policy_npz;          // a .npz policy (needs the scenario)
  double lcf_mean = std::nan("");  // .npz CoPO: the LCF every agent gets (phi units)
  double lcf_std = std::nan("");   // .npz CoPO: draw each agent's LCF from N(mean, std)
  // The observation's ego-state encoding (env.pgdrive_2021_state_encoding): "metadrive"
  // (MetaDrive 0.2.5's), "pgdrive2021", or "auto": a .npz's own marker (the CoPO authors'
  // files, which have none, PGDrive 2021's), a checkpoint's trial setting, else MetaDrive's.
  std::string obs_encoding = "auto";
  // The vehicle (env.pgdrive_2021_vehicle): "metadrive" (0.2.5's), "pgdrive2021" (PGDrive's
  // multi-agent vehicle of mid 2021), or "auto", decided as obs_encoding is.
  std::string vehicle = "auto";
};

// The valid obs_encoding and vehicle names: auto, metadrive, pgdrive2021.
std::vector<std::string> WorldVersionNames();
// The env settings of the trial of a checkpoint (a results folder, its checkpoints/ or a
// file in it); the defaults (MetaDrive 0.2.5's world) when its params.txtpb is not found.
proto::EnvConfig TrialEnvConfig(const std::string& checkpoint);

struct EvalOptions : PopulationSource {
  std::string scenario;               // empty with a checkpoint: the checkpoint's scenario
  double heuristic_fraction = 0;      // with a checkpoint: this share driven by the heuristic
  double lcf_degrees = std::nan("");  // with a checkpoint: every agent's LCF, degrees
  bool cross_scenario = false;        // with a checkpoint: allow --env other than its scenario
  int episodes = 20;
  uint64_t seed = 0;
  int agents = 0;
  bool json = false;
  std::string csv;  // also write the episodes and their mean / std here
};

struct EvalResult {
  evaluation::EvalLabel label;
  std::vector<evaluation::EpisodeScore> scores;
  evaluation::EvalSummary summary;
};
// Runs the test episodes (seeds opt.seed, opt.seed + 1, ...); `each` sees every episode
// as it ends.
StatusOr<EvalResult> Evaluate(
    const EvalOptions& opt, const std::function<void(const evaluation::EpisodeScore&)>& each = {});
// "checkpoint DIR", "npz FILE" or the built-in policy's name.
std::string PopulationName(const PopulationSource& src);
// The name copo eval gives a test: "default", or e.g. "agents=20,heuristic_fraction=0.25";
// a population read from a trial's checkpoints/best adds "checkpoint=best".
std::string TestLabel(const EvalOptions& opt);
// `copo eval`: Evaluate, then print per episode and overall (text or JSON), optional CSV.
Status RunEval(const EvalOptions& opt);

struct RenderCommandOptions : PopulationSource {
  std::string scenario;
  bool cross_scenario = false;
  uint64_t seed = 0;
  int agents = 0;
  std::string png;
  std::string mp4;
  std::string snapshot_png;
  int snapshot_step = 100;
  int max_steps = 0;
};
Status RunRender(const RenderCommandOptions& opt);

}  // namespace copo::coordinator
