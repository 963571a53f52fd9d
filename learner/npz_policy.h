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
// exports also hold copo/pgdrive_2021_state_encoding and copo/pgdrive_2021_vehicle (0 or 1):
// the observation encoding and the vehicle the population was trained with
// (env.pgdrive_2021_state_encoding, env.pgdrive_2021_vehicle). The authors' files have no
// such arrays; their populations were trained with PGDrive 2021's (docs/simulator.md).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common/nn/mlp.h"
#include "common/status.h"
#include "learner/algorithm.h"

namespace copo::learner {

enum class NpzLayout { kTensorFlow, kTorch };
const char* NpzLayoutName(NpzLayout layout);

struct NpzPolicy {
  nn::Mlp policy;
  NpzLayout layout = NpzLayout::kTensorFlow;
  std::optional<double> lcf_mean, lcf_std;
  std::optional<bool> pgdrive_2021_state_encoding;  // absent in the authors' files
  std::optional<bool> pgdrive_2021_vehicle;         // absent there and in older exports
};

// The encoding to observe with for a policy file: its own marker, else PGDrive 2021's (the
// CoPO authors' populations).
bool UsesPgdrive2021Encoding(const NpzPolicy& npz);
// The vehicle to drive for a policy file: its own marker; else PGDrive 2021's for the
// authors' files (no copo marker at all), MetaDrive 0.2.5's for copo exports that predate
// the vehicle marker (all trained with it).
bool UsesPgdrive2021Vehicle(const NpzPolicy& npz);

// Reads and checks a policy file: consistent layer shapes, tanh MLP with 4 outputs. An
// unknown layout is an error listing the array names found.
StatusOr<NpzPolicy> ReadPolicyNpz(const std::string& path);

// Writes the algorithm's policy in the TensorFlow layout. A policy with the LCF in its
// input is written with the CoPO files' names (suffix "_1") and its LCF mean and std; the
// observation encoding and vehicle it was trained with as copo/pgdrive_2021_state_encoding
// and copo/pgdrive_2021_vehicle.
Status WritePolicyNpz(const Algorithm& algorithm, const std::string& path,
                      bool pgdrive_2021_state_encoding = false, bool pgdrive_2021_vehicle = false);

// An inference-only Algorithm ("copo" when the policy takes the LCF as its last input,
// else "ipo") holding the imported policy and, for CoPO, the LCF N(mean, std).
// obs_dim: the env's observation size; the policy's input must be obs_dim or obs_dim + 1.
StatusOr<std::unique_ptr<Algorithm>> AlgorithmFromNpz(const NpzPolicy& npz, int obs_dim,
                                                      const std::string& path);

}  // namespace copo::learner
