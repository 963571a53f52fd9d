// Policies that drive every agent of an environment: the built-in heuristic and random
// drivers now, learned checkpoints later. A policy writes one (steer, throttle) pair per
// agent in env.agent_ids() order.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "common/rng.h"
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

// The rule-based driver of SPEC 1.8 for every agent.
class HeuristicPolicy : public Policy {
 public:
  explicit HeuristicPolicy(const sim::MultiAgentEnv& env) : driver_(env) {}
  void Act(const sim::MultiAgentEnv& env, std::span<float> actions) override {
    driver_.Act(env, {}, actions);
  }

 private:
  sim::HeuristicDriver driver_;
};

// The names MakeBuiltinPolicy knows.
std::vector<std::string> BuiltinPolicyNames();
// nullptr for an unknown name.
std::unique_ptr<Policy> MakeBuiltinPolicy(const std::string& name, const sim::MultiAgentEnv& env);

}  // namespace copo::worker
