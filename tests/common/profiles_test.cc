// Settings profiles (common/config/profiles.h, docs/spec.md 2.5): both files parse and resolve
// to valid trials, "reference" is exactly the defaults and every one of its values is the CoPO
// scripts' number, "paper" sets the same settings and differs only where the paper's text
// does, the precedence profile < --config < flags < --set, unknown names refused; a stored
// trial that predates a setting is read with the value it ran with.
#include "common/config/profiles.h"

#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "common/config/trial_file.h"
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
  o.shorthands = {{"--env", "intersection"}, {"--algo", algo}};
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

TEST(Profiles, ReferenceIsExactlyTheDefaults) {
  testing::TempDir dir;
  auto with = ResolveTrial(Options("reference", dir.str()));
  auto without = ResolveTrial(Options("", dir.str()));
  ASSERT_TRUE(with.ok() && without.ok());
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(with.value(), without.value()))
      << with->DebugString();
  auto differ = config::ProfileDifferences("reference");
  ASSERT_TRUE(differ.ok());
  EXPECT_TRUE(differ->empty()) << differ->front();
}

// The paper's text (section 4 and the appendix) where the scripts differ from it.
TEST(Profiles, PaperSetsWhatReferenceSetsAndDiffersWhereThePaperDoes) {
  proto::TrialConfig paper, reference;
  ASSERT_TRUE(config::MergeProfile("paper", &paper).ok());
  ASSERT_TRUE(config::MergeProfile("reference", &reference).ok());
  // The same fields set, so that neither profile moves when a default does.
  std::vector<const google::protobuf::FieldDescriptor*> set_p, set_r;
  for (const google::protobuf::Message* m : {&paper.algorithm(), &reference.algorithm()}) {
    auto* out = m == &paper.algorithm() ? &set_p : &set_r;
    m->GetReflection()->ListFields(*m, out);
  }
  EXPECT_EQ(set_p, set_r);
  auto differ = config::ProfileDifferences("paper");
  ASSERT_TRUE(differ.ok());
  std::vector<std::string> got = differ.value();
  std::sort(got.begin(), got.end());
  EXPECT_EQ(got, (std::vector<std::string>{
                     "algorithm.kl_coeff_initial=1", "algorithm.lcf_per_sample=true",
                     "algorithm.lcf_sigma_scaled=true", "algorithm.neighbour_ablation_radius_m=0",
                     "algorithm.neighbour_ablation_reference=false", "env.neighbour_radius_m=10",
                     "env.neighbours_after_step=false", "train_batch_env_steps=1024"}))
      << "sorted";
}

