// The learner process's core in-process: the broadcast, stale and foreign fragments, the
// batch boundary, the budget, the checkpoint; and the fragment codec.
#include "learner/server.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include "learner/fragment_codec.h"
#include "learner/synthetic_batch.h"

namespace copo::learner {
namespace {

namespace fs = std::filesystem;

proto::TrialConfig SmallTrial(const std::string& out) {
  proto::TrialConfig t;
  t.mutable_env()->set_scenario("bottleneck");
  t.mutable_env()->set_num_agents(4);
  t.mutable_algorithm()->set_name("ipo");
  t.mutable_algorithm()->set_hidden_units(16);
  t.mutable_algorithm()->set_minibatch_size(32);
  t.set_obs_dim(5);
  t.set_total_env_steps(20);
  t.set_train_batch_env_steps(10);
  t.set_checkpoint_every(1);
  t.set_out_dir(out);
  return t;
}

proto::Envelope Fragments(const proto::TrialConfig& trial, int64_t version, int env_steps,
                          int obs_dim = 5) {
  proto::AlgorithmConfig c = trial.algorithm();
  auto algo = std::move(Algorithm::Create(c, obs_dim).value());
  SyntheticBatchSpec spec;
  spec.fragments = 4;
  spec.length = env_steps;
  proto::Envelope e;
  BatchToProto(MakeSyntheticBatch(*algo, spec, 1), e.mutable_fragments());
  e.mutable_fragments()->set_policy_version(version);
  e.mutable_fragments()->set_env_steps(env_steps);
  e.mutable_fragments()->set_worker_id("test");
  return e;
}

int64_t WaitForWeights(transport::Channel& sub, int64_t at_least) {
  proto::Envelope e;
  for (int i = 0; i < 100; ++i)
    if (sub.Receive(&e, 100) == transport::Received::kMessage && e.has_weights() &&
        e.weights().policy_version() >= at_least)
      return e.weights().policy_version();
  return -1;
}

TEST(FragmentCodec, RoundTripKeepsEveryField) {
  proto::AlgorithmConfig c;
  c.set_name("mfpo");
  c.set_hidden_units(8);
  auto algo = std::move(Algorithm::Create(c, 3, 5).value());
  const TrainBatch b = MakeSyntheticBatch(*algo, SyntheticBatchSpec{}, 3);
  proto::Envelope e;
  BatchToProto(b, e.mutable_fragments());
  proto::Envelope back;
  ASSERT_TRUE(back.ParseFromString(e.SerializeAsString()));
  TrainBatch out;
  AppendProto(back.fragments(), &out);
  EXPECT_TRUE(out.Validate().ok());
  EXPECT_EQ(out.obs, b.obs);
  EXPECT_EQ(out.critic_extra, b.critic_extra);
  EXPECT_EQ(out.behaviour_dist, b.behaviour_dist);
  EXPECT_EQ(out.terminated, b.terminated);
  EXPECT_EQ(out.fragment_begin, b.fragment_begin);
  EXPECT_EQ(out.bootstrap_extra, b.bootstrap_extra);
  // Appending a second message continues the fragment offsets.
  AppendProto(back.fragments(), &out);
  EXPECT_TRUE(out.Validate().ok());
  EXPECT_EQ(out.num_fragments(), 2 * b.num_fragments());
}

TEST(LearnerServer, KeepsTheCurrentVersionCountsStaleAndRefusesForeignShapes) {
  const fs::path out = fs::temp_directory_path() / "copo_server_test";
  fs::remove_all(out);
  const proto::TrialConfig trial = SmallTrial(out.string());
  transport::Context ctx;
  auto server = LearnerServer::Create(trial, ctx, {});
  ASSERT_TRUE(server.ok()) << server.status().message();
  auto push = transport::Channel::Connect(ctx, transport::SocketKind::kPush,
                                          server.value()->fragments_endpoint(), {});
  auto sub = transport::Channel::Connect(ctx, transport::SocketKind::kSub,
                                         server.value()->weights_endpoint(), {});
  ASSERT_TRUE(push.ok() && sub.ok());
  Status run_status;
  std::thread run([&] { run_status = server.value()->Run(); });

  ASSERT_EQ(WaitForWeights(*sub.value(), 0), 0);
  ASSERT_TRUE(push.value()->Send(Fragments(trial, 3, 10)).ok());     // a version never sent
  ASSERT_TRUE(push.value()->Send(Fragments(trial, 0, 10, 7)).ok());  // observation size 7
  ASSERT_TRUE(push.value()->Send(Fragments(trial, 0, 6)).ok());
  ASSERT_TRUE(push.value()->Send(Fragments(trial, 0, 6)).ok());  // 12 >= 10: update
  ASSERT_EQ(WaitForWeights(*sub.value(), 1), 1);
  ASSERT_TRUE(push.value()->Send(Fragments(trial, 0, 10)).ok());  // now stale
  ASSERT_TRUE(push.value()->Send(Fragments(trial, 1, 10)).ok());  // the budget is spent
  run.join();
  ASSERT_TRUE(run_status.ok()) << run_status.message();
  EXPECT_EQ(server.value()->iteration(), 2);
  EXPECT_EQ(server.value()->env_steps(), 22);
  EXPECT_EQ(server.value()->stale_fragments(), 2);
  EXPECT_EQ(server.value()->refused_fragments(), 1);
  auto ckpt = ReadLatestCheckpoint(out.string());
  ASSERT_TRUE(ckpt.ok()) << ckpt.status().message();
  EXPECT_EQ(ckpt->iteration(), 2);
  EXPECT_EQ(ckpt->policy_version(), 2);
  fs::remove_all(out);
}

TEST(Checkpoints, MissingOrCorruptFilesAreNamed) {
  const fs::path out = fs::temp_directory_path() / "copo_ckpt_test";
  fs::remove_all(out);
  auto missing = ReadLatestCheckpoint(out.string());
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("latest"), std::string::npos);
  fs::create_directories(out / "checkpoints");
  std::ofstream(out / "checkpoints" / "latest") << "checkpoint_000001.pb\n";
  std::ofstream(out / "checkpoints" / "checkpoint_000001.pb") << "not a checkpoint";
  auto corrupt = ReadLatestCheckpoint(out.string());
  ASSERT_FALSE(corrupt.ok());
  EXPECT_NE(corrupt.status().message().find("checkpoint_000001.pb is corrupt"), std::string::npos)
      << corrupt.status().message();
  fs::remove_all(out);
}

}  // namespace
}  // namespace copo::learner
