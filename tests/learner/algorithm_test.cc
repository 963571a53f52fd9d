// The algorithms' behaviour on constructed batches (docs/spec.md 2).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>

#include "tests/learner/test_batch.h"

namespace copo::learner {
namespace {

using testing::BatchSpec;
using testing::MakeBatch;
using testing::SmallConfig;

std::unique_ptr<Algorithm> Make(const proto::AlgorithmConfig& c, int obs_dim = 6,
                                int extra_dim = 0) {
  auto a = Algorithm::Create(c, obs_dim, extra_dim);
  EXPECT_TRUE(a.ok()) << a.status().message();
  return a.ok() ? std::move(a.value()) : nullptr;
}

bool SameBits(std::span<const float> a, std::span<const float> b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

TEST(Algorithm, UnknownNameListsTheValidOnes) {
  proto::AlgorithmConfig c;
  c.set_name("dqn");
  auto a = Algorithm::Create(c, 10);
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.status().message().find("valid: ipo, copo, mfpo, cl"), std::string::npos)
      << a.status().message();
}

TEST(Algorithm, SameSeedSameWeightsBitForBit) {
  for (const char* name : {"ipo", "copo"}) {
    auto a = Make(SmallConfig(name, 7)), b = Make(SmallConfig(name, 7));
    const TrainBatch batch = MakeBatch(*a, BatchSpec{}, 11);
    ASSERT_TRUE(a->Update(batch).ok());
    ASSERT_TRUE(b->Update(batch).ok());
    EXPECT_TRUE(SameBits(a->policy().params(), b->policy().params())) << name;
    EXPECT_TRUE(SameBits(a->critic(0)->params(), b->critic(0)->params())) << name;
    EXPECT_EQ(a->lcf().p, b->lcf().p);
    // And the update changed something.
    auto fresh = Make(SmallConfig(name, 7));
    EXPECT_FALSE(SameBits(a->policy().params(), fresh->policy().params())) << name;
  }
}

TEST(Algorithm, TwoThreadsGiveTheSameWeightsAsOne) {
  for (const char* name : {"ipo", "copo"}) {
    proto::AlgorithmConfig one = SmallConfig(name, 7), two = SmallConfig(name, 7);
    two.set_threads(2);
    auto a = Make(one), b = Make(two);
    const TrainBatch batch = MakeBatch(*a, BatchSpec{}, 12);
    ASSERT_TRUE(a->Update(batch).ok());
    ASSERT_TRUE(b->Update(batch).ok());
    EXPECT_TRUE(SameBits(a->policy().params(), b->policy().params())) << name;
    for (int k = 0; k < 3; ++k)
      if (a->critic(k)) {
        EXPECT_TRUE(SameBits(a->critic(k)->params(), b->critic(k)->params()));
      }
    EXPECT_EQ(a->lcf().p, b->lcf().p) << name;
    EXPECT_EQ(a->lcf().q, b->lcf().q) << name;
  }
}

TEST(Algorithm, ValueLossClipSettingChangesOnlyTheCritics) {
  // Returns far beyond sqrt(value_clip): RLlib 1.11's clamped square leaves the critic where
  // it started, the clipped change moves it; the policy's update is the same in both (its
  // advantages come from the values at sampling).
  proto::AlgorithmConfig change = SmallConfig("ipo", 7), clamped = change;
  change.set_value_loss_clip(proto::AlgorithmConfig::CLIPPED_CHANGE);
  clamped.set_value_loss_clip(proto::AlgorithmConfig::CLAMPED_SQUARE);
  change.set_value_clip(1.0f);
  clamped.set_value_clip(1.0f);
  auto a = Make(change), b = Make(clamped), fresh = Make(change);
  TrainBatch batch = MakeBatch(*a, BatchSpec{}, 13);
  for (float& r : batch.reward) r = 50.0f;
  ASSERT_TRUE(a->Update(batch).ok());
  ASSERT_TRUE(b->Update(batch).ok());
  EXPECT_FALSE(SameBits(a->critic(0)->params(), fresh->critic(0)->params()));
  EXPECT_TRUE(SameBits(b->critic(0)->params(), fresh->critic(0)->params()));
  EXPECT_TRUE(SameBits(a->policy().params(), b->policy().params()));
}

// The default is the clipped change for every algorithm, as every CoPO script trained
// (RLlib 1.2's PPO loss and CoPO's own). BY_ALGORITHM, kept for the trials of 2026-12-24,
// resolves to the clipped change for the two CoPO trainers and the clamped square for the rest.
TEST(Algorithm, DefaultClipsTheChangeAndByAlgorithmResolvesPerAlgorithm) {
  const std::map<std::string, proto::AlgorithmConfig::ValueLossClip> by_algorithm = {
      {"ipo", proto::AlgorithmConfig::CLAMPED_SQUARE},
      {"copo", proto::AlgorithmConfig::CLIPPED_CHANGE},
      {"mfpo", proto::AlgorithmConfig::CLAMPED_SQUARE},
      {"cl", proto::AlgorithmConfig::CLAMPED_SQUARE},
      {"copo_fixed_lcf", proto::AlgorithmConfig::CLIPPED_CHANGE},
      {"ipo_global", proto::AlgorithmConfig::CLAMPED_SQUARE},
      {"ipo_neighbour", proto::AlgorithmConfig::CLAMPED_SQUARE},
      {"ipo_lcf_sweep", proto::AlgorithmConfig::CLAMPED_SQUARE}};
  ASSERT_EQ(by_algorithm.size(), AlgorithmNames().size());
  for (const std::string& name : AlgorithmNames()) {
    proto::AlgorithmConfig config;
    config.set_name(name);
    auto traits = TraitsOf(name);
    ASSERT_TRUE(traits.ok());
    EXPECT_EQ(config.value_loss_clip(), proto::AlgorithmConfig::CLIPPED_CHANGE) << "the default";
    EXPECT_EQ(ValueLossOf(config, traits.value()), proto::AlgorithmConfig::CLIPPED_CHANGE) << name;
    config.set_value_loss_clip(proto::AlgorithmConfig::BY_ALGORITHM);
    ASSERT_TRUE(by_algorithm.count(name)) << name;
    EXPECT_EQ(ValueLossOf(config, traits.value()), by_algorithm.at(name)) << name;
    config.set_value_loss_clip(proto::AlgorithmConfig::CLAMPED_SQUARE);
    EXPECT_EQ(ValueLossOf(config, traits.value()), proto::AlgorithmConfig::CLAMPED_SQUARE)
        << name << ": a forced loss wins";
  }
  // And in an update: under BY_ALGORITHM IPO moves its critic as the clamped square does,
  // CoPO as the clipped change does.
  for (const auto& [name, loss] : {std::pair{"ipo", proto::AlgorithmConfig::CLAMPED_SQUARE},
                                   std::pair{"copo", proto::AlgorithmConfig::CLIPPED_CHANGE}}) {
    proto::AlgorithmConfig by = SmallConfig(name, 11), forced = by;
    by.set_value_loss_clip(proto::AlgorithmConfig::BY_ALGORITHM);
    forced.set_value_loss_clip(loss);
    auto a = Make(by), b = Make(forced);
    TrainBatch batch = MakeBatch(*a, BatchSpec{}, 17);
    for (float& r : batch.reward) r = 50.0f;
    ASSERT_TRUE(a->Update(batch).ok());
    ASSERT_TRUE(b->Update(batch).ok());
    EXPECT_TRUE(SameBits(a->critic(0)->params(), b->critic(0)->params())) << name;
  }
}

// An agent ended by its horizon: by default its return stops there with value 0, as at a
// terminal step (RLlib 1.2 under MetaDrive's done); with bootstrap_at_horizon it takes the
// value of its last observation, and the update differs.
TEST(Algorithm, HorizonEndsAReturnUnlessItBootstraps) {
  for (const char* name : {"ipo", "copo"}) {
    proto::AlgorithmConfig config = SmallConfig(name, 5);
    EXPECT_FALSE(config.bootstrap_at_horizon()) << "the default";
    proto::AlgorithmConfig bootstraps = config;
    bootstraps.set_bootstrap_at_horizon(true);
    BatchSpec spec;
    spec.terminate_last = false;  // every fragment's last step is a horizon (truncated)
    auto probe = Make(config);
    const TrainBatch horizon = MakeBatch(*probe, spec, 21);
    TrainBatch terminal = horizon;
    for (size_t i = 0; i < terminal.truncated.size(); ++i)
      if (terminal.truncated[i]) {
        terminal.truncated[i] = 0;
        terminal.terminated[i] = 1;
      }
    auto a = Make(config), b = Make(config), c = Make(bootstraps);
    ASSERT_TRUE(a->Update(horizon).ok());
    ASSERT_TRUE(b->Update(terminal).ok());
    ASSERT_TRUE(c->Update(horizon).ok());
    EXPECT_TRUE(SameBits(a->policy().params(), b->policy().params())) << name;
    EXPECT_TRUE(SameBits(a->critic(0)->params(), b->critic(0)->params())) << name;
    EXPECT_FALSE(SameBits(a->policy().params(), c->policy().params())) << name;
    EXPECT_FALSE(SameBits(a->critic(0)->params(), c->critic(0)->params())) << name;
  }
}

// At a fragment's cut the reference bootstraps CoPO's individual value and MFPO's (CCPPO's)
// from the cut step's own value, every other value from the next observation: so with
// cut_bootstrap_reference on, another next observation leaves critic 0 of CoPO and MFPO
// untouched and moves IPO's; off, it moves every critic 0.
TEST(Algorithm, CutBootstrapFollowsTheReferenceCode) {
  for (const auto& [name, own_value] :
       {std::pair{"copo", true}, std::pair{"mfpo", true}, std::pair{"copo_fixed_lcf", true},
        std::pair{"ipo", false}, std::pair{"cl", false}}) {
    for (bool reference : {true, false}) {
      proto::AlgorithmConfig config = SmallConfig(name, 9);
      EXPECT_TRUE(config.cut_bootstrap_reference()) << "the default";
      config.set_cut_bootstrap_reference(reference);
      BatchSpec spec;
      spec.terminate_last = false;
      const int extra = CriticExtraDim(config, 6);
      auto probe = Make(config, 6, extra);
      ASSERT_TRUE(probe) << name;
      TrainBatch cut = MakeBatch(*probe, spec, 23);
      std::fill(cut.truncated.begin(), cut.truncated.end(), 0);  // cuts, not horizons
      TrainBatch other = cut;
      for (float& x : other.bootstrap_obs) x = 1.0f - x;
      for (float& x : other.bootstrap_extra) x = 1.0f - x;
      auto a = Make(config, 6, extra), b = Make(config, 6, extra);
      ASSERT_TRUE(a->Update(cut).ok());
      ASSERT_TRUE(b->Update(other).ok());
      EXPECT_EQ(SameBits(a->critic(0)->params(), b->critic(0)->params()), reference && own_value)
          << name << (reference ? " reference" : " next observation");
      if (a->critic(1)) {  // CoPO's neighbourhood value bootstraps from the next observation
        EXPECT_FALSE(SameBits(a->critic(1)->params(), b->critic(1)->params())) << name;
      }
    }
  }
}

TEST(Algorithm, CopoWithLcfPinnedAtZeroAndNoMetaUpdateIsIpo) {
  proto::AlgorithmConfig copo = SmallConfig("copo", 3);
  copo.set_lcf_in_observation(false);
  copo.set_lcf_meta_update(false);
  copo.set_lcf_mu_initial(0);
  copo.set_lcf_sigma_initial(1e-30f);
  proto::AlgorithmConfig ipo = SmallConfig("ipo", 3);
  auto a = Make(copo), b = Make(ipo);
  BatchSpec spec;
  spec.lcf = 0.0f;  // phi = 0 for every agent: A_C = A_I
  const TrainBatch batch = MakeBatch(*b, spec, 5);
  ASSERT_TRUE(a->Update(batch).ok());
  ASSERT_TRUE(b->Update(batch).ok());
  EXPECT_TRUE(SameBits(a->policy().params(), b->policy().params()));
  EXPECT_TRUE(SameBits(a->critic(0)->params(), b->critic(0)->params()));
  EXPECT_EQ(a->kl_coeff(), b->kl_coeff());
}

// The KL of an update does not depend on kl_target (only the coefficient's adaption after
// it does), so one measured KL K lets each branch be chosen by the target.
double KlOfFirstUpdate(const proto::AlgorithmConfig& c) {
  auto a = Make(c);
  auto stats = a->Update(MakeBatch(*a, BatchSpec{}, 1));
  EXPECT_TRUE(stats.ok());
  return stats.ok() ? stats->kl : 0.0;
}

TEST(Algorithm, AdaptiveKlCoefficientMovesAsSpecified) {
  // docs/spec.md 2.2 (RLlib's PPO): KL > 2 target: x 1.5; KL < target / 2: x 0.5; else kept.
  proto::AlgorithmConfig c = SmallConfig("ipo");
  c.set_learning_rate(3e-3f);
  c.set_kl_coeff_initial(0.2f);
  const double kl = KlOfFirstUpdate(c);
  ASSERT_GT(kl, 1e-6);
  const double beta = static_cast<double>(0.2f);
  struct Case {
    double target_over_kl, expected;
  } cases[] = {
      {1 / 2.1, beta * 1.5},               // KL just above 2 target
      {1 / 1.9, beta},                     // just below: kept
      {1.0, beta},           {1.9, beta},  // KL just above target / 2: kept
      {2.1, beta * 0.5},                   // just below
  };
  for (const Case& k : cases) {
    proto::AlgorithmConfig ck = c;
    ck.set_kl_target(static_cast<float>(kl * k.target_over_kl));
    auto a = Make(ck);
    auto stats = a->Update(MakeBatch(*a, BatchSpec{}, 1));
    ASSERT_TRUE(stats.ok());
    EXPECT_DOUBLE_EQ(stats->kl, kl);  // the same update whatever the target
    EXPECT_DOUBLE_EQ(a->kl_coeff(), k.expected) << "target = KL x " << k.target_over_kl;
    EXPECT_DOUBLE_EQ(stats->kl_coeff, k.expected);
  }
  // It compounds: the second update starts from the adapted coefficient.
  proto::AlgorithmConfig tiny = c;
  tiny.set_kl_target(1e3f);  // every KL is below target / 2
  auto a = Make(tiny);
  ASSERT_TRUE(a->Update(MakeBatch(*a, BatchSpec{}, 1)).ok());
  ASSERT_TRUE(a->Update(MakeBatch(*a, BatchSpec{}, 2)).ok());
  EXPECT_DOUBLE_EQ(a->kl_coeff(), beta * 0.25);
  proto::AlgorithmConfig huge = c;
  huge.set_kl_target(1e-12f);  // every KL is above 2 target
  auto b = Make(huge);
  ASSERT_TRUE(b->Update(MakeBatch(*b, BatchSpec{}, 1)).ok());
  ASSERT_TRUE(b->Update(MakeBatch(*b, BatchSpec{}, 2)).ok());
  EXPECT_DOUBLE_EQ(b->kl_coeff(), beta * 2.25);
}

TEST(Algorithm, NanBatchIsRejectedCountedAndWeightsKept) {
  auto a = Make(SmallConfig("copo"));
  TrainBatch batch = MakeBatch(*a, BatchSpec{}, 2);
  batch.reward[17] = std::numeric_limits<float>::quiet_NaN();
  const std::vector<float> before(a->policy().params().begin(), a->policy().params().end());
  auto stats = a->Update(batch);
  ASSERT_FALSE(stats.ok());
  EXPECT_NE(stats.status().message().find("reward"), std::string::npos);
  EXPECT_EQ(a->rejected_batches(), 1);
  EXPECT_TRUE(SameBits(before, a->policy().params()));
  batch.reward[17] = 0;
  batch.obs.pop_back();  // a shape error
  EXPECT_FALSE(a->Update(batch).ok());
  EXPECT_EQ(a->rejected_batches(), 2);
}

// CoPO with every phi = 1 and no meta update: A_C = cos(pi/2) A_I + sin(pi/2) A_N = A_N,
// so its policy follows IPO on the neighbourhood reward (same seed: the same initial
// policy and critics 0, 1, the same minibatches). Swapped cos / sin would give IPO's
// policy, a dropped pi/2 (angle 1 rad) neither.
TEST(Algorithm, CopoWithLcfOneFollowsTheNeighbourhoodAdvantage) {
  proto::AlgorithmConfig copo = SmallConfig("copo", 3);
  copo.set_lcf_in_observation(false);
  copo.set_lcf_meta_update(false);
  // Every one with CoPO's value loss, so that only the policy objectives differ.
  auto clipped = [](const std::string& name) {
    proto::AlgorithmConfig c = SmallConfig(name, 3);
    c.set_value_loss_clip(proto::AlgorithmConfig::CLIPPED_CHANGE);
    return c;
  };
  auto a = Make(copo), nb = Make(clipped("ipo_neighbour")), ipo = Make(clipped("ipo"));
  BatchSpec spec;
  spec.lcf = 1.0f;
  const TrainBatch batch = MakeBatch(*nb, spec, 5);
  ASSERT_TRUE(a->Update(batch).ok());
  ASSERT_TRUE(nb->Update(batch).ok());
  ASSERT_TRUE(ipo->Update(batch).ok());
  auto max_diff = [](std::span<const float> x, std::span<const float> y) {
    double d = 0;
    for (size_t i = 0; i < x.size(); ++i) d = std::max(d, std::fabs(double(x[i]) - y[i]));
    return d;
  };
  const double to_nb = max_diff(a->policy().params(), nb->policy().params());
  const double to_ipo = max_diff(a->policy().params(), ipo->policy().params());
  std::printf("copo(phi = 1) policy vs ipo_neighbour: %.3g, vs ipo: %.3g\n", to_nb, to_ipo);
  EXPECT_LT(to_nb, 1e-5);
  EXPECT_GT(to_ipo, 1e-4);
  EXPECT_TRUE(SameBits(a->critic(1)->params(), nb->critic(1)->params()));
}

// Which reward each ablation's policy follows: its update must not change when the other
// two rewards are replaced by fresh noise, and must change when its own is.
TEST(Algorithm, EachObjectiveReadsItsOwnReward) {
  struct Case {
    const char* name;
    int own;  // 0 r_I, 1 r_N, 2 r_G
  } cases[] = {{"ipo", 0}, {"ipo_neighbour", 1}, {"ipo_global", 2}};
  for (const Case& k : cases) {
    auto probe = Make(SmallConfig(k.name, 6));
    const TrainBatch base = MakeBatch(*probe, BatchSpec{}, 9);
    auto policy_after = [&](int rewrite) {
      TrainBatch b = base;
      std::vector<float>* r[3] = {&b.reward, &b.reward_neighbour, &b.reward_global};
      Rng rng(77 + rewrite);
      if (rewrite >= 0)
        for (float& x : *r[rewrite]) x = static_cast<float>(rng.Normal());
      auto a = Make(SmallConfig(k.name, 6));
      EXPECT_TRUE(a->Update(b).ok());
      return std::vector<float>(a->policy().params().begin(), a->policy().params().end());
    };
    const std::vector<float> ref = policy_after(-1);
    for (int rw = 0; rw < 3; ++rw) {
      if (rw == k.own)
        EXPECT_FALSE(SameBits(ref, policy_after(rw))) << k.name << " ignores its reward " << rw;
      else
        EXPECT_TRUE(SameBits(ref, policy_after(rw))) << k.name << " reads reward " << rw;
    }
  }
}

// A batch of one-step episodes whose individual reward is noise while the global one pays
// for the first action component: over a few updates ipo_global's mean action rises, IPO's
// does not.
double MeanActionAfterTraining(const char* name) {
  proto::AlgorithmConfig c = SmallConfig(name, 2);
  c.set_learning_rate(1e-3f);
  auto a = Make(c);
  BatchSpec spec;
  spec.length = 1;
  spec.fragments = 512;
  const std::vector<float> probe_obs(512 * 6, 0.5f), probe_lcf(512, 0.0f);
  for (int it = 0; it < 15; ++it) {
    TrainBatch b = MakeBatch(*a, spec, 100 + it);
    Rng rng(500 + it);
    for (int t = 0; t < b.size(); ++t) {
      b.reward[t] = static_cast<float>(rng.Normal());                  // noise
      b.reward_neighbour[t] = static_cast<float>(rng.Normal());        // noise
      b.reward_global[t] = std::clamp(b.actions[2 * t], -1.0f, 1.0f);  // the signal
    }
    EXPECT_TRUE(a->Update(b).ok());
  }
  nn::MatrixF heads;
  a->PolicyHeads(probe_obs, probe_lcf, 512, &heads);
  return heads.row(0).mean();
}

TEST(Algorithm, IpoGlobalFollowsTheGlobalRewardIpoDoesNot) {
  const double global = MeanActionAfterTraining("ipo_global");
  const double ipo = MeanActionAfterTraining("ipo");
  std::printf("mean action 0 after training: ipo_global %.3f, ipo %.3f\n", global, ipo);
  // (Seen: 1.93 and -0.07; noise alone lets IPO drift a little.)
  EXPECT_GT(global, 1.0);
  EXPECT_LT(std::fabs(ipo), 0.4);
}

// CoPO's meta update on a batch where the global advantage follows the neighbourhood one
// (altruism pays) raises mu; where it opposes it, lowers mu.
double MuAfterMetaUpdate(float sign) {
  proto::AlgorithmConfig c = SmallConfig("copo", 4);
  c.set_learning_rate(1e-8f);  // the policy stays put: theta_new ~ theta_old
  c.set_lcf_learning_rate(1e-2f);
  c.set_lcf_epochs(3);
  auto a = Make(c);
  BatchSpec spec;
  spec.length = 1;
  spec.fragments = 1024;
  spec.lcf = std::numeric_limits<float>::quiet_NaN();
  spec.rewards = [sign](Rng& rng, float* ri, float* rn, float* rg) {
    *ri = static_cast<float>(rng.Normal());
    *rn = static_cast<float>(rng.Normal());
    *rg = sign * *rn;
  };
  EXPECT_TRUE(a->Update(MakeBatch(*a, spec, 8)).ok());
  return a->lcf().mu();
}

TEST(Algorithm, MetaUpdateMovesMuTowardsWhatTheGlobalAdvantageRewards) {
  const double up = MuAfterMetaUpdate(+1), down = MuAfterMetaUpdate(-1);
  std::printf("mu after the meta update: %.4f (altruism pays), %.4f (it costs)\n", up, down);
  EXPECT_GT(up, 0.01);
  EXPECT_LT(down, -0.01);
}

TEST(Algorithm, MfpoChecksItsCriticExtras) {
  proto::AlgorithmConfig c = SmallConfig("mfpo");
  EXPECT_FALSE(Algorithm::Create(c, 6, 3).ok());  // needs obs_dim + 2 = 8
  auto a = Make(c, 6, 8);
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->critic(0)->in_dim(), 14);
  EXPECT_TRUE(a->Update(MakeBatch(*a, BatchSpec{}, 3)).ok());
  c.set_mfpo_critic(proto::AlgorithmConfig::CONCAT);
  EXPECT_TRUE(Algorithm::Create(c, 6, 4 * 8).ok());
  c.set_mfpo_critic(proto::AlgorithmConfig::MEAN_FIELD);
  EXPECT_TRUE(Algorithm::Create(c, 6, 6).ok());
}

TEST(Algorithm, TraitsOfEveryNamedAlgorithm) {
  EXPECT_EQ(Make(SmallConfig("ipo"))->critic(1), nullptr);
  auto copo = Make(SmallConfig("copo"));
  EXPECT_NE(copo->critic(1), nullptr);
  EXPECT_NE(copo->critic(2), nullptr);
  EXPECT_EQ(copo->policy_input_dim(), 7);  // obs + (phi + 1) / 2
  EXPECT_NE(Make(SmallConfig("ipo_global"))->critic(2), nullptr);
  EXPECT_NE(Make(SmallConfig("ipo_neighbour"))->critic(1), nullptr);
  Rng rng(1);
  auto sweep = Make(SmallConfig("ipo_lcf_sweep"));
  for (int i = 0; i < 100; ++i) {
    const double phi = sweep->DrawLcf(rng);
    EXPECT_GE(phi, 0.0);
    EXPECT_LE(phi, 1.0);
  }
  auto fixed = Make(SmallConfig("copo_fixed_lcf"));
  double sum = 0, sq = 0;
  for (int i = 0; i < 4000; ++i) {
    const double phi = fixed->DrawLcf(rng);
    sum += phi;
    sq += phi * phi;
  }
  EXPECT_NEAR(sum / 4000, 0.0, 0.01);
  EXPECT_NEAR(std::sqrt(sq / 4000), 0.1, 0.01);
  EXPECT_EQ(Make(SmallConfig("ipo"))->DrawLcf(rng), 0.0);
}

TEST(Curriculum, FourEqualPhases) {
  EXPECT_EQ(CurriculumAgents(40, 0, 1000), 10);
  EXPECT_EQ(CurriculumAgents(40, 249, 1000), 10);
  EXPECT_EQ(CurriculumAgents(40, 250, 1000), 20);
  EXPECT_EQ(CurriculumAgents(40, 600, 1000), 30);
  EXPECT_EQ(CurriculumAgents(40, 999, 1000), 40);
  EXPECT_EQ(CurriculumAgents(40, 5000, 1000), 40);
  // Rounded down, as ippo_cl.py's int(target_num_agents / 4 * k): the Parking Lot's 10
  // agents give 2, 5, 7, 10; the Intersection's 30 give 7, 15, 22, 30.
  EXPECT_EQ(CurriculumAgents(10, 0, 1000), 2);
  EXPECT_EQ(CurriculumAgents(10, 250, 1000), 5);
  EXPECT_EQ(CurriculumAgents(10, 500, 1000), 7);
  EXPECT_EQ(CurriculumAgents(10, 750, 1000), 10);
  EXPECT_EQ(CurriculumAgents(30, 0, 1000), 7);
  EXPECT_EQ(CurriculumAgents(30, 500, 1000), 22);
  EXPECT_EQ(CurriculumAgents(3, 0, 1000), 1);  // never none
}

TEST(Curriculum, OnlyTheLastQuarterCountsForTheMeasures) {
  // The benchmark's notebook: CL's rows with timesteps_total > 1.5M of 2M.
  EXPECT_FALSE(CountsForMeasures(true, 1'500'000, 2'000'000));
  EXPECT_TRUE(CountsForMeasures(true, 1'500'001, 2'000'000));
  EXPECT_FALSE(CountsForMeasures(true, 750'000, 1'000'000));
  EXPECT_TRUE(CountsForMeasures(true, 751'200, 1'000'000));
  EXPECT_TRUE(CountsForMeasures(false, 0, 1'000'000));  // every other algorithm: every row
}

}  // namespace
}  // namespace copo::learner

namespace copo::learner {
namespace {

TEST(Checkpoint, SaveLoadContinuesBitForBit) {
  // Two updates in a row equal one update, a save and load into a fresh algorithm, and
  // the second update there.
  auto a = Make(SmallConfig("copo", 5));
  const TrainBatch b1 = MakeBatch(*a, BatchSpec{}, 1), b2 = MakeBatch(*a, BatchSpec{}, 2);
  ASSERT_TRUE(a->Update(b1).ok());
  proto::Checkpoint ckpt;
  a->Save(&ckpt);
  ASSERT_TRUE(a->Update(b2).ok());
  auto b = Make(SmallConfig("copo", 99));  // another seed: everything must come from ckpt
  ASSERT_TRUE(b->Load(ckpt).ok());
  EXPECT_EQ(b->iterations(), 1);
  ASSERT_TRUE(b->Update(b2).ok());
  EXPECT_TRUE(SameBits(a->policy().params(), b->policy().params()));
  EXPECT_TRUE(SameBits(a->critic(2)->params(), b->critic(2)->params()));
  EXPECT_EQ(a->lcf().p, b->lcf().p);
  EXPECT_EQ(a->kl_coeff(), b->kl_coeff());
}

TEST(Checkpoint, WrongAlgorithmOrShapeIsRefusedAndChangesNothing) {
  auto a = Make(SmallConfig("copo"));
  proto::Checkpoint ckpt;
  a->Save(&ckpt);
  auto ipo = Make(SmallConfig("ipo"));
  Status s = ipo->Load(ckpt);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("algorithm 'copo'"), std::string::npos) << s.message();
  auto other = Make(SmallConfig("copo"), 9);  // obs 9, not 6
  s = other->Load(ckpt);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("observation size 6"), std::string::npos) << s.message();
  proto::Checkpoint bad = ckpt;
  bad.mutable_policy()->mutable_values()->RemoveLast();
  auto c = Make(SmallConfig("copo", 3));
  const std::vector<float> before(c->policy().params().begin(), c->policy().params().end());
  EXPECT_FALSE(c->Load(bad).ok());
  EXPECT_TRUE(SameBits(before, c->policy().params()));
  bad = ckpt;
  bad.set_schema_version(1);
  EXPECT_FALSE(c->Load(bad).ok());
}

TEST(Weights, BroadcastCarriesPolicyAndLcf) {
  auto a = Make(SmallConfig("copo", 1)), b = Make(SmallConfig("copo", 2));
  a->set_lcf(LcfDistribution::FromMuSigma(0.3, 0.2));
  proto::Weights w;
  a->SaveWeights(7, &w);
  EXPECT_EQ(w.policy_version(), 7);
  ASSERT_TRUE(b->LoadWeights(w).ok());
  EXPECT_TRUE(SameBits(a->policy().params(), b->policy().params()));
  EXPECT_NEAR(b->lcf().mu(), 0.3, 1e-12);
  auto ipo = Make(SmallConfig("ipo"));
  EXPECT_FALSE(ipo->LoadWeights(w).ok());
}

}  // namespace
}  // namespace copo::learner
