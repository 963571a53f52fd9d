// Synthetic train batches for benchmarks and tests.
#pragma once

#include <cmath>
#include <functional>

#include "common/rng.h"
#include "learner/algorithm.h"

namespace copo::learner {

struct SyntheticBatchSpec {
  int fragments = 64;
  int length = 8;  // steps per fragment
  bool terminate_last = true;
  // Rewards of transition t: (r_I, r_N, r_G).
  std::function<void(Rng&, float*, float*, float*)> rewards = [](Rng& rng, float* ri, float* rn,
                                                                 float* rg) {
    *ri = static_cast<float>(rng.Normal());
    *rn = static_cast<float>(rng.Normal());
    *rg = static_cast<float>(rng.Normal());
  };
  float lcf = 0.0f;  // every agent's phi; NaN: drawn by the algorithm
};

// A batch of spec.fragments fragments of spec.length steps: observations (and critic
// extras) uniform in [0, 1), actions drawn from the algorithm's own policy, rewards from
// spec.rewards (benchmarks and tests).
TrainBatch MakeSyntheticBatch(const Algorithm& algo, const SyntheticBatchSpec& spec, uint64_t seed);

}  // namespace copo::learner
