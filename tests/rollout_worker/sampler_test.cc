// Rollout fragments: cutting, bootstrap observations, rewards of the neighbourhood, LCF.
#include "rollout_worker/sampler.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace copo::worker {
namespace {

std::unique_ptr<learner::Algorithm> MakeAlgorithm(const std::string& name, int obs_dim,
                                                  int extra_dim = 0) {
  proto::AlgorithmConfig c;
  c.set_name(name);
  c.set_hidden_units(32);
  auto a = learner::Algorithm::Create(c, obs_dim, extra_dim);
  EXPECT_TRUE(a.ok()) << a.status().message();
  return std::move(a.value());
}

std::unique_ptr<sim::MultiAgentEnv> MakeEnv(const std::string& scenario, int max_steps = 5000) {
  proto::EnvConfig c;
  c.set_scenario(scenario);
  c.set_max_episode_steps(max_steps);
  return std::move(sim::MultiAgentEnv::Create(c).value());
}

TEST(NeighbourRewards, MeanOfTheOthersWithinTheRadius) {
  const sim::Vec2 pos[] = {{0, 0}, {6, 0}, {0, 8}, {30, 0}};
  const float r[] = {1, 2, 4, 8};
  const auto out = NeighbourRewards(pos, r, 10.0);
  EXPECT_FLOAT_EQ(out[0], 3.0f);  // agents 1 and 2: (2 + 4) / 2
  EXPECT_FLOAT_EQ(out[1], 2.5f);  // 0 and 2 (distance 10, on the radius): (1 + 4) / 2
  EXPECT_FLOAT_EQ(out[2], 1.5f);  // 0 and 1
  EXPECT_FLOAT_EQ(out[3], 0.0f);  // nobody near: 0
}

TEST(Sampler, FragmentsAreOneAgentEachAndBootstrapContinues) {
  auto env = MakeEnv("roundabout");
  auto algo = MakeAlgorithm("copo", env->obs_dim());
  Sampler sampler(std::move(env), algo.get(), {10.0, 5});
  const SampleResult a = sampler.Sample(40);
  ASSERT_TRUE(a.batch.Validate().ok()) << a.batch.Validate().message();
  EXPECT_EQ(a.env_steps, 40);
  const int d = a.batch.obs_dim;
  const auto& env_after = sampler.env();
  int alive_fragments = 0;
  for (int f = 0; f < a.batch.num_fragments(); ++f) {
    const int begin = a.batch.fragment_begin[f], end = a.batch.fragment_begin[f + 1];
    // One agent: the same LCF throughout; only the last step may end it.
    for (int t = begin; t < end; ++t) {
      EXPECT_EQ(a.batch.lcf[t], a.batch.lcf[begin]);
      if (t < end - 1) {
        EXPECT_FALSE(a.batch.terminated[t] || a.batch.truncated[t]);
      }
    }
    EXPECT_LT(std::fabs(a.batch.lcf[begin]), 0.6f);  // N(0, 0.1) clipped
    if (!a.batch.terminated[end - 1] && !a.batch.truncated[end - 1]) ++alive_fragments;
  }
  // The live agents are cut at the span's end; their next span starts where the bootstrap
  // observation left off.
  EXPECT_EQ(alive_fragments, static_cast<int>(env_after.agent_ids().size()));
  std::vector<std::vector<float>> bootstraps;
  for (int f = 0; f < a.batch.num_fragments(); ++f) {
    const int end = a.batch.fragment_begin[f + 1];
    if (a.batch.terminated[end - 1] || a.batch.truncated[end - 1]) continue;
    bootstraps.emplace_back(a.batch.bootstrap_obs.begin() + f * d,
                            a.batch.bootstrap_obs.begin() + (f + 1) * d);
  }
  const SampleResult b = sampler.Sample(5);
  std::set<std::vector<float>> starts;
  for (int f = 0; f < b.batch.num_fragments(); ++f) {
    const int begin = b.batch.fragment_begin[f];
    starts.emplace(b.batch.obs.begin() + begin * d, b.batch.obs.begin() + (begin + 1) * d);
  }
  for (const auto& boot : bootstraps) EXPECT_TRUE(starts.count(boot)) << "a cut agent went missing";
}

TEST(Sampler, EndedAgentsCloseTheirFragmentAndEpisodesAreCounted) {
  auto env = MakeEnv("bottleneck", /*max_steps=*/60);
  auto algo = MakeAlgorithm("ipo", env->obs_dim());
  Sampler sampler(std::move(env), algo.get(), {10.0, 2});
  const SampleResult r = sampler.Sample(130);  // two whole episodes and a bit
  ASSERT_TRUE(r.batch.Validate().ok());
  ASSERT_EQ(r.episodes.size(), 2u);
  int ended = 0;
  for (int f = 0; f < r.batch.num_fragments(); ++f) {
    const int end = r.batch.fragment_begin[f + 1];
    ended += r.batch.terminated[end - 1] || r.batch.truncated[end - 1];
  }
  const auto& e = r.episodes[0];
  EXPECT_EQ(e.steps(), 60);
  EXPECT_EQ(e.successes() + e.crash_vehicle() + e.crash_object() + e.out_of_road() + e.horizon(),
            e.agents());  // at the hard cap every agent ends
  EXPECT_GE(ended, e.agents() + r.episodes[1].agents());
  for (float x : r.batch.lcf) EXPECT_EQ(x, 0.0f);  // IPO has no LCF
}

TEST(Sampler, MeanFieldExtrasForMfpo) {
  auto env = MakeEnv("intersection");
  const int d = env->obs_dim();
  auto algo = MakeAlgorithm("mfpo", d, d + 2);
  Sampler sampler(std::move(env), algo.get(), {10.0, 3});
  const SampleResult r = sampler.Sample(20);
  ASSERT_TRUE(r.batch.Validate().ok()) << r.batch.Validate().message();
  EXPECT_EQ(r.batch.extra_dim, d + 2);
  // Mean observations stay in [0, 1]; mean actions are finite; some agent has neighbours.
  bool any = false;
  for (int t = 0; t < r.batch.size(); ++t) {
    for (int k = 0; k < d; ++k) {
      const float x = r.batch.critic_extra[t * (d + 2) + k];
      EXPECT_GE(x, 0.0f);
      EXPECT_LE(x, 1.0f);
      any |= x > 0;
    }
  }
  EXPECT_TRUE(any);
}

// Rows of one span grouped by env step: the agents that acted together.
std::map<int, std::vector<int>> RowsByStep(const learner::TrainBatch& b) {
  std::map<int, std::vector<int>> by_step;
  for (int t = 0; t < b.size(); ++t) by_step[b.step[t]].push_back(t);
  return by_step;
}

TEST(NeighbourRewards, RadiusIsInclusiveAndEgoNeverCounts) {
  // Two agents 5 m apart: within 5 each sees the other, within 4.99 nobody; an agent at
  // the ego's own position with another reward shows the ego's reward is left out.
  const sim::Vec2 pos[] = {{0, 0}, {3, 4}, {0, 0}};
  const float r[] = {10, 20, 40};
  const auto at5 = NeighbourRewards(pos, r, 5.0);
  EXPECT_FLOAT_EQ(at5[0], 30.0f);  // (20 + 40) / 2, not (10 + 20 + 40) / 3
  EXPECT_FLOAT_EQ(at5[1], 25.0f);  // (10 + 40) / 2
  EXPECT_FLOAT_EQ(at5[2], 15.0f);  // (10 + 20) / 2
  const auto short_radius = NeighbourRewards(pos, r, 4.99);
  EXPECT_FLOAT_EQ(short_radius[0], 40.0f);
  EXPECT_FLOAT_EQ(short_radius[1], 0.0f);  // alone: 0, not its own reward
  const sim::Vec2 one[] = {{1, 1}};
  const float r1[] = {7};
  EXPECT_FLOAT_EQ(NeighbourRewards(one, r1, 100.0)[0], 0.0f);
}

// The sampler's r_N with the configured radius and r_G over the step's agents: with a
// radius wider than any map every other agent is a neighbour, with a tiny one none is.
TEST(Sampler, NeighbourAndGlobalRewardsInTheBatch) {
  for (double radius : {1e6, 1e-6}) {
    auto env = MakeEnv("roundabout");
    auto algo = MakeAlgorithm("copo", env->obs_dim());
    Sampler sampler(std::move(env), algo.get(), {radius, 8});
    const learner::TrainBatch b = sampler.Sample(30).batch;
    ASSERT_TRUE(b.Validate().ok());
    int shared_steps = 0;
    for (const auto& [step, rows] : RowsByStep(b)) {
      const int n = static_cast<int>(rows.size());
      double sum = 0;
      for (int t : rows) sum += b.reward[t];
      shared_steps += n > 1;
      for (int t : rows) {
        EXPECT_NEAR(b.reward_global[t], sum / n, 1e-5) << "step " << step;
        const double others = n > 1 ? (sum - b.reward[t]) / (n - 1) : 0.0;
        EXPECT_NEAR(b.reward_neighbour[t], radius > 1 ? others : 0.0, 1e-5)
            << "step " << step << " radius " << radius;
      }
    }
    EXPECT_GT(shared_steps, 10);
    // Something to compare: rewards differ between agents.
    EXPECT_GT(*std::max_element(b.reward.begin(), b.reward.end()),
              *std::min_element(b.reward.begin(), b.reward.end()));
  }
}

std::unique_ptr<learner::Algorithm> MakeMfpo(int d, proto::AlgorithmConfig::MfpoCritic mode,
                                             double radius) {
  proto::AlgorithmConfig c;
  c.set_name("mfpo");
  c.set_hidden_units(16);
  c.set_mfpo_critic(mode);
  c.set_mfpo_radius_m(radius);
  auto a = learner::Algorithm::Create(c, d, learner::CriticExtraDim(c, d));
  EXPECT_TRUE(a.ok()) << a.status().message();
  return std::move(a.value());
}

// MFPO's extras (docs/spec.md 2.4), recomputed from the batch's own rows: with a radius wider than
// the map, the mean of the other agents' observations and (sampled) actions at that step.
TEST(Sampler, MeanFieldExtrasAreTheOtherAgentsMeans) {
  auto env = MakeEnv("intersection");
  const int d = env->obs_dim();
  auto algo = MakeMfpo(d, proto::AlgorithmConfig::MEAN_FIELD_ACTIONS, 1000);
  Sampler sampler(std::move(env), algo.get(), {10.0, 3});
  const learner::TrainBatch b = sampler.Sample(25).batch;
  ASSERT_TRUE(b.Validate().ok());
  ASSERT_EQ(b.extra_dim, d + 2);
  int checked = 0;
  for (const auto& [step, rows] : RowsByStep(b)) {
    const int n = static_cast<int>(rows.size());
    for (int t : rows) {
      std::vector<double> mean(d + 2, 0.0);
      for (int u : rows) {
        if (u == t || n < 2) continue;
        for (int k = 0; k < d; ++k) mean[k] += b.obs[u * d + k] / (n - 1);
        for (int k = 0; k < 2; ++k) mean[d + k] += b.actions[u * 2 + k] / (n - 1);
      }
      for (int k = 0; k < d + 2; ++k)
        ASSERT_NEAR(b.critic_extra[t * (d + 2) + k], mean[k], 1e-4)
            << "step " << step << " row " << t << " column " << k;
      ++checked;
    }
  }
  EXPECT_GT(checked, 25);
}

TEST(Sampler, MeanFieldExtrasOfAnAgentAloneAreZero) {
  // A radius no two vehicles are within: nobody's neighbour, and never the ego itself.
  for (auto mode : {proto::AlgorithmConfig::MEAN_FIELD_ACTIONS, proto::AlgorithmConfig::MEAN_FIELD,
                    proto::AlgorithmConfig::CONCAT}) {
    auto env = MakeEnv("intersection");
    const int d = env->obs_dim();
    auto algo = MakeMfpo(d, mode, 1e-6);
    Sampler sampler(std::move(env), algo.get(), {10.0, 3});
    const learner::TrainBatch b = sampler.Sample(10).batch;
    ASSERT_TRUE(b.Validate().ok());
    ASSERT_GT(b.critic_extra.size(), 0u);
    for (float x : b.critic_extra) ASSERT_EQ(x, 0.0f) << "mode " << mode;
  }
}

TEST(Sampler, ConcatExtrasAreDistinctOtherAgents) {
  auto env = MakeEnv("intersection");
  const int d = env->obs_dim(), w = d + 2, k_max = 4;
  auto algo = MakeMfpo(d, proto::AlgorithmConfig::CONCAT, 1000);
  Sampler sampler(std::move(env), algo.get(), {10.0, 4});
  const learner::TrainBatch b = sampler.Sample(15).batch;
  ASSERT_TRUE(b.Validate().ok());
  ASSERT_EQ(b.extra_dim, k_max * w);
  auto row_block = [&](int u) {
    std::vector<float> v(b.obs.begin() + u * d, b.obs.begin() + (u + 1) * d);
    v.push_back(b.actions[2 * u]);
    v.push_back(b.actions[2 * u + 1]);
    return v;
  };
  for (const auto& [step, rows] : RowsByStep(b)) {
    const int n = static_cast<int>(rows.size());
    for (int t : rows) {
      std::set<int> used;
      for (int k = 0; k < k_max; ++k) {
        const float* blk = b.critic_extra.data() + t * k_max * w + k * w;
        const std::vector<float> got(blk, blk + w);
        if (k >= std::min(k_max, n - 1)) {
          EXPECT_EQ(got, std::vector<float>(w, 0.0f));  // fewer neighbours than K: zeros
          continue;
        }
        int match = -1;
        for (int u : rows)
          if (u != t && !used.count(u) && row_block(u) == got) match = u;
        EXPECT_GE(match, 0) << "block " << k << " of row " << t << " is no other agent";
        used.insert(match);
      }
    }
  }
}

TEST(Sampler, SameSeedSameFragments) {
  auto run = [](uint64_t seed) {
    auto env = MakeEnv("tollgate");
    auto algo = MakeAlgorithm("copo", env->obs_dim());
    Sampler sampler(std::move(env), algo.get(), {10.0, seed});
    return sampler.Sample(30).batch.actions;
  };
  EXPECT_EQ(run(4), run(4));
  EXPECT_NE(run(4), run(5));
}

}  // namespace
}  // namespace copo::worker
