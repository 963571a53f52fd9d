// The learner process's core in-process: each fragment judged on its own, the canonical
// batch, stale and foreign fragments, rollback on a worker's Hello, stop, the budget, the
// checkpoint at iteration 0; the batch plan; and the fragment codec over every field.
#include "learner/server.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <thread>

#include "learner/batch_assembler.h"
#include "learner/fragment_codec.h"
#include "learner/replay.h"
#include "learner/synthetic_batch.h"

namespace copo::learner {
namespace {

namespace fs = std::filesystem;

// Two streams of 10 steps, one span each: a batch is 20 env steps.
proto::TrialConfig SmallTrial(const std::string& out) {
  proto::TrialConfig t;
  t.mutable_env()->set_scenario("bottleneck");
  t.mutable_env()->set_num_agents(4);
  t.mutable_algorithm()->set_name("ipo");
  t.mutable_algorithm()->set_hidden_units(16);
  t.mutable_algorithm()->set_minibatch_size(32);
  t.mutable_algorithm()->set_threads(1);
  t.set_obs_dim(5);
  t.set_total_env_steps(40);
  t.set_train_batch_env_steps(20);
  t.set_rollout_streams(2);
  t.set_fragment_env_steps(10);
  t.set_checkpoint_every(1);
  t.set_out_dir(out);
  return t;
}

struct Tag {
  int64_t version = 0;
  uint64_t generation = 0;
  int stream = 0, seq = 0, env_steps = 10;
};

proto::Envelope Fragments(const proto::TrialConfig& trial, const Tag& tag, int obs_dim = 5,
                          uint64_t data_seed = 1) {
  auto algo = std::move(Algorithm::Create(trial.algorithm(), obs_dim).value());
  SyntheticBatchSpec spec;
  spec.fragments = 3;
  spec.length = 10;  // steps 0 .. 9 of the span
  proto::Envelope e;
  BatchToProto(MakeSyntheticBatch(*algo, spec, data_seed + 7 * tag.stream), e.mutable_fragments());
  auto* f = e.mutable_fragments();
  f->set_policy_version(tag.version);
  f->set_generation(tag.generation);
  f->set_stream(tag.stream);
  f->set_seq(tag.seq);
  f->set_env_steps(tag.env_steps);
  f->set_worker_id("test");
  return e;
}

// The next weights of at least version `at_least` (none: version -1).
proto::Weights WaitForWeights(transport::Channel& sub, int64_t at_least) {
  proto::Envelope e;
  for (int i = 0; i < 100; ++i)
    if (sub.Receive(&e, 100) == transport::Received::kMessage && e.has_weights() &&
        e.weights().policy_version() >= at_least)
      return e.weights();
  proto::Weights none;
  none.set_policy_version(-1);
  return none;
}

// A learner on a thread with a pushing and a subscribing test client.
struct Harness {
  explicit Harness(const proto::TrialConfig& t, bool resume = false, std::string record = "")
      : trial(t) {
    ServerOptions opt;
    opt.resume = resume;
    opt.record_path = std::move(record);
    auto s = LearnerServer::Create(trial, ctx, opt);
    EXPECT_TRUE(s.ok()) << s.status().message();
    server = std::move(s.value());
    push = std::move(transport::Channel::Connect(ctx, transport::SocketKind::kPush,
                                                 server->fragments_endpoint(), {})
                         .value());
    sub = std::move(transport::Channel::Connect(ctx, transport::SocketKind::kSub,
                                                server->weights_endpoint(), {})
                        .value());
    run = std::thread([this] { status = server->Run(); });
  }
  ~Harness() {
    server->Stop();
    if (run.joinable()) run.join();
  }
  void Send(const proto::Envelope& e) { ASSERT_TRUE(push->Send(e).ok()); }
  Status Join() {
    run.join();
    return status;
  }

