// Train batches for the learner tests: random observations, actions drawn from the
// algorithm's own policy, rewards chosen by the test.
#pragma once

#include <functional>
#include <vector>

#include "common/nn/gaussian.h"
#include "common/rng.h"
#include "learner/algorithm.h"
#include "learner/synthetic_batch.h"

namespace copo::learner::testing {

using BatchSpec = SyntheticBatchSpec;
inline TrainBatch MakeBatch(const Algorithm& algo, const BatchSpec& spec, uint64_t seed) {
  return MakeSyntheticBatch(algo, spec, seed);
}

inline proto::AlgorithmConfig SmallConfig(const std::string& name, uint64_t seed = 1) {
  proto::AlgorithmConfig c;
  c.set_name(name);
  c.set_seed(seed);
  c.set_hidden_units(32);
  c.set_minibatch_size(128);
  c.set_lcf_minibatch_size(128);
  return c;
}

}  // namespace copo::learner::testing
