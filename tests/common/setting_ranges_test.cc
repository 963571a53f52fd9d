// The ranges of the settings come from the schema (proto/options.proto): every number a
// trial can be given has one, a range on anything else is a mistake that names the field,
// and the checks of copo train, the simulator and the learner read the same options.
#include "common/config/setting_ranges.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/descriptor.pb.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "common/config/trial_settings.h"
#include "learner/algorithm.h"
#include "proto/messages.pb.h"
#include "proto/options.pb.h"
#include "sim/env.h"

namespace copo {
namespace {

namespace pb = google::protobuf;

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += x + "\n";
  return s;
}

TEST(SettingRanges, EveryNumberSettingHasASoundRange) {
  const std::vector<std::string> problems =
      config::RangeSchemaProblems(proto::TrialConfig::descriptor());
  EXPECT_TRUE(problems.empty()) << Join(problems);
  // The defaults pass the checks as a whole.
  EXPECT_TRUE(config::ValidateTrial(proto::TrialConfig()).ok());
}

// A schema built here, so that the settings themselves need not be wrong for the test.
const pb::Descriptor* MadeUp(pb::DescriptorPool* pool, bool range_on_text, bool number_range,
                             double min = 1) {
  pb::FileDescriptorProto file;
  file.set_name("made_up.proto");
  file.set_package("made_up");
  file.set_syntax("proto2");
  pb::DescriptorProto* m = file.add_message_type();
  m->set_name("Settings");
  pb::FieldDescriptorProto* name = m->add_field();
  name->set_name("label");
  name->set_number(1);
  name->set_type(pb::FieldDescriptorProto::TYPE_STRING);
  name->set_label(pb::FieldDescriptorProto::LABEL_OPTIONAL);
  if (range_on_text) name->mutable_options()->SetExtension(proto::max, 3);
  pb::FieldDescriptorProto* count = m->add_field();
  count->set_name("count");
  count->set_number(2);
  count->set_type(pb::FieldDescriptorProto::TYPE_INT32);
  count->set_label(pb::FieldDescriptorProto::LABEL_OPTIONAL);
  count->set_default_value("5");
  if (number_range) {
    count->mutable_options()->SetExtension(proto::min, min);
    count->mutable_options()->SetExtension(proto::max, 10);
  }
  const pb::FileDescriptor* built = pool->BuildFile(file);
  return built ? built->message_type(0) : nullptr;
}

TEST(SettingRanges, ARangeOnAFieldThatIsNotANumberNamesTheField) {
  pb::DescriptorPool pool;
  const pb::Descriptor* d = MadeUp(&pool, /*range_on_text=*/true, /*number_range=*/true);
  ASSERT_NE(d, nullptr);
  const std::vector<std::string> problems = config::RangeSchemaProblems(d);
  ASSERT_EQ(problems.size(), 1u) << Join(problems);
  EXPECT_EQ(problems[0], "label: a range option on a field that is not a number (string)");
}

TEST(SettingRanges, ANumberWithoutARangeIsNamed) {
  pb::DescriptorPool pool;
  const pb::Descriptor* d = MadeUp(&pool, /*range_on_text=*/false, /*number_range=*/false);
  ASSERT_NE(d, nullptr);
  const std::vector<std::string> problems = config::RangeSchemaProblems(d);
  ASSERT_EQ(problems.size(), 1u) << Join(problems);
  EXPECT_EQ(problems[0].rfind("count: a number setting without a range", 0), 0u) << problems[0];
}

TEST(SettingRanges, ADefaultOutsideItsRangeIsNamed) {
  pb::DescriptorPool pool;
  const pb::Descriptor* d = MadeUp(&pool, false, true, /*min=*/6);
  ASSERT_NE(d, nullptr);
  const std::vector<std::string> problems = config::RangeSchemaProblems(d);
  ASSERT_EQ(problems.size(), 1u) << Join(problems);
  EXPECT_EQ(problems[0], "count: its default 5 is outside its range 6 .. 10");
}

TEST(SettingRanges, OutOfRangeNamesTheSettingAndItsRange) {
  proto::TrialConfig t;
  t.mutable_env()->set_horizon(0);
  EXPECT_EQ(config::ValidateTrial(t).message(), "env.horizon = 0 is out of range 1 .. 100000");
  t = {};
  t.mutable_algorithm()->set_clip_epsilon(1.0f);
  EXPECT_EQ(config::ValidateTrial(t).message(),
            "algorithm.clip_epsilon = 1 is out of range (0, 1)");
  t = {};
  t.set_total_env_steps(int64_t{10000000000000});
  EXPECT_EQ(config::ValidateTrial(t).message(),
            "total_env_steps = 10000000000000 is out of range 1 .. 1000000000000");
  // The ends that are in the range are accepted.
  t = {};
  t.mutable_env()->set_horizon(100000);
  t.mutable_algorithm()->set_gamma(1.0f);
  t.mutable_algorithm()->set_seed(~uint64_t{0});
  EXPECT_TRUE(config::ValidateTrial(t).ok()) << config::ValidateTrial(t).message();
  // A value no range holds.
  t = {};
  t.mutable_algorithm()->set_gamma(std::numeric_limits<float>::quiet_NaN());
  EXPECT_FALSE(config::ValidateTrial(t).ok());
}

TEST(SettingRanges, TheSimulatorAndTheLearnerCheckTheSameRanges) {
  proto::EnvConfig env;
  env.set_scenario("bottleneck");
  env.set_lidar_beams(721);
  auto made = sim::MultiAgentEnv::Create(env);
  ASSERT_FALSE(made.ok());
  EXPECT_EQ(made.status().message(), "lidar_beams = 721 is out of range 1 .. 720");
  env.set_lidar_beams(720);
  EXPECT_TRUE(sim::MultiAgentEnv::Create(env).ok());

  proto::AlgorithmConfig algo;
  algo.set_lcf_mu_initial(-1.0f);
  auto learner = learner::Algorithm::Create(algo, 10, 0);
  ASSERT_FALSE(learner.ok());
  EXPECT_EQ(learner.status().message(), "algorithm.lcf_mu_initial = -1 is out of range (-1, 1)");
}

TEST(SettingRanges, CopoSettingsPrintsTheRanges) {
  const std::string all = config::DescribeSettings();
  EXPECT_NE(all.find("env.horizon\tint32\t1000\t1 .. 100000\n"), std::string::npos) << all;
  EXPECT_NE(all.find("algorithm.learning_rate\tfloat\t0.0003\t(0, 1]\n"), std::string::npos);
  EXPECT_NE(all.find("env.scenario\tstring\t\"roundabout\"\t\n"), std::string::npos);
}

}  // namespace
}  // namespace copo
