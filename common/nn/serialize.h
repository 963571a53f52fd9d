// Saving and loading an Mlp's parameters as a proto (checkpoints, and the parameter
// broadcast from learner to workers).
#pragma once

#include "common/nn/mlp.h"
#include "common/status.h"
#include "proto/nn.pb.h"

namespace copo::nn {

// Bumped whenever the meaning of MlpParams.values changes (layout, ordering).
inline constexpr uint32_t kMlpFormatVersion = 1;

// Writes the sizes and the flat parameter vector (mlp.h layout), replacing `out`.
void ToProto(const Mlp& mlp, proto::MlpParams* out);

// Loads `in` into `mlp`. When `mlp` already has sizes they must equal in.sizes();
// otherwise `mlp` is rebuilt with in.sizes(). On error `mlp` is unchanged and the
// message names what was expected and what was found.
Status FromProto(const proto::MlpParams& in, Mlp* mlp);

}  // namespace copo::nn
