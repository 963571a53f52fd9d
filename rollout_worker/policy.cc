#include "rollout_worker/policy.h"

namespace copo::worker {

void RandomPolicy::Act(const sim::MultiAgentEnv& env, std::span<float> actions) {
  for (float& a : actions) a = static_cast<float>(rng_.Uniform(-1.0, 1.0));
}

std::vector<std::string> BuiltinPolicyNames() { return {"heuristic", "random"}; }

std::unique_ptr<Policy> MakeBuiltinPolicy(const std::string& name, const sim::MultiAgentEnv& env) {
  if (name == "heuristic") return std::make_unique<HeuristicPolicy>(env);
  if (name == "random") return std::make_unique<RandomPolicy>();
  return nullptr;
}

}  // namespace copo::worker
