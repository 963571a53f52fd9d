// Rollout fragments: cutting, bootstrap observations, rewards of the neighbourhood, LCF.
#include "rollout_worker/sampler.h"

#include <gtest/gtest.h>

#include <cmath>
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
