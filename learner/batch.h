// The train batch: agent transitions, flat and agent-major, grouped into fragments (the
// contiguous steps of one agent that a rollout worker cut and sent). Everything an
// update needs is here; the learner never sees the simulator (docs/architecture.md).
#pragma once

#include <cstdint>
#include <vector>

#include "common/status.h"

namespace copo::learner {

// Every per-transition (X) and per-fragment (Y) array of a batch, declared once. Validation,
// appending and the wire codec (fragment_codec.cc, whose proto fields carry the same names)
// all walk these lists, so a field cannot be added to one of them and forgotten in another.
// Each entry is (name, width): the values per row, see TrainBatch::Width.
// clang-format off (it re-wraps these lists differently on every run)
#define COPO_TRANSITION_FIELDS(X) \
  X(obs, kObs)                    \
  X(actions, kAct)                \
  X(behaviour_logp, kOne)         \
  X(behaviour_dist, kDist)        \
  X(reward, kOne)                 \
  X(reward_neighbour, kOne)       \
  X(reward_global, kOne)          \
  X(terminated, kOne)             \
  X(truncated, kOne)              \
  X(lcf, kOne)                    \
  X(critic_extra, kExtra)         \
  X(step, kOne)
// clang-format on
#define COPO_FRAGMENT_FIELDS(Y) Y(bootstrap_obs, kObs) Y(bootstrap_extra, kExtra)

struct TrainBatch {
  enum class Width { kOne, kObs, kAct, kDist, kExtra };
  int obs_dim = 0;
  int act_dim = 2;
  int extra_dim = 0;  // critic extras per transition (MFPO neighbour features), may be 0

  // Per transition (size() rows).
  std::vector<float> obs;               // size x obs_dim, the observation the action was taken on
  std::vector<float> actions;           // size x act_dim, as sampled (before clipping to the env)
  std::vector<float> behaviour_logp;    // log pi_old(a | s)
  std::vector<float> behaviour_dist;    // size x 2 act_dim: the behaviour policy's means, log-stds
  std::vector<float> reward;            // individual reward r_I
  std::vector<float> reward_neighbour;  // r_N (docs/spec.md 2.3), 0 where not computed
  std::vector<float> reward_global;     // r_G
  std::vector<uint8_t> terminated;      // the agent ended (success or failure) after this step
  std::vector<uint8_t> truncated;       // the agent's horizon or the episode cap ended it
  std::vector<float> lcf;               // the agent's LCF phi in [-1, 1] (0 without one)
  std::vector<float> critic_extra;      // size x extra_dim
  std::vector<int32_t> step;            // its env step in the worker's span (empty: not from one)

  // Fragments: transitions fragment_begin[f] .. fragment_begin[f + 1] - 1 are one agent's
  // consecutive steps. A fragment whose last step is not terminated bootstraps from the
  // value of bootstrap_obs[f] (its next observation, docs/spec.md 2.2).
  std::vector<int> fragment_begin;     // num_fragments + 1 offsets, first 0, last size()
  std::vector<float> bootstrap_obs;    // num_fragments x obs_dim
  std::vector<float> bootstrap_extra;  // num_fragments x extra_dim

  int size() const { return static_cast<int>(reward.size()); }
  int num_fragments() const { return static_cast<int>(fragment_begin.size()) - 1; }
  int Width(Width w) const;

  // Shapes agree, fragments are non-empty and cover the rows, every number is finite; the
  // first problem as a one-line message.
  Status Validate() const;
  // Validate, and the rows are one worker span of `env_steps` steps: steps in range, each
  // fragment on consecutive steps, every step of the span acted on by some agent.
  Status ValidateSpan(int env_steps) const;
  // Appends the fragments of another batch with the same dims.
  void Append(const TrainBatch& other);
};

}  // namespace copo::learner
