// Settings profiles (common/config/profiles.h, docs/spec.md 2.5): both files parse and resolve
// to valid trials, "paper" is exactly the defaults, every "reference" value is the CoPO
// scripts' number, the precedence profile < --config < flags < --set, unknown names refused.
#include "common/config/profiles.h"

#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "common/config/trial_settings.h"
#include "coordinator/trial_runner.h"
#include "tests/temp_dir.h"

namespace copo {
namespace {

using coordinator::ResolveTrial;
using coordinator::TrainOptions;

TrainOptions Options(const std::string& settings, const std::string& out,
                     const std::string& algo = "copo") {
  TrainOptions o;
  o.scenario = "intersection";
  o.algorithm = algo;
  o.settings = settings;
  o.out = out;
  return o;
}

TEST(Profiles, BothParseAndResolveToValidTrials) {
  testing::TempDir dir;
  ASSERT_EQ(config::ProfileNames(), (std::vector<std::string>{"paper", "reference"}));
  for (const std::string& name : config::ProfileNames())
    for (const char* algo : {"ipo", "copo", "mfpo", "cl", "ipo_neighbour"}) {
      proto::TrialConfig merged;
      ASSERT_TRUE(config::MergeProfile(name, &merged).ok()) << name;
      auto trial = ResolveTrial(Options(name, dir.str(), algo));
      ASSERT_TRUE(trial.ok()) << name << " " << algo << ": " << trial.status().message();
      EXPECT_TRUE(config::ValidateTrial(trial.value()).ok());
      EXPECT_EQ(trial->algorithm().name(), algo);  // a profile leaves the algorithm alone
      EXPECT_EQ(trial->env().scenario(), "intersection");
    }
}

TEST(Profiles, PaperIsExactlyTheDefaults) {
  testing::TempDir dir;
  auto with = ResolveTrial(Options("paper", dir.str()));
  auto without = ResolveTrial(Options("", dir.str()));
  ASSERT_TRUE(with.ok() && without.ok());
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(with.value(), without.value()))
      << with->DebugString();
  auto differ = config::ProfileDifferences("paper");
  ASSERT_TRUE(differ.ok());
  EXPECT_TRUE(differ->empty()) << differ->front();
}

// The CoPO repository at 86975e9 (copo_code/copo/) and RLlib's PPO defaults.
TEST(Profiles, ReferenceHoldsTheCoPOScriptsValues) {
  proto::TrialConfig t;
  ASSERT_TRUE(config::MergeProfile("reference", &t).ok());
  const proto::AlgorithmConfig& a = t.algorithm();
  const proto::EnvConfig& e = t.env();
  EXPECT_EQ(t.train_batch_env_steps(), 1024);  // algo_ippo/ippo.py:12
  EXPECT_EQ(t.fragment_env_steps(), 200);      // algo_ippo/ippo.py:10
  EXPECT_EQ(e.neighbour_radius_m(), 40.0);     // train_all_copo_dist.py:36
  EXPECT_TRUE(e.neighbours_after_step());      // ccenv.py:19-32
  EXPECT_EQ(e.horizon(), 1000);                // multi_agent_metadrive.py:31
  EXPECT_EQ(e.dead_vehicle_time_s(), 2.5);     // multi_agent_metadrive.py:22, 25 steps
  EXPECT_EQ(e.num_agents(), 0);                // MetaDrive's per-scenario default
  EXPECT_EQ(a.hidden_units(), 256);            // RLlib fcnet_hiddens [256, 256]
  EXPECT_EQ(a.hidden_layers(), 2);
  EXPECT_EQ(a.sgd_epochs(), 5);                   // algo_ippo/ippo.py:13
  EXPECT_EQ(a.minibatch_size(), 512);             // algo_ippo/ippo.py:11
  EXPECT_FLOAT_EQ(a.learning_rate(), 3e-4f);      // algo_ippo/ippo.py:14
  EXPECT_FLOAT_EQ(a.clip_epsilon(), 0.3f);        // RLlib clip_param
  EXPECT_FLOAT_EQ(a.value_clip(), 10.0f);         // RLlib vf_clip_param
  EXPECT_FLOAT_EQ(a.kl_coeff_initial(), 0.2f);    // RLlib kl_coeff
  EXPECT_FLOAT_EQ(a.kl_target(), 0.01f);          // RLlib kl_target
  EXPECT_FLOAT_EQ(a.gae_lambda(), 0.95f);         // algo_ippo/ippo.py:16
  EXPECT_FLOAT_EQ(a.gamma(), 0.99f);              // RLlib gamma
  EXPECT_FLOAT_EQ(a.gamma_global(), 1.0f);        // algo_copo/copo.py:115
  EXPECT_FLOAT_EQ(a.value_loss_weight(), 1.0f);   // RLlib vf_loss_coeff
  EXPECT_EQ(a.lcf_epochs(), 5);                   // train_all_copo_dist.py:48
  EXPECT_EQ(a.lcf_minibatch_size(), 512);         // ippo.py:21 via copo.py:467-469
  EXPECT_FLOAT_EQ(a.lcf_learning_rate(), 1e-4f);  // train_all_copo_dist.py:47
  EXPECT_FLOAT_EQ(a.lcf_mu_initial(), 0.0f);      // algo_copo/copo.py:216
  EXPECT_FLOAT_EQ(a.lcf_sigma_initial(), 0.1f);   // train_all_copo_dist.py:45
  EXPECT_FALSE(a.lcf_per_sample());               // algo_copo/grad.py:86, 114
  EXPECT_EQ(a.mfpo_critic(), proto::AlgorithmConfig::MEAN_FIELD_ACTIONS);  // ccppo_mf.py:36-37
  EXPECT_EQ(a.mfpo_radius_m(), 10.0);                // train_all_ccppo_mf.py:38
  EXPECT_TRUE(a.neighbour_ablation_reference());     // maximize_local_reward.py:43-45
  EXPECT_EQ(a.neighbour_ablation_radius_m(), 10.0);  // maximize_local_reward.py:44
  // What the profile sets and nothing else: no scenario, algorithm, seed or budget.
  EXPECT_FALSE(e.has_scenario());
  EXPECT_FALSE(a.has_name());
  EXPECT_FALSE(a.has_seed());
  EXPECT_FALSE(t.has_total_env_steps());
  // Exactly these differ from the defaults.
  auto differ = config::ProfileDifferences("reference");
  ASSERT_TRUE(differ.ok());
  std::vector<std::string> got = differ.value();
  std::sort(got.begin(), got.end());
  EXPECT_EQ(got, (std::vector<std::string>{
                     "algorithm.kl_coeff_initial=0.2", "algorithm.lcf_per_sample=false",
                     "algorithm.neighbour_ablation_radius_m=10",
                     "algorithm.neighbour_ablation_reference=true", "env.neighbour_radius_m=40",
                     "env.neighbours_after_step=true"}))
      << "sorted";
}

TEST(Profiles, PrecedenceProfileThenConfigThenSet) {
  testing::TempDir dir;
  auto radius = [&](TrainOptions o) {
    auto t = ResolveTrial(o);
    EXPECT_TRUE(t.ok()) << t.status().message();
    return t.ok() ? t->env().neighbour_radius_m() : -1.0;
  };
  TrainOptions o = Options("reference", dir.str());
  EXPECT_EQ(radius(o), 40.0);
  const std::string file = (dir.path() / "c.txtpb").string();
  std::ofstream(file) << "env { neighbour_radius_m: 30 }\n";
  o.config = file;
  EXPECT_EQ(radius(o), 30.0);  // --config over the profile
  o.sets = {"env.neighbour_radius_m=25"};
  EXPECT_EQ(radius(o), 25.0);  // --set over both
  o.config.clear();
  EXPECT_EQ(radius(o), 25.0);  // --set over the profile
  // What the profile sets and the rest does not stays the profile's.
  auto t = ResolveTrial(o);
  ASSERT_TRUE(t.ok());
  EXPECT_FLOAT_EQ(t->algorithm().kl_coeff_initial(), 0.2f);
  EXPECT_FALSE(t->algorithm().lcf_per_sample());
}

TEST(Profiles, UnknownNameIsOneLineListingTheValidOnes) {
  auto p = config::ProfilePath("refrence");
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.status().code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(p.status().message(), "unknown settings profile 'refrence' (valid: paper, reference)");
  testing::TempDir dir;
  auto t = ResolveTrial(Options("full", dir.str()));
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.status().message().find("valid: paper, reference"), std::string::npos);
}

}  // namespace
}  // namespace copo
