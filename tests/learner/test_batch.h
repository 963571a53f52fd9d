// Train batches for the learner tests: random observations, actions drawn from the
// algorithm's own policy, rewards chosen by the test.
#pragma once

#include <functional>
#include <vector>

#include "common/nn/gaussian.h"
#include "common/rng.h"
#include "learner/algorithm.h"

namespace copo::learner::testing {

struct BatchSpec {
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

inline TrainBatch MakeBatch(const Algorithm& algo, const BatchSpec& spec, uint64_t seed) {
  Rng rng(seed);
  TrainBatch b;
  b.obs_dim = algo.obs_dim();
  b.extra_dim = algo.extra_dim();
  const int n = spec.fragments * spec.length;
  b.fragment_begin.push_back(0);
  for (int f = 0; f < spec.fragments; ++f) {
    const float lcf = std::isnan(spec.lcf) ? static_cast<float>(algo.DrawLcf(rng)) : spec.lcf;
    for (int t = 0; t < spec.length; ++t) {
      for (int k = 0; k < b.obs_dim; ++k) b.obs.push_back(static_cast<float>(rng.Uniform()));
      for (int k = 0; k < b.extra_dim; ++k)
        b.critic_extra.push_back(static_cast<float>(rng.Uniform()));
      float ri, rn, rg;
      spec.rewards(rng, &ri, &rn, &rg);
      b.reward.push_back(ri);
      b.reward_neighbour.push_back(rn);
      b.reward_global.push_back(rg);
      b.lcf.push_back(lcf);
      const bool last = t == spec.length - 1;
      b.terminated.push_back(last && spec.terminate_last);
      b.truncated.push_back(last && !spec.terminate_last);
    }
    b.fragment_begin.push_back(static_cast<int>(b.reward.size()));
    for (int k = 0; k < b.obs_dim; ++k) b.bootstrap_obs.push_back(static_cast<float>(rng.Uniform()));
    for (int k = 0; k < b.extra_dim; ++k)
      b.bootstrap_extra.push_back(static_cast<float>(rng.Uniform()));
  }
  nn::MatrixF heads;
  algo.PolicyHeads(b.obs, b.lcf, n, &heads);
  const nn::MatrixF actions = nn::GaussianSample(heads, rng);
  const nn::VectorF logp = nn::GaussianLogProb(heads, actions);
  b.actions.assign(actions.data(), actions.data() + actions.size());
  b.behaviour_dist.assign(heads.data(), heads.data() + heads.size());
  b.behaviour_logp.assign(logp.data(), logp.data() + n);
  return b;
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
