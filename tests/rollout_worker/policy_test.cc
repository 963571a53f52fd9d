// The paper's test-time options: a share of heuristic drivers, a fixed LCF for everyone.
#include "rollout_worker/policy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace copo::worker {
namespace {

std::unique_ptr<LearnedPolicy> Learned(const sim::MultiAgentEnv& env) {
  proto::AlgorithmConfig c;
  c.set_name("copo");
  c.set_hidden_units(16);
  auto algo = learner::Algorithm::Create(c, env.obs_dim());
  EXPECT_TRUE(algo.ok());
  proto::Checkpoint ckpt;
  algo.value()->Save(&ckpt);
  ckpt.set_scenario(env.config().scenario());
  auto p = LearnedPolicy::FromCheckpoint(ckpt, env);
  EXPECT_TRUE(p.ok()) << p.status().message();
  return std::move(p.value());
}

std::unique_ptr<sim::MultiAgentEnv> Env(const std::string& scenario) {
  proto::EnvConfig c;
  c.set_scenario(scenario);
  return std::move(sim::MultiAgentEnv::Create(c).value());
}

TEST(MixedPolicy, ExactlyTheShareOfEveryPrefixOfAgents) {
  for (double f : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    for (int n : {4, 40, 101}) {
      int heuristic = 0;
      for (int id = 0; id < n; ++id) heuristic += MixedPolicy::IsHeuristic(id, f);
      EXPECT_EQ(heuristic, static_cast<int>(std::floor(n * f))) << f << " of " << n;
    }
  }
}

TEST(MixedPolicy, TheHeuristicDrivesItsShareAndTheLearnedPolicyTheRest) {
  auto env = Env("roundabout");
  const auto ids = env->agent_ids();
  ASSERT_EQ(ids.size(), 40u);
  std::vector<float> mixed(80), alone(80, 9.0f);
  MixedPolicy policy(Learned(*env), *env, 0.25);
  policy.Reset(1);
  policy.Act(*env, mixed);
  sim::HeuristicDriver driver(*env);
  driver.Act(*env, {}, alone);
  int from_heuristic = 0;
  for (size_t i = 0; i < ids.size(); ++i) {
    const bool h = MixedPolicy::IsHeuristic(ids[i], 0.25);
    const bool same = mixed[2 * i] == alone[2 * i] && mixed[2 * i + 1] == alone[2 * i + 1];
    EXPECT_EQ(same, h) << "agent " << ids[i];
    from_heuristic += h;
  }
  EXPECT_EQ(from_heuristic, 10);
}

TEST(LearnedPolicy, AFixedLcfReachesEveryAgent) {
  auto env = Env("intersection");
  auto policy = Learned(*env);
  policy->set_fixed_lcf(45.0 / 90.0);
  policy->Reset(3);
  std::vector<float> actions;
  for (int t = 0; t < 30 && !env->done(); ++t) {
    actions.assign(2 * env->agent_ids().size(), 0.0f);
    policy->Act(*env, actions);
    for (sim::AgentId id : env->agent_ids()) ASSERT_FLOAT_EQ(policy->lcf_of(id), 0.5f);
    env->Step(actions);
  }
  // Without it, CoPO's agents draw from N(0, 0.1): not all the same.
  auto drawn = Learned(*env);
  drawn->Reset(3);
  env->Reset(4);
  actions.assign(2 * env->agent_ids().size(), 0.0f);
  drawn->Act(*env, actions);
  std::set<float> values;
  for (sim::AgentId id : env->agent_ids()) values.insert(drawn->lcf_of(id));
  EXPECT_GT(values.size(), 10u);
}

}  // namespace
}  // namespace copo::worker
