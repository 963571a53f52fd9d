// The rollout core: steps environments with the shared policy and turns what happens into
// agent-episode fragments (docs/spec.md 2.2, 2.3, 2.4). Each new agent draws its LCF when it
// appears; the neighbourhood and global rewards and MFPO's neighbour features come from
// every agent's position at the same step, which only the worker sees.
#pragma once

#include <memory>
#include <unordered_map>
#include <vector>

#include "common/rng.h"
#include "learner/algorithm.h"
#include "learner/batch.h"
#include "proto/messages.pb.h"
#include "rollout_worker/episode_runner.h"
#include "sim/env.h"

namespace copo::worker {

// What a sampler takes from its trial beyond the env and the algorithm. Built from the trial
// by SamplerConfigOf; the values have no defaults of their own (they live in the proto).
struct SamplerConfig {
  double neighbour_radius_m;  // d_n (docs/spec.md 2.3): env.neighbour_radius_m
  uint64_t seed;              // actions, LCF draws and episode seeds
};

// The sampler settings of rollout stream `stream` of a trial.
SamplerConfig SamplerConfigOf(const proto::TrialConfig& trial, int stream);

struct SampleResult {
  learner::TrainBatch batch;
  std::vector<proto::EpisodeMetrics> episodes;  // environment episodes that ended
  proto::EpisodeMetrics agents_ended;           // agents that ended in the span
  int env_steps = 0;
};

// docs/spec.md 2.3: for each agent, the mean reward of the other agents within `radius` at the
// same step (ego excluded; 0 when there is none).
std::vector<float> NeighbourRewards(std::span<const sim::Vec2> positions,
                                    std::span<const float> rewards, double radius);

// docs/spec.md 2.5, the reference's bookkeeping (env.neighbours_after_step): r_N formed as
// the CoPO repo's ccenv.py:19-32 forms it, over the agents MetaDrive 0.2.5 still holds after
// the step (multi_agent_metadrive.py:135-148: those that ended are finished, those respawned
// are added with reward 0). For each agent that acted: 0 if it ended in the step (`ended`),
// else the mean reward of the other agents that acted and did not end, within `radius`
// (strictly, ccenv.py:43), and of the agents respawned in the step at `spawned` (reward 0);
// 0 with none.
std::vector<float> NeighbourRewardsAfterStep(std::span<const sim::Vec2> positions,
                                             std::span<const float> rewards,
                                             std::span<const uint8_t> ended,
                                             std::span<const sim::Vec2> spawned, double radius);

// r_G under the same bookkeeping (ccenv.py:32): the sum of the rewards of the agents that
// acted over their number plus the number respawned in the step; 0 with none.
double GlobalRewardAfterStep(std::span<const float> rewards, int spawned);

// Ablation (c) as the reference trained it (algorithm.neighbour_ablation_reference;
// train_ippo_maximize_local_reward.py:41-46 through svo_env.py:128-154): for each agent,
// cos(psi) r_i + sin(psi) x the mean of r_i and its neighbours' rewards, psi = phi_i x pi/2.
// The neighbours are those of NeighbourRewards (after_step false) or of
// NeighbourRewardsAfterStep (true; an agent that ended in the step has none).
std::vector<float> NeighbourAblationRewards(std::span<const sim::Vec2> positions,
                                            std::span<const float> rewards,
                                            std::span<const uint8_t> ended,
                                            std::span<const sim::Vec2> spawned,
                                            std::span<const float> phi, double radius,
                                            bool after_step);

class Sampler {
 public:
  // REQUIRES: `policy` outlives the sampler; its weights are whatever the caller loaded.
  Sampler(std::unique_ptr<sim::MultiAgentEnv> env, const learner::Algorithm* policy,
          SamplerConfig config);

  // Steps the env `env_steps` times. Fragments end where an agent ends (terminated or
  // truncated) or where the span ends (cut: it bootstraps from its next observation).
  SampleResult Sample(int env_steps);

  // Abandons the running episode and starts the stream afresh from `seed`: the actions,
  // LCF draws and episode seeds from here on depend only on it and the weights.
  void Restart(uint64_t seed);
  // Re-seeds the action and LCF draws (the episode goes on).
  void Reseed(uint64_t seed) { rng_.Seed(seed); }

  // CL: agents for the episodes that start from now on (0: the env's num_agents).
  void SetAgents(int agents) { agents_override_ = agents; }
  const sim::MultiAgentEnv& env() const { return *env_; }
  int64_t total_env_steps() const { return total_steps_; }

 private:
  struct OpenFragment {
    sim::AgentId id;
    float lcf;
    std::vector<int> rows;  // transition indices in the step-major scratch
  };
  void StartEpisode();
  void ComputeExtras(std::span<const sim::AgentId> ids, std::span<const float> obs,
                     std::span<const float> actions, std::span<const sim::Vec2> pos,
                     std::vector<float>* extras) const;

  std::unique_ptr<sim::MultiAgentEnv> env_;
  const learner::Algorithm* policy_;
  SamplerConfig config_;
  Rng rng_;
  int agents_override_ = 0;
  int extra_dim_ = 0;
  proto::AlgorithmConfig::MfpoCritic mfpo_mode_ = proto::AlgorithmConfig::MEAN_FIELD_ACTIONS;
  int mfpo_k_ = 4;
  double mfpo_radius_ = 10.0;
  uint64_t episode_seed_ = 0;
  int64_t episode_count_ = 0;
  int64_t total_steps_ = 0;
  std::unordered_map<sim::AgentId, float> lcf_of_;  // live agents' LCF
  // Ablation (c) as the reference trained it: each live agent's phi ~ N(1, 0.3^2).
  bool ablation_reference_ = false;
  double ablation_radius_m_ = 10.0;
  std::unordered_map<sim::AgentId, float> ablation_phi_of_;
  EpisodeResult episode_;  // the episode's endings (docs/spec.md 3)
  double episode_reward_ = 0;
};

}  // namespace copo::worker