// The CoPO repository at 86975e9 (copo_code/copo/) and RLlib's PPO defaults.
TEST(Profiles, ReferenceHoldsTheCoPOScriptsValues) {
  proto::TrialConfig t;
  ASSERT_TRUE(config::MergeProfile("reference", &t).ok());
  const proto::AlgorithmConfig& a = t.algorithm();
  const proto::EnvConfig& e = t.env();
  EXPECT_EQ(t.train_batch_env_steps(), 1600);  // algo_ippo/ippo.py:12,15: 2 rounds of 4 x 200
  EXPECT_EQ(t.fragment_env_steps(), 200);      // algo_ippo/ippo.py:10
  EXPECT_EQ(e.neighbour_radius_m(), 40.0);     // train_all_copo_dist.py:36
  EXPECT_TRUE(e.neighbours_after_step());      // ccenv.py:19-32
  EXPECT_EQ(e.horizon(), 1000);                // multi_agent_metadrive.py:31
  EXPECT_EQ(e.dead_vehicle_time_s(), 2.5);     // multi_agent_metadrive.py:22, 25 steps
  EXPECT_EQ(e.num_agents(), 0);                // MetaDrive's per-scenario default
  EXPECT_EQ(a.hidden_units(), 256);            // RLlib fcnet_hiddens [256, 256]
  EXPECT_EQ(a.hidden_layers(), 2);
  EXPECT_EQ(a.sgd_epochs(), 5);               // algo_ippo/ippo.py:13
  EXPECT_EQ(a.minibatch_size(), 512);         // algo_ippo/ippo.py:11
  EXPECT_FLOAT_EQ(a.learning_rate(), 3e-4f);  // algo_ippo/ippo.py:14
  EXPECT_FLOAT_EQ(a.clip_epsilon(), 0.3f);    // RLlib clip_param
  EXPECT_FLOAT_EQ(a.value_clip(), 10.0f);     // RLlib vf_clip_param
  // RLlib 1.2's PPO loss (the ray the TF code pins), copo.py:312-320 for CoPO
  EXPECT_EQ(a.value_loss_clip(), proto::AlgorithmConfig::CLIPPED_CHANGE);
  EXPECT_FLOAT_EQ(a.kl_coeff_initial(), 0.2f);    // RLlib kl_coeff
  EXPECT_FLOAT_EQ(a.kl_target(), 0.01f);          // RLlib kl_target
  EXPECT_FLOAT_EQ(a.gae_lambda(), 0.95f);         // algo_ippo/ippo.py:16
  EXPECT_FLOAT_EQ(a.gamma(), 0.99f);              // RLlib gamma
  EXPECT_FALSE(a.bootstrap_at_horizon());         // RLlib 1.2: MetaDrive's done ends it
  EXPECT_TRUE(a.cut_bootstrap_reference());       // copo.py:179-183, ccppo.py:296-301
  EXPECT_FLOAT_EQ(a.gamma_global(), 1.0f);        // algo_copo/copo.py:115
  EXPECT_FLOAT_EQ(a.value_loss_weight(), 1.0f);   // RLlib vf_loss_coeff
  EXPECT_EQ(a.lcf_epochs(), 5);                   // train_all_copo_dist.py:48
  EXPECT_EQ(a.lcf_minibatch_size(), 512);         // ippo.py:21 via copo.py:467-469
  EXPECT_FLOAT_EQ(a.lcf_learning_rate(), 1e-4f);  // train_all_copo_dist.py:47
  EXPECT_FLOAT_EQ(a.lcf_mu_initial(), 0.0f);      // algo_copo/copo.py:216
  EXPECT_FLOAT_EQ(a.lcf_sigma_initial(), 0.1f);   // train_all_copo_dist.py:45
  EXPECT_FALSE(a.lcf_per_sample());               // algo_copo/grad.py:86, 114
  EXPECT_FALSE(a.lcf_sigma_scaled());             // algo_copo/grad.py:67-69
  EXPECT_EQ(a.mfpo_critic(), proto::AlgorithmConfig::MEAN_FIELD_ACTIONS);  // ccppo_mf.py:36-37
  EXPECT_EQ(a.mfpo_radius_m(), 10.0);                // train_all_ccppo_mf.py:38
  EXPECT_TRUE(a.neighbour_ablation_reference());     // maximize_local_reward.py:43-45
  EXPECT_EQ(a.neighbour_ablation_radius_m(), 10.0);  // maximize_local_reward.py:44
  // What the profile sets and nothing else: no scenario, algorithm, seed or budget.
  EXPECT_FALSE(e.has_scenario());
  EXPECT_FALSE(a.has_name());
  EXPECT_FALSE(a.has_seed());
  EXPECT_FALSE(t.has_total_env_steps());
}

TEST(Profiles, PrecedenceProfileThenConfigThenSet) {
  testing::TempDir dir;
  auto radius = [&](TrainOptions o) {
    auto t = ResolveTrial(o);
    EXPECT_TRUE(t.ok()) << t.status().message();
    return t.ok() ? t->env().neighbour_radius_m() : -1.0;
  };
  TrainOptions o = Options("paper", dir.str());
  EXPECT_EQ(radius(o), 10.0);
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
  EXPECT_FLOAT_EQ(t->algorithm().kl_coeff_initial(), 1.0f);
  EXPECT_TRUE(t->algorithm().lcf_per_sample());
  EXPECT_TRUE(t->algorithm().lcf_sigma_scaled());
}

// A params.txtpb written before algorithm.lcf_sigma_scaled existed ran with the scaled form:
// read as a stored trial it keeps it (and hashes as before); read as a new config it takes
// today's default.
TEST(Profiles, AStoredTrialThatPredatesASettingKeepsTheValueItRanWith) {
  testing::TempDir dir;
  auto trial = ResolveTrial(Options("", dir.str()));
  ASSERT_TRUE(trial.ok());
  trial->mutable_algorithm()->clear_lcf_sigma_scaled();
  const std::string file = (dir.path() / "params.txtpb").string();
  ASSERT_TRUE(config::WriteTrialFile(file, trial.value()).ok());
  auto stored = config::ReadStoredTrial(file);
  ASSERT_TRUE(stored.ok());
  EXPECT_TRUE(stored->algorithm().has_lcf_sigma_scaled());
  EXPECT_TRUE(stored->algorithm().lcf_sigma_scaled());
  auto fresh = config::ReadTrialFile(file);
  ASSERT_TRUE(fresh.ok());
  EXPECT_FALSE(fresh->algorithm().lcf_sigma_scaled());
  // Filled, then cleared again for hashing: the message of before.
  proto::TrialConfig cleared = stored.value();
  config::ClearStoredDefaults(&cleared);
  EXPECT_FALSE(cleared.algorithm().has_lcf_sigma_scaled());
  // A value other than the stored default is kept.
  cleared.mutable_algorithm()->set_lcf_sigma_scaled(false);
  config::ClearStoredDefaults(&cleared);
  EXPECT_TRUE(cleared.algorithm().has_lcf_sigma_scaled());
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
