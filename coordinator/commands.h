// `copo eval` and `copo render`: whole episodes with a built-in policy.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "common/status.h"
#include "evaluation/agent_table.h"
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
  // The world the population is tested in: "metadrive" (MetaDrive 0.2.5's), "pgdrive2021"
  // (pgdrive's multi-agent envs of mid 2021, where the CoPO authors' populations learned: its
  // ego-state encoding, its vehicle and every agent's own toll counter), or "auto": what the
  // population trained in (a .npz's markers, the authors' files having none; a
  // checkpoint's trial settings; else MetaDrive's).
  std::string world = "auto";
  // Parts of it, when not "auto": the ego-state encoding (env.pgdrive_2021_state_encoding),
  // the vehicle (env.pgdrive_2021_vehicle) and the rules (env.pgdrive_2021_rules),
  // "metadrive" or "pgdrive2021".
  std::string obs_encoding = "auto";
  std::string vehicle = "auto";
  std::string rules = "auto";
  // The lane-line cut (env.pgdrive_2021_line_cut): "metadrive" (both worlds' default) or
  // "pgdrive2021" (pgdrive's before 2021-07-29); "auto": the population's.
  std::string line_cut = "auto";
  // Any env setting over the world, as FIELD=VALUE (an EnvConfig field, text format), e.g.
  // reference_lane_nearest=true: one rule switched alone for a measurement.
  std::vector<std::string> env_set;
  // The lidar (env.lidar_cast_every_beam): "metadrive" (MetaDrive 0.2.5's detector mask,
  // pgdrive's in the world of 2021; both worlds' default) or "every-beam" (copo's lidar
  // before issue 22); "auto": the population's.
  std::string lidar_mask = "auto";
  // The Parking Lot's spaces (env.parking_space_reserve_on_spawn): "metadrive" (held only as
  // destinations; both worlds') or "copo" (copo's rule before issue 22); "auto": the
  // population's.
  std::string parking_spaces = "auto";
};

// The valid world, obs_encoding and vehicle names: auto, metadrive, pgdrive2021.
std::vector<std::string> WorldVersionNames();
// The valid lidar_mask and parking_spaces names.
std::vector<std::string> LidarMaskNames();
std::vector<std::string> ParkingSpacesNames();
// The world settings of src (env pgdrive_2021_state_encoding, pgdrive_2021_vehicle,
// toll_flag_shared_counter and pgdrive_2021_rules; nothing else set). Errors: an unknown name, an
// unreadable .npz.
StatusOr<proto::EnvConfig> PopulationWorld(const PopulationSource& src);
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
  // Also write one row per agent here (evaluation/agent_table.h): where it spawned, its
  // route, how, when and where it ended, and a crash's nearest other car.
  std::string agents_csv;
  // Print how often MetaDrive's reference lane differs from the route road's nearest lane,
  // and where (sim::MultiAgentEnv::ReferenceStats).
  bool reference_stats = false;
};

struct EvalResult {
  std::string reference_stats;    // with EvalOptions::reference_stats: its report
  evaluation::AgentTable agents;  // with EvalOptions::agents_csv: every agent of every episode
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
