// The paper's test-time options: a share of heuristic drivers, a fixed LCF for everyone.
#include "rollout_worker/policy.h"

#include <gtest/gtest.h>

#include <algorithm>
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

namespace copo::worker {
namespace {

const std::string kPublished = COPO_TEST_DATA_DIR "/published/";

// The one LCF rule (LearnedPolicy, rollout_worker/policy.h) on the CoPO authors' file: their
// published mean, a given mean over it, and none for an IPPO file.
TEST(LearnedPolicyNpz, TheAuthorsFileActsAtTheirPublishedLcfMean) {
  auto env = Env("intersection");
  auto p = LearnedPolicy::FromNpz(kPublished + "copo_inter.npz", *env, std::nullopt, std::nullopt);
  ASSERT_TRUE(p.ok()) << p.status().message();
  EXPECT_DOUBLE_EQ(p.value()->lcf_mean(), 0.36824979071031544);
  EXPECT_TRUE(p.value()->takes_lcf());
  env->Reset(1);
  p.value()->Reset(1);
  std::vector<float> actions(2 * env->agent_ids().size());
  p.value()->Act(*env, actions);
  for (sim::AgentId id : env->agent_ids())
    EXPECT_FLOAT_EQ(p.value()->lcf_of(id), static_cast<float>(0.36824979071031544));
  auto given = LearnedPolicy::FromNpz(kPublished + "copo_inter.npz", *env, 0.1, std::nullopt);
  ASSERT_TRUE(given.ok());
  EXPECT_DOUBLE_EQ(given.value()->lcf_mean(), 0.1);
  auto ippo =
      LearnedPolicy::FromNpz(kPublished + "ippo_inter.npz", *env, std::nullopt, std::nullopt);
  ASSERT_TRUE(ippo.ok());
  EXPECT_FALSE(ippo.value()->takes_lcf());
  EXPECT_EQ(ippo.value()->lcf_mean(), 0.0);
}

// ActRows: the Gaussian's means as the network gives them, or clipped; samples draw from
// the Reset seed; the env-level Act is the clipped sample of the same rows.
TEST(LearnedPolicyNpz, ActRowsMeansClippedOrNotAndSamples) {
  auto env = Env("intersection");
  auto p = LearnedPolicy::FromNpz(kPublished + "ippo_inter.npz", *env, std::nullopt, std::nullopt);
  ASSERT_TRUE(p.ok());
  env->Reset(2);
  const int n = static_cast<int>(env->agent_ids().size());
  std::vector<float> lcf(n, 0.0f), raw(2 * n), clipped(2 * n), s1(2 * n), s2(2 * n), act(2 * n);
  LearnedPolicy& pol = *p.value();
  pol.ActRows(env->observations(), lcf, n, false, false, raw);
  pol.ActRows(env->observations(), lcf, n, false, true, clipped);
  bool outside = false;
  for (int i = 0; i < 2 * n; ++i) {
    EXPECT_FLOAT_EQ(clipped[i], std::clamp(raw[i], -1.0f, 1.0f));
    outside = outside || std::fabs(raw[i]) > 1;
  }
  EXPECT_TRUE(outside) << "no mean outside [-1, 1] to tell clipped from raw";
  pol.Reset(5);
  pol.ActRows(env->observations(), lcf, n, true, true, s1);
  pol.Reset(5);
  pol.Act(*env, act);
  EXPECT_EQ(s1, act);
  pol.ActRows(env->observations(), lcf, n, true, true, s2);
  EXPECT_NE(s1, s2);
}

}  // namespace
}  // namespace copo::worker
