// Policies that drive every agent of an environment: the built-in heuristic and random
// drivers, and trained populations. A policy writes one (steer, throttle) pair per agent in
// env.agent_ids() order.
#pragma once

#include <cmath>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "common/rng.h"
#include "common/status.h"
#include "learner/algorithm.h"
#include "proto/messages.pb.h"
#include "sim/env.h"
#include "sim/heuristic_driver.h"

namespace copo::worker {

class Policy {
 public:
  virtual ~Policy() = default;
  virtual void Reset(uint64_t seed) {}
  virtual void Act(const sim::MultiAgentEnv& env, std::span<float> actions) = 0;
};

// Uniform actions in [-1, 1]^2, reproducible from the seed given to Reset.
class RandomPolicy : public Policy {
 public:
  void Reset(uint64_t seed) override { rng_.Seed(seed ^ 0x5eed5eedULL); }
  void Act(const sim::MultiAgentEnv& env, std::span<float> actions) override;

 private:
  Rng rng_;
};

// The rule-based driver of docs/spec.md 1.8 for every agent.
class HeuristicPolicy : public Policy {
 public:
  explicit HeuristicPolicy(const sim::MultiAgentEnv& env) : driver_(env) {}
  void Act(const sim::MultiAgentEnv& env, std::span<float> actions) override {
    driver_.Act(env, {}, actions);
  }

 private:
  sim::HeuristicDriver driver_;
};

// A trained population's shared policy: from a checkpoint or from a .npz of the CoPO
// authors' layouts (learner/npz_policy.h). The one loader of trained policies: `copo eval`,
// `render`, `transplant` and the Python module's load_policy all come through here.
//
// The LCF rule (CoPO policies; others take no LCF): lcf_mean() is the LCF a row acts with
// when none is given. For a .npz it is the lcf_mean asked for, else the file's copo/lcf_mean
// (copo's exports), else the authors' published mean for their file (learner/published_lcf.h),
// else 0. For a checkpoint it is the centre of the population's LCF distribution. Driving an
// env (Act), a .npz population fixes every agent's LCF at lcf_mean() (the authors' test
// protocol), or with lcf_std draws each from N(lcf_mean, lcf_std); a checkpoint draws each
// agent's LCF from its distribution when the agent appears (the paper's test protocol,
// docs/spec.md 3).
class LearnedPolicy : public Policy {
 public:
  // No check of the observation size: the checkpoint's own.
  static StatusOr<std::unique_ptr<LearnedPolicy>> FromCheckpoint(const proto::Checkpoint& ckpt);
  // Fails when the checkpoint's observation size differs from the env's.
  static StatusOr<std::unique_ptr<LearnedPolicy>> FromCheckpoint(const proto::Checkpoint& ckpt,
                                                                 const sim::MultiAgentEnv& env);
  // obs_dim: the env's observation size (the file's input is obs_dim, or obs_dim + 1 for
  // CoPO's LCF). lcf_mean / lcf_std on a policy without LCF input are refused.
  static StatusOr<std::unique_ptr<LearnedPolicy>> FromNpz(const std::string& path, int obs_dim,
                                                          std::optional<double> lcf_mean,
                                                          std::optional<double> lcf_std);
  static StatusOr<std::unique_ptr<LearnedPolicy>> FromNpz(const std::string& path,
                                                          const sim::MultiAgentEnv& env,
                                                          std::optional<double> lcf_mean,
                                                          std::optional<double> lcf_std) {
    return FromNpz(path, env.obs_dim(), lcf_mean, lcf_std);
  }
  void Reset(uint64_t seed) override;
  void Act(const sim::MultiAgentEnv& env, std::span<float> actions) override;
  // Actions for n rows of observations (n x obs_dim, row-major) with their LCFs (n values,
  // phi units; ignored by a policy without LCF input): Gaussian samples or the Gaussian's
  // means, clipped to [-1, 1] or as the network gives them. Draws from the Reset seed.
  void ActRows(std::span<const float> obs, std::span<const float> lcf, int n, bool stochastic,
               bool clip, std::span<float> actions);
  // One LCF from the population's distribution (0 for a policy without LCF).
  double DrawLcf() { return algo_->DrawLcf(rng_); }
  double lcf_mean() const { return lcf_mean_; }
  bool takes_lcf() const { return algo_->traits().lcf_in_obs; }
  const learner::Algorithm& algorithm() const { return *algo_; }
  // The checkpoint's scenario; empty for a .npz (the file does not say).
  const std::string& scenario() const { return scenario_; }
  // Every agent gets this LCF (phi in [-1, 1]) instead of a draw: paper Fig. 3's test.
  void set_fixed_lcf(std::optional<double> phi) { fixed_lcf_ = phi; }
  // The LCF an agent acts with (after it has been seen by Act).
  float lcf_of(sim::AgentId id) const {
    auto it = lcf_.find(id);
    return it == lcf_.end() ? 0.0f : it->second;
  }

 private:
  LearnedPolicy() = default;
  std::unique_ptr<learner::Algorithm> algo_;
  std::string scenario_;
  double lcf_mean_ = 0;
  Rng rng_;
  std::unordered_map<sim::AgentId, float> lcf_;
  std::optional<double> fixed_lcf_;
};

// The generalisation test (docs/spec.md 3): a share of the agents driven by the heuristic driver,
// the rest by `learned`. Agent k (ids count up within an episode) is the heuristic's when
// floor((k + 1) f) > floor(k f), so exactly that share of every prefix of agents is.
class MixedPolicy : public Policy {
 public:
  MixedPolicy(std::unique_ptr<Policy> learned, const sim::MultiAgentEnv& env, double fraction)
      : learned_(std::move(learned)), heuristic_(env), fraction_(fraction) {}
  static bool IsHeuristic(sim::AgentId id, double fraction) {
    return std::floor((id + 1) * fraction) > std::floor(id * fraction);
  }
  void Reset(uint64_t seed) override { learned_->Reset(seed); }
  void Act(const sim::MultiAgentEnv& env, std::span<float> actions) override;

 private:
  std::unique_ptr<Policy> learned_;
  sim::HeuristicDriver heuristic_;
  double fraction_;
  std::vector<uint8_t> mask_;
};

// The names MakeBuiltinPolicy knows.
std::vector<std::string> BuiltinPolicyNames();
// nullptr for an unknown name.
std::unique_ptr<Policy> MakeBuiltinPolicy(const std::string& name, const sim::MultiAgentEnv& env);

}  // namespace copo::worker