  proto::TrialConfig trial;
  transport::Context ctx;
  std::unique_ptr<LearnerServer> server;
  std::unique_ptr<transport::Channel> push, sub;
  std::thread run;
  Status status;
};

std::vector<std::string> Lines(const fs::path& path) {
  std::ifstream f(path);
  std::vector<std::string> out;
  for (std::string l; std::getline(f, l);) out.push_back(l);
  return out;
}

TEST(BatchPlan, SplitsTheBatchOverStreamsAndSpans) {
  proto::TrialConfig t;
  t.set_train_batch_env_steps(1024);
  t.set_rollout_streams(3);
  t.set_fragment_env_steps(200);
  const BatchPlan plan(t);
  EXPECT_EQ(plan.StreamSteps(0), 342);  // 1024 = 342 + 341 + 341
  EXPECT_EQ(plan.StreamSteps(1), 341);
  EXPECT_EQ(plan.StreamSteps(2), 341);
  EXPECT_EQ(plan.Spans(0), 2);
  EXPECT_EQ(plan.SpanSteps(0, 0), 200);
  EXPECT_EQ(plan.SpanSteps(0, 1), 142);
  EXPECT_EQ(plan.SpanSteps(2, 1), 141);
  EXPECT_EQ(plan.StreamsOf(0, 2), (std::vector<int>{0, 2}));
  EXPECT_EQ(plan.StreamsOf(1, 2), (std::vector<int>{1}));
  EXPECT_TRUE(plan.StreamsOf(3, 4).empty());  // more workers than streams: idle
  // A stream's seeds depend on the trial seed, the stream and the version, nothing else.
  EXPECT_EQ(StreamSeed(5, 1, 9, 0), StreamSeed(5, 1, 9, 0));
  EXPECT_NE(StreamSeed(5, 1, 9, 0), StreamSeed(5, 2, 9, 0));
  EXPECT_NE(StreamSeed(5, 1, 9, 0), StreamSeed(5, 1, 10, 0));
  EXPECT_NE(StreamSeed(5, 1, 9, 0), StreamSeed(6, 1, 9, 0));
  EXPECT_NE(StreamSeed(5, 1, 9, 0), StreamSeed(5, 1, 9, 1));
}

// Every field gets values no other field has, so a codec that drops, swaps or shifts any
// of them (the two shared rewards, say) fails.
TEST(FragmentCodec, RoundTripKeepsEveryFieldApart) {
  TrainBatch b;
  b.obs_dim = 3;
  b.extra_dim = 2;
  const int rows = 5, frags = 2;
  b.fragment_begin = {0, 2, rows};
  int field = 0;
  auto fill = [&field](auto& v, int n) {
    ++field;
    v.resize(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i)
      v[i] = static_cast<std::decay_t<decltype(v[0])>>(field * 1000 + i % 200);
  };
#define COPO_FILL_ROW(name, width) fill(b.name, rows* b.Width(TrainBatch::Width::width));
#define COPO_FILL_FRAGMENT(name, width) fill(b.name, frags* b.Width(TrainBatch::Width::width));
  COPO_TRANSITION_FIELDS(COPO_FILL_ROW)
  COPO_FRAGMENT_FIELDS(COPO_FILL_FRAGMENT)
  // uint8 fields wrap: keep them distinct but small.
  for (auto& t : b.terminated) t = 1;
  for (auto& t : b.truncated) t = 0;
  ASSERT_TRUE(b.Validate().ok()) << b.Validate().message();
  proto::Envelope e;
  BatchToProto(b, e.mutable_fragments());
  proto::Envelope back;
  ASSERT_TRUE(back.ParseFromString(e.SerializeAsString()));
  TrainBatch out;
  AppendProto(back.fragments(), &out);
  ASSERT_TRUE(out.Validate().ok()) << out.Validate().message();
#define COPO_EXPECT_SAME(name, width) EXPECT_EQ(out.name, b.name) << #name;
  COPO_TRANSITION_FIELDS(COPO_EXPECT_SAME)
  COPO_FRAGMENT_FIELDS(COPO_EXPECT_SAME)
  EXPECT_EQ(out.fragment_begin, b.fragment_begin);
  EXPECT_NE(out.reward_neighbour, out.reward_global);
  // Appending a second message continues the fragment offsets.
  AppendProto(back.fragments(), &out);
  EXPECT_TRUE(out.Validate().ok());
  EXPECT_EQ(out.num_fragments(), 2 * b.num_fragments());
}

TEST(TrainBatch, ValidateSpanRefusesWhatTheStepsDoNotShow) {
  auto algo = std::move(Algorithm::Create(SmallTrial("").algorithm(), 5).value());
  SyntheticBatchSpec spec;
  spec.fragments = 2;
  spec.length = 10;
  TrainBatch b = MakeSyntheticBatch(*algo, spec, 1);
  EXPECT_TRUE(b.ValidateSpan(10).ok());
  EXPECT_FALSE(b.ValidateSpan(11).ok());  // step 10 acted on by nobody
  EXPECT_FALSE(b.ValidateSpan(9).ok());   // step 9 is beyond the span
  b.step[3] = 5;                          // a fragment that jumps
  EXPECT_FALSE(b.ValidateSpan(10).ok());
  TrainBatch no_bounds = MakeSyntheticBatch(*algo, spec, 1);
  no_bounds.fragment_begin = {0};
  EXPECT_FALSE(no_bounds.Validate().ok());
}

TEST(LearnerServer, JudgesEachFragmentAndKeepsTheRestOfTheBatch) {
  const fs::path out = fs::temp_directory_path() / "copo_server_test";
  fs::remove_all(out);
  Harness h(SmallTrial(out.string()));
  const proto::Weights w0 = WaitForWeights(*h.sub, 0);
  ASSERT_EQ(w0.policy_version(), 0);
  EXPECT_TRUE(w0.window_start());
  const uint64_t g = w0.generation();
  h.Send(Fragments(h.trial, {3, g, 0, 0, 10}));          // a version never sent: stale
  h.Send(Fragments(h.trial, {0, g + 1, 0, 0, 10}));      // another generation: stale
  h.Send(Fragments(h.trial, {0, g, 0, 0, 10}, 7));       // observation size 7: foreign
  h.Send(Fragments(h.trial, {0, g, 5, 0, 10}));          // no stream 5: dropped
  h.Send(Fragments(h.trial, {0, g, 0, 0, 2147483647}));  // claims 2^31 - 1 steps: dropped
  h.Send(Fragments(h.trial, {0, g, 0, 0, -4}));          // negative: dropped
  proto::Envelope nan = Fragments(h.trial, {0, g, 1, 0, 10});
  nan.mutable_fragments()->set_reward(3, std::nanf(""));
  proto::Envelope lies = Fragments(h.trial, {0, g, 1, 0, 10});
  lies.mutable_fragments()->mutable_agents_ended()->set_agents(2);
  lies.mutable_fragments()->mutable_agents_ended()->set_successes(5);  // 5 of 2 succeeded
  h.Send(lies);                                  // impossible counts: dropped, stream 1 spent
  h.Send(nan);                                   // its place is taken: dropped
  h.Send(Fragments(h.trial, {0, g, 1, 0, 10}));  // and again
  h.Send(Fragments(h.trial, {0, g, 0, 0, 10}));  // the batch is whole: update
  const proto::Weights w1 = WaitForWeights(*h.sub, 1);
  ASSERT_EQ(w1.policy_version(), 1);
  EXPECT_TRUE(w1.window_start());  // a checkpoint after every iteration
  h.Send(Fragments(h.trial, {1, g, 1, 0, 10}));
  h.Send(Fragments(h.trial, {1, g, 0, 0, 10}));  // the budget (40 steps) is spent
  ASSERT_TRUE(h.Join().ok()) << h.status.message();
  EXPECT_EQ(h.server->iteration(), 2);
  EXPECT_EQ(h.server->env_steps(), 40);  // what the plan says, not what messages claim
  EXPECT_EQ(h.server->stale_fragments(), 2);
  EXPECT_EQ(h.server->refused_fragments(), 7);
  auto ckpt = ReadLatestCheckpoint(out.string());
  ASSERT_TRUE(ckpt.ok()) << ckpt.status().message();
  EXPECT_EQ(ckpt->iteration(), 2);
  EXPECT_EQ(ckpt->policy_version(), 2);
  const auto rows = Lines(out / "progress.csv");
  ASSERT_EQ(rows.size(), 3u);  // header, iterations 1 and 2
  EXPECT_EQ(rows[1].substr(0, 5), "1,20,");
  fs::remove_all(out);
}

// The batch is put together by (stream, seq), not by arrival: the same fragments in
// another order give the same weights.
TEST(LearnerServer, TheBatchDoesNotDependOnArrivalOrder) {
  uint64_t hash[2];
  for (int order = 0; order < 2; ++order) {
    const fs::path out = fs::temp_directory_path() / ("copo_order_test" + std::to_string(order));
    fs::remove_all(out);
    proto::TrialConfig t = SmallTrial(out.string());
    t.set_total_env_steps(20);
    Harness h(t);
    const uint64_t g = WaitForWeights(*h.sub, 0).generation();
    h.Send(Fragments(t, {0, g, order, 0, 10}));
    h.Send(Fragments(t, {0, g, 1 - order, 0, 10}));
    ASSERT_TRUE(h.Join().ok());
    hash[order] = PolicyHash(h.server->algorithm());
    fs::remove_all(out);
  }
  EXPECT_EQ(hash[0], hash[1]);
}

TEST(LearnerServer, AHelloMidWindowGoesBackToTheCheckpoint) {
  const fs::path out = fs::temp_directory_path() / "copo_rollback_test";
  fs::remove_all(out);
  proto::TrialConfig t = SmallTrial(out.string());
  t.set_checkpoint_every(2);
  t.set_total_env_steps(60);
  Harness h(t);
  const uint64_t g = WaitForWeights(*h.sub, 0).generation();
  h.Send(Fragments(t, {0, g, 0, 0, 10}));
  h.Send(Fragments(t, {0, g, 1, 0, 10}));
  const proto::Weights w1 = WaitForWeights(*h.sub, 1);
  ASSERT_EQ(w1.policy_version(), 1);
  EXPECT_FALSE(w1.window_start());  // the checkpoints are at 0, 2, ...
  proto::Envelope hello;
  hello.mutable_hello()->set_id("worker-9");
  hello.mutable_hello()->set_role("worker");
  hello.mutable_hello()->set_obs_dim(5);
  hello.mutable_hello()->set_scenario("bottleneck");
  proto::Envelope stranger = hello;
  stranger.mutable_hello()->set_obs_dim(7);  // another trial's worker: ignored
  h.Send(stranger);
  h.Send(hello);
  proto::Weights back = WaitForWeights(*h.sub, 0);
  for (int i = 0; i < 20 && back.generation() == g; ++i) back = WaitForWeights(*h.sub, 0);
  EXPECT_EQ(back.policy_version(), 0);
  EXPECT_TRUE(back.window_start());
  EXPECT_NE(back.generation(), g);
  EXPECT_EQ(h.server->rollbacks(), 1);
  EXPECT_EQ(Lines(out / "progress.csv").size(), 1u);  // iteration 1's row is gone
  // Fragments of the old generation are stale now; the new one trains.
  h.Send(Fragments(t, {1, g, 0, 0, 10}));
  const uint64_t g2 = back.generation();
  for (int v = 0; v < 3; ++v) {
    h.Send(Fragments(t, {v, g2, 0, 0, 10}));
    h.Send(Fragments(t, {v, g2, 1, 0, 10}));
    ASSERT_EQ(WaitForWeights(*h.sub, v + 1).policy_version(), v + 1);
  }
  ASSERT_TRUE(h.Join().ok());
  const auto rows = Lines(out / "progress.csv");
  ASSERT_EQ(rows.size(), 4u);
  for (int i = 1; i <= 3; ++i) EXPECT_EQ(rows[i].substr(0, 2), std::to_string(i) + ",");
  EXPECT_EQ(h.server->stale_fragments(), 1);
  fs::remove_all(out);
}

TEST(LearnerServer, AStopBeforeTheBudgetIsAnInterruptionAndResumesFromTheCheckpoint) {
  const fs::path out = fs::temp_directory_path() / "copo_stop_test";
  fs::remove_all(out);
  proto::TrialConfig t = SmallTrial(out.string());
  t.set_checkpoint_every(2);
  t.set_total_env_steps(100);
  {
    Harness h(t);
    const uint64_t g = WaitForWeights(*h.sub, 0).generation();
    for (int v = 0; v < 3; ++v) {
      h.Send(Fragments(t, {v, g, 0, 0, 10}));
      h.Send(Fragments(t, {v, g, 1, 0, 10}));
      ASSERT_EQ(WaitForWeights(*h.sub, v + 1).policy_version(), v + 1);
    }
    h.server->Stop();
    const Status s = h.Join();
    EXPECT_EQ(s.code(), Status::Code::kInterrupted) << s.message();
    EXPECT_NE(s.message().find("checkpoint of iteration 2"), std::string::npos) << s.message();
  }
  EXPECT_EQ(Lines(out / "progress.csv").size(), 4u);  // rows 1..3 as written
  {
    Harness h(t, /*resume=*/true);
    const proto::Weights w = WaitForWeights(*h.sub, 0);
    EXPECT_EQ(w.policy_version(), 2);
    EXPECT_TRUE(w.window_start());
    EXPECT_EQ(Lines(out / "progress.csv").size(), 3u);  // cut back to iteration 2
  }
  // A fresh learner on a folder with results is refused.
  transport::Context ctx;
  auto again = LearnerServer::Create(t, ctx, {});
  ASSERT_FALSE(again.ok());
  EXPECT_NE(again.status().message().find("already has results"), std::string::npos);
  fs::remove_all(out);
}

// The record holds what the assembler judged, and replay judges it through the same
// assembler: the bad fragments are dropped there too, and the policy comes out the same.
TEST(LearnerServer, ReplayOfARecordWithBadFragmentsDoesWhatTheLearnerDid) {
  const fs::path out = fs::temp_directory_path() / "copo_record_test";
  fs::remove_all(out);
  proto::TrialConfig t = SmallTrial(out.string());
  t.set_total_env_steps(60);
  const std::string record = (out / "stream").string();
  fs::create_directories(out);
  uint64_t live = 0;
  {
    Harness h(t, false, record);
    const uint64_t g = WaitForWeights(*h.sub, 0).generation();
    for (int v = 0; v < 3; ++v) {
      proto::Envelope nan = Fragments(t, {v, g, 1, 0, 10}, 5, 10 + v);
      nan.mutable_fragments()->set_obs(2, std::nanf(""));
      if (v == 1) h.Send(nan);                // stream 1 of version 1 is lost
      h.Send(Fragments(t, {v, g, 0, 0, 9}));  // a bad header
      h.Send(Fragments(t, {v, g, 0, 0, 10}, 5, 10 + v));
      h.Send(Fragments(t, {v, g, 1, 0, 10}, 5, 20 + v));
      ASSERT_EQ(WaitForWeights(*h.sub, v + 1).policy_version(), v + 1);
    }
    ASSERT_TRUE(h.Join().ok());
    live = PolicyHash(h.server->algorithm());
    EXPECT_EQ(h.server->refused_fragments(), 4);
    EXPECT_EQ(h.server->stale_fragments(), 1);  // version 1's honest stream 1, too late
  }
  auto replay = Replay(t, record);
  ASSERT_TRUE(replay.ok()) << replay.status().message();
  EXPECT_EQ(replay->iterations, 3);
  EXPECT_EQ(replay->dropped, 4);  // the three bad headers and the NaN; the stale one is not kept
  EXPECT_EQ(replay->policy_hash, live);
  fs::remove_all(out);
}

// Every number a fragment carries is bounded (learner/batch_assembler.cc): one that is finite
// but out of the simulator's range is dropped like a NaN, and the genuine span that comes
// after it is then a duplicate: never trained on either way.
TEST(BatchAssembler, NumbersOutsideTheSimulatorsRangesAreDropped) {
  const proto::TrialConfig t = SmallTrial("");
  const Tag tag{0, 0, 0, 0, 10};
  using Edit = std::function<void(proto::FragmentBatch*)>;
  const std::vector<std::pair<std::string, Edit>> edits = {
      {"reward 3e38", [](proto::FragmentBatch* f) { f->set_reward(2, 3e38f); }},
      {"neighbourhood reward -1e9",
       [](proto::FragmentBatch* f) { f->set_reward_neighbour(0, -1e9f); }},
      {"global reward 101", [](proto::FragmentBatch* f) { f->set_reward_global(4, 101.f); }},
      {"observation 1.5", [](proto::FragmentBatch* f) { f->set_obs(7, 1.5f); }},
      {"observation -0.01", [](proto::FragmentBatch* f) { f->set_obs(0, -0.01f); }},
      {"bootstrap observation 2", [](proto::FragmentBatch* f) { f->set_bootstrap_obs(1, 2.f); }},
      {"LCF 1.5", [](proto::FragmentBatch* f) { f->set_lcf(3, 1.5f); }},
      {"action 1e21", [](proto::FragmentBatch* f) { f->set_actions(1, 1e21f); }},
      {"a mean of 2e6", [](proto::FragmentBatch* f) { f->set_behaviour_dist(0, 2e6f); }},
      {"log-std 50", [](proto::FragmentBatch* f) { f->set_behaviour_dist(2, 50.f); }},
      {"a log-probability that is not its action's",
       [](proto::FragmentBatch* f) { f->set_behaviour_logp(5, f->behaviour_logp(5) + 30); }},
      {"ended and cut short", [](proto::FragmentBatch* f) {
         f->set_terminated(9, true);
         f->set_truncated(9, true);
       }}};
  for (const auto& [what, edit] : edits) {
    BatchAssembler a(t);
    a.Begin(0, 0);
    proto::Envelope e = Fragments(t, tag);
    edit(e.mutable_fragments());
    std::string why;
    EXPECT_EQ(a.Offer(e.fragments(), &why), BatchAssembler::Verdict::kBadData) << what;
    EXPECT_FALSE(why.empty()) << what;
    EXPECT_EQ(a.Offer(Fragments(t, tag).fragments(), &why), BatchAssembler::Verdict::kDuplicate)
        << what;
  }
  // The same fragments unedited are accepted: the bounds hold for what a worker sends.
  BatchAssembler a(t);
  a.Begin(0, 0);
  std::string why;
  EXPECT_EQ(a.Offer(Fragments(t, tag).fragments(), &why), BatchAssembler::Verdict::kAccepted)
      << why;
  // A saturated policy's drift is a trial, not bad data: means and actions moved by 1500
  // together (the log-probability unchanged), as a reference IPO trial sampled in the
  // Tollgate, are accepted; so is a log-std of 12 (its later standard deviations).
  {
    BatchAssembler drift(t);
    drift.Begin(0, 0);
    proto::Envelope e = Fragments(t, tag);
    proto::FragmentBatch* f = e.mutable_fragments();
    for (int i = 0; i < f->actions_size() / 2; ++i) {
      f->set_actions(2 * i, f->actions(2 * i) - 1500.f);
      f->set_behaviour_dist(4 * i, f->behaviour_dist(4 * i) - 1500.f);
    }
    // Dimension 1 with log-std 12: its action drawn from that Gaussian, its log-probability
    // recomputed.
    for (int i = 0; i < f->actions_size() / 2; ++i) {
      const double mean = f->behaviour_dist(4 * i + 1), log_std0 = f->behaviour_dist(4 * i + 3);
      const double z = (f->actions(2 * i + 1) - mean) / std::exp(log_std0);
      f->set_behaviour_dist(4 * i + 3, 12.f);
      f->set_actions(2 * i + 1, static_cast<float>(mean + z * std::exp(12.0)));
      const double a = f->actions(2 * i + 1), z12 = (a - mean) / std::exp(12.0);
      f->set_behaviour_logp(i, static_cast<float>(f->behaviour_logp(i) + 0.5 * z * z -
                                                  0.5 * z12 * z12 + log_std0 - 12.0));
    }
    EXPECT_EQ(drift.Offer(e.fragments(), &why), BatchAssembler::Verdict::kAccepted) << why;
  }
  // The socket refuses frames beyond the largest message a worker of the trial can send.
  EXPECT_GT(MaxFragmentMessageBytes(t), Fragments(t, tag).ByteSizeLong());
  EXPECT_LT(MaxFragmentMessageBytes(t), 1 << 20);
}

// A batch in which every span was dropped (here: spans with no rows) has nothing to train
// on: the trial stops naming the iteration (exit 8), rather than go on untrained to "done".
TEST(LearnerServer, ABatchWithNothingToTrainOnStopsTheTrial) {
  const fs::path out = fs::temp_directory_path() / "copo_empty_test";
  fs::remove_all(out);
  Harness h(SmallTrial(out.string()));
  const uint64_t g = WaitForWeights(*h.sub, 0).generation();
  for (int stream = 0; stream < 2; ++stream) {
    proto::Envelope e;
    proto::FragmentBatch* f = e.mutable_fragments();
    f->set_obs_dim(5);
    f->set_act_dim(2);
    f->set_generation(g);
    f->set_stream(stream);
    f->set_env_steps(10);
    h.Send(e);
  }
  const Status s = h.Join();
  EXPECT_EQ(s.code(), Status::Code::kCorrupt) << s.message();
  EXPECT_NE(s.message().find("iteration 1: every span of the batch was dropped"), std::string::npos)
      << s.message();
  EXPECT_EQ(h.server->iteration(), 0);
  EXPECT_EQ(Lines(out / "progress.csv").size(), 1u);  // no row for an update that did not run
  fs::remove_all(out);
}

// A worker's Hello sends the batch back to the checkpoint; a flood of them from one worker
// identity gets that once in five seconds, not once per Hello past the checkpoint.
TEST(LearnerServer, AFloodOfHellosFromOneWorkerGoesBackOnce) {
  const fs::path out = fs::temp_directory_path() / "copo_flood_test";
  fs::remove_all(out);
  proto::TrialConfig t = SmallTrial(out.string());
  t.set_checkpoint_every(100);
  t.set_total_env_steps(1000);
  Harness h(t);
  uint64_t g = WaitForWeights(*h.sub, 0).generation();
  proto::Envelope hello;
  hello.mutable_hello()->set_id("worker-0");
  hello.mutable_hello()->set_role("worker");
  hello.mutable_hello()->set_obs_dim(5);
  hello.mutable_hello()->set_scenario("bottleneck");
  auto iterate = [&](int64_t version) {
    h.Send(Fragments(t, {version, g, 0, 0, 10}));
    h.Send(Fragments(t, {version, g, 1, 0, 10}));
    return WaitForWeights(*h.sub, version + 1).policy_version() == version + 1;
  };
  // Past the checkpoint (iteration 0), a Hello goes back to it: a new generation.
  ASSERT_TRUE(iterate(0));
  h.Send(hello);
  proto::Weights back = WaitForWeights(*h.sub, 0);
  for (int i = 0; i < 30 && back.generation() == g; ++i) back = WaitForWeights(*h.sub, 0);
  ASSERT_NE(back.generation(), g);
  ASSERT_EQ(back.policy_version(), 0);
  g = back.generation();
  // Past it again, ten more from the same identity within the second: none goes back.
  ASSERT_TRUE(iterate(0));
  for (int i = 0; i < 10; ++i) h.Send(hello);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_TRUE(iterate(1));  // the batch of version 1 in the same generation still trains
  EXPECT_EQ(h.server->rollbacks(), 1);
  fs::remove_all(out);
}

}  // namespace
}  // namespace copo::learner
