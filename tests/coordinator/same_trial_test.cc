// Which stored trials a resume or an experiment takes as the one asked for
// (coordinator/trial_runner.h SettingsThatDiffer): the value loss compares as the loss it
// resolves to, so a CoPO trial stored with BY_ALGORITHM is today's default CoPO trial, and
// an IPO trial stored with it (the clamped square) is not; a switch that does not change an
// algorithm's update does not tell its trials apart.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "coordinator/trial_runner.h"

namespace copo::coordinator {
namespace {

proto::TrialConfig Trial(const std::string& algorithm, proto::AlgorithmConfig::ValueLossClip loss) {
  proto::TrialConfig t;
  t.mutable_env()->set_scenario("tollgate");
  t.mutable_algorithm()->set_name(algorithm);
  t.mutable_algorithm()->set_value_loss_clip(loss);
  return t;
}

constexpr auto kBy = proto::AlgorithmConfig::BY_ALGORITHM;
constexpr auto kChange = proto::AlgorithmConfig::CLIPPED_CHANGE;
constexpr auto kClamped = proto::AlgorithmConfig::CLAMPED_SQUARE;

TEST(SameTrial, ValueLossComparesAsTheLossItResolvesTo) {
  const std::vector<std::string> loss = {"algorithm.value_loss_clip"};
  EXPECT_TRUE(SettingsThatDiffer(Trial("copo", kBy), Trial("copo", kChange)).empty());
  EXPECT_TRUE(
      SettingsThatDiffer(Trial("copo_fixed_lcf", kBy), Trial("copo_fixed_lcf", kChange)).empty());
  EXPECT_EQ(SettingsThatDiffer(Trial("copo", kBy), Trial("copo", kClamped)), loss);
  for (const char* name : {"ipo", "mfpo", "cl", "ipo_global"}) {
    EXPECT_EQ(SettingsThatDiffer(Trial(name, kBy), Trial(name, kChange)), loss) << name;
    EXPECT_TRUE(SettingsThatDiffer(Trial(name, kBy), Trial(name, kClamped)).empty()) << name;
  }
  // The default is the clipped change: an unset field is the reference's loss.
  proto::TrialConfig unset = Trial("ipo", kChange);
  unset.mutable_algorithm()->clear_value_loss_clip();
  EXPECT_TRUE(SettingsThatDiffer(unset, Trial("ipo", kChange)).empty());
  EXPECT_EQ(SettingsThatDiffer(unset, Trial("ipo", kBy)), loss);
}

// cut_bootstrap_reference changes only CoPO's and MFPO's updates: an IPO trial stored before
// it existed (false) is today's IPO trial, a CoPO one is not.
TEST(SameTrial, CutBootstrapDiffersOnlyWhereItChangesTheTrial) {
  for (const char* name : {"ipo", "cl", "ipo_global"}) {
    proto::TrialConfig stored = Trial(name, kChange);
    stored.mutable_algorithm()->set_cut_bootstrap_reference(false);
    EXPECT_TRUE(SettingsThatDiffer(stored, Trial(name, kChange)).empty()) << name;
  }
  for (const char* name : {"copo", "copo_fixed_lcf", "mfpo"}) {
    proto::TrialConfig stored = Trial(name, kChange);
    stored.mutable_algorithm()->set_cut_bootstrap_reference(false);
    EXPECT_EQ(SettingsThatDiffer(stored, Trial(name, kChange)),
              (std::vector<std::string>{"algorithm.cut_bootstrap_reference"}))
        << name;
  }
}

TEST(SameTrial, OtherSettingsStillDiffer) {
  proto::TrialConfig a = Trial("copo", kBy), b = Trial("copo", kChange);
  b.mutable_env()->set_neighbour_radius_m(10);
  EXPECT_EQ(SettingsThatDiffer(a, b), (std::vector<std::string>{"env.neighbour_radius_m"}));
  b = Trial("copo", kChange);
  b.set_total_env_steps(2000000);  // a budget may grow on a resume
  b.set_workers(4);
  EXPECT_TRUE(SettingsThatDiffer(a, b).empty());
}

}  // namespace
}  // namespace copo::coordinator
