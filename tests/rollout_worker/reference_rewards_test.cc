// The reference's r_N and r_G bookkeeping (env.neighbours_after_step) and its ablation (c)
// reward (algorithm.neighbour_ablation_reference), docs/spec.md 2.5, on hand-built steps;
// with the switches off the sampler's values are today's.
#include <gtest/gtest.h>

#include <cmath>

#include "rollout_worker/sampler.h"

namespace copo::worker {
namespace {

// Three agents 5 m apart on a line act; agent 1 crashes in the step (-10); one agent is
// respawned 3 m from agent 0.
const sim::Vec2 kPos[] = {{0, 0}, {5, 0}, {10, 0}};
const float kReward[] = {1, -10, 2};
const uint8_t kEnded[] = {0, 1, 0};
const sim::Vec2 kSpawned[] = {{0, 3}};

TEST(ReferenceRewards, EndingNeighbourDroppedAndEndingAgentGetsZero) {
  const auto ref = NeighbourRewardsAfterStep(kPos, kReward, kEnded, kSpawned, 40.0);
  // Agent 0: agent 2 (2) and the respawned agent (0); the crashed agent's -10 is left out.
  EXPECT_FLOAT_EQ(ref[0], 1.0f);
  EXPECT_FLOAT_EQ(ref[1], 0.0f);  // the ending agent's own r_N
  EXPECT_FLOAT_EQ(ref[2], 0.5f);  // agent 0 (1) and the respawned one (0)
  // The paper's bookkeeping (switch off) on the same step: the -10 counts, the respawned
  // agent does not, and the ending agent has neighbours.
  const auto paper = NeighbourRewards(kPos, kReward, 40.0);
  EXPECT_FLOAT_EQ(paper[0], -4.0f);  // (-10 + 2) / 2
  EXPECT_FLOAT_EQ(paper[1], 1.5f);   // (1 + 2) / 2
  EXPECT_FLOAT_EQ(paper[2], -4.5f);  // (1 - 10) / 2
}

TEST(ReferenceRewards, RadiusIsStrictAsInCCEnv) {
  // ccenv.py:43 keeps distances < neighbours_distance; the paper's rule is inclusive.
  const uint8_t none[] = {0, 0, 0};
  const auto ref = NeighbourRewardsAfterStep(kPos, kReward, none, {}, 5.0);
  EXPECT_FLOAT_EQ(ref[0], 0.0f);
  EXPECT_FLOAT_EQ(NeighbourRewards(kPos, kReward, 5.0)[0], -10.0f);
}

TEST(ReferenceRewards, GlobalCountsTheRespawnedWithZero) {
  EXPECT_DOUBLE_EQ(GlobalRewardAfterStep(kReward, 1), (1 - 10 + 2) / 4.0);
  EXPECT_DOUBLE_EQ(GlobalRewardAfterStep(kReward, 0), (1 - 10 + 2) / 3.0);
  EXPECT_DOUBLE_EQ(GlobalRewardAfterStep({}, 0), 0.0);
}

TEST(ReferenceRewards, AblationMixesTheOwnRewardIn) {
  const float phi[] = {1.0f, 1.0f, 0.5f};
  const auto ref = NeighbourAblationRewards(kPos, kReward, kEnded, kSpawned, phi, 40.0, true);
  // phi = 1: sin = 1, cos ~ 0: the mean of the agent's own reward and its neighbours'.
  EXPECT_NEAR(ref[0], (1 + 2 + 0) / 3.0, 1e-6);
  // The ending agent has no neighbours: cos(psi) r + sin(psi) r (svo_env.py:141-151).
  EXPECT_NEAR(ref[1], -10.0, 1e-5);
  const double psi = 0.5 * M_PI / 2;
  EXPECT_NEAR(ref[2], std::cos(psi) * 2 + std::sin(psi) * (2 + 1 + 0) / 3.0, 1e-5);
  // Under the paper's bookkeeping the neighbours are those of NeighbourRewards.
  const auto paper = NeighbourAblationRewards(kPos, kReward, kEnded, kSpawned, phi, 40.0, false);
  EXPECT_NEAR(paper[0], (1 - 10 + 2) / 3.0, 1e-6);
  EXPECT_NEAR(paper[1], (1 - 10 + 2) / 3.0, 1e-5);
}

std::unique_ptr<learner::Algorithm> Algo(const std::string& name, int obs_dim, bool ablation) {
  proto::AlgorithmConfig c;
  c.set_name(name);
  c.set_hidden_units(16);
  c.set_neighbour_ablation_reference(ablation);
  return std::move(learner::Algorithm::Create(c, obs_dim, 0).value());
}

SampleResult SampleWith(const std::string& algo, bool after_step, bool ablation) {
  proto::EnvConfig c;
  c.set_scenario("intersection");
  c.set_neighbours_after_step(after_step);
  c.set_horizon(60);  // every agent ends within the span (horizon), and new ones spawn
  auto env = std::move(sim::MultiAgentEnv::Create(c).value());
  static std::vector<std::unique_ptr<learner::Algorithm>> keep;
  keep.push_back(Algo(algo, env->obs_dim(), ablation));
  Sampler sampler(std::move(env), keep.back().get(), {40.0, 3});
  return sampler.Sample(150);
}

// In the sampler: an agent's r_N on the step it ends is 0 under the reference bookkeeping;
// off, the batch is bit-for-bit today's (the same draws, the same rewards).
TEST(ReferenceRewards, SamplerSwitch) {
  const SampleResult off = SampleWith("copo", false, false), on = SampleWith("copo", true, false);
  ASSERT_EQ(off.batch.size(), on.batch.size());
  EXPECT_EQ(off.batch.reward, on.batch.reward);
  EXPECT_EQ(off.batch.actions, on.batch.actions);
  int endings = 0, differ = 0;
  for (int t = 0; t < on.batch.size(); ++t) {
    if (on.batch.terminated[t] || on.batch.truncated[t]) {
      ++endings;
      EXPECT_EQ(on.batch.reward_neighbour[t], 0.0f);
    }
    differ += on.batch.reward_neighbour[t] != off.batch.reward_neighbour[t];
  }
  EXPECT_GT(endings, 0);
  EXPECT_GT(differ, 0);
  // The ablation switch changes ipo_neighbour's reward only.
  const SampleResult copo_abl = SampleWith("copo", false, true);
  EXPECT_EQ(copo_abl.batch.reward_neighbour, off.batch.reward_neighbour);
  const SampleResult ipo_n = SampleWith("ipo_neighbour", false, false);
  const SampleResult ipo_n_abl = SampleWith("ipo_neighbour", false, true);
  EXPECT_NE(ipo_n.batch.reward_neighbour, ipo_n_abl.batch.reward_neighbour);
}

}  // namespace
}  // namespace copo::worker
