// Policies that move between copo and the CoPO authors' code (RLlib on MetaDrive 0.2.5):
// the shared policy network as a NumPy .npz, in either of the layouts their files use.
//
// - TensorFlow (their best_checkpoints): default/fc_1/kernel (in x 256), default/fc_1/bias,
//   default/fc_2/..., default/fc_out/kernel (256 x 4), default/fc_out/bias; the CoPO files
//   add "_1" to every layer name (default/fc_1_1/kernel, ...).
// - torch (their centralised-critic files): _hidden_layers.K._model.0.weight (out x in),
//   _hidden_layers.K._model.0.bias, _logits._model.0.weight, _logits._model.0.bias.
// Both compute x -> tanh(.) -> tanh(.) -> (mean steer, mean throttle, log-std steer,
// log-std throttle), as our Mlp does. A CoPO file may also hold copo/lcf_mean and
// copo/lcf_std (phi units, angle = phi x 90 deg): the population's learned LCF. copo's
// exports also mark the world the population was trained in, as 0 or 1 under the names of
// its env settings: copo/pgdrive_2021_state_encoding, copo/pgdrive_2021_vehicle,
// copo/toll_flag_shared_counter, copo/pgdrive_2021_rules, copo/pgdrive_2021_line_cut,
// copo/lidar_cast_every_beam and copo/parking_space_reserve_on_spawn. The
// authors' files have no such arrays; their populations learned in pgdrive's multi-agent envs
// of mid 2021 (docs/simulator.md).
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/nn/mlp.h"
#include "common/status.h"
#include "learner/algorithm.h"
#include "proto/env_config.pb.h"

namespace copo::learner {

enum class NpzLayout { kTensorFlow, kTorch };
const char* NpzLayoutName(NpzLayout layout);

struct NpzPolicy {
  nn::Mlp policy;
  NpzLayout layout = NpzLayout::kTensorFlow;
  std::optional<double> lcf_mean, lcf_std;
  // copo's world markers; all absent in the authors' files, the later ones in older exports.
  std::optional<bool> pgdrive_2021_state_encoding, pgdrive_2021_vehicle, toll_flag_shared_counter,
      pgdrive_2021_rules, pgdrive_2021_line_cut, lidar_cast_every_beam,
      parking_space_reserve_on_spawn;
};

// The world settings (env pgdrive_2021_state_encoding, pgdrive_2021_vehicle,
// toll_flag_shared_counter, pgdrive_2021_rules; nothing else set) of pgdrive's multi-agent
// envs of mid 2021, or of MetaDrive 0.2.5; and those of a trial's env settings.
proto::EnvConfig WorldSettings(bool pgdrive_2021);
proto::EnvConfig WorldSettingsOf(const proto::EnvConfig& env);

// The world a policy file was trained in, as the env settings pgdrive_2021_state_encoding,
// pgdrive_2021_vehicle, toll_flag_shared_counter and pgdrive_2021_rules (the rest left
// unset): its markers; for the authors' files, which have none, pgdrive's multi-agent envs
// of mid 2021 (that encoding, vehicle and rules, every agent its own toll counter); MetaDrive
// 0.2.5's value for a marker an older export lacks (copo trained in no other world before it had
// the marker), except lidar_cast_every_beam and parking_space_reserve_on_spawn, which copo's
// exports before those markers trained with on (off with pgdrive_2021_rules, which played by
// pgdrive's spaces).
proto::EnvConfig TrainedWorld(const NpzPolicy& npz);

// Reads and checks a policy file: consistent layer shapes, tanh MLP with 4 outputs. An
// unknown layout is an error listing the array names found.
StatusOr<NpzPolicy> ReadPolicyNpz(const std::string& path);

// The LCF distribution a population's agents drew from in training (Algorithm::DrawLcf), as
// the (mean, std) in phi units an exported file carries: the learned one, copo_fixed_lcf's
// N(0, 0.1^2), or the LCF sweep's U(0, 1) as its mean 0.5 and std 1 / sqrt(12), so that a
// test of the file centres its LCF where training did.
std::pair<double, double> ExportedLcf(const Algorithm& algorithm);

// Writes the algorithm's policy in the TensorFlow layout. A policy with the LCF in its
// input is written with the CoPO files' names (suffix "_1") and ExportedLcf; the
// world it was trained in (`trained_env`: its trial's env settings; default MetaDrive
// 0.2.5's) as the markers above.
Status WritePolicyNpz(const Algorithm& algorithm, const std::string& path,
                      const proto::EnvConfig& trained_env = {});

// An inference-only Algorithm ("copo" when the policy takes the LCF as its last input,
// else "ipo") holding the imported policy and, for CoPO, the LCF N(mean, std).
// obs_dim: the env's observation size; the policy's input must be obs_dim or obs_dim + 1.
StatusOr<std::unique_ptr<Algorithm>> AlgorithmFromNpz(const NpzPolicy& npz, int obs_dim,
                                                      const std::string& path);

}  // namespace copo::learner
