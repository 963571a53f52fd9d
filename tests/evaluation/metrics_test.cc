// docs/spec.md 3 metrics on hand-built episode logs, where every number is known in advance, and on
// a real episode, where the log and the live counts must agree.
#include "evaluation/metrics.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "common/nn/blas_bench.h"
#include "rollout_worker/episode_runner.h"
#include "rollout_worker/policy.h"
#include "sim/episode_log.h"

namespace copo::evaluation {
namespace {

using sim::Event;

// An agent that appears at `from` and drives until `to`, where it ends with `end`.
void AddAgent(sim::EpisodeLog* log, sim::AgentId id, int from, int to, Event end) {
  log->rows.push_back({from, id, 0, 0, 0, 0, Event::kNone, true});
  for (int s = from + 1; s <= to; ++s)
    log->rows.push_back({s, id, double(s), 0, 0, 5, s == to ? end : Event::kNone, false});
}

// Rows in step order, as the recorder writes them.
void SortByStep(sim::EpisodeLog* log) {
  std::stable_sort(log->rows.begin(), log->rows.end(),
                   [](const sim::LogRow& a, const sim::LogRow& b) { return a.step < b.step; });
}

// 6 agents over 100 steps: 1 success, 1 crash into a vehicle, 1 out of road, 1 crash into
// an object (a respawned agent), 1 horizon and 1 still driving at the end.
sim::EpisodeLog HandBuiltLog() {
  sim::EpisodeLog log;
  log.scenario = "intersection";
  log.num_steps = 100;
  AddAgent(&log, 0, 0, 50, Event::kSuccess);
  AddAgent(&log, 1, 0, 30, Event::kCrashVehicle);
  AddAgent(&log, 2, 0, 40, Event::kOutOfRoad);
  AddAgent(&log, 3, 0, 100, Event::kHorizon);
  AddAgent(&log, 4, 31, 80, Event::kCrashObject);
  AddAgent(&log, 5, 90, 100, Event::kNone);
  SortByStep(&log);
  return log;
}

TEST(Metrics, HandBuiltLogGivesExactCounts) {
  const EpisodeCounts c = CountLog(HandBuiltLog());
  EXPECT_EQ(c.length, 100);
  EXPECT_EQ(c.agents, 6);
  EXPECT_EQ(c.successes, 1);
  EXPECT_EQ(c.crash_vehicle, 1);
  EXPECT_EQ(c.crash_object, 1);
  EXPECT_EQ(c.out_of_road, 1);
  EXPECT_EQ(c.horizon, 1);
  EXPECT_EQ(c.unfinished, 1);
  EXPECT_EQ(c.failures(), 3);
}

TEST(Metrics, HandBuiltLogGivesSpec3Scores) {
  const EpisodeScore s = Score(CountLog(HandBuiltLog()));
  EXPECT_DOUBLE_EQ(s.success_rate, 1.0 / 6.0);        // successes / every agent that took part
  EXPECT_DOUBLE_EQ(s.efficiency, (1.0 - 3.0) / 100);  // (successes - failures) / length
  EXPECT_DOUBLE_EQ(s.safety, 3.0);                    // crashes + out of road
}

TEST(Metrics, HeuristicAgentsAreLeftOutOfTheLearnedCounts) {
  const auto odd = [](sim::AgentId id) { return id % 2 == 1; };
  const EpisodeCounts c = CountLog(HandBuiltLog(), odd);
  EXPECT_EQ(c.agents, 6);             // every vehicle still counts in the population's numbers
  EXPECT_EQ(c.learned_agents, 3);     // ids 0, 2, 4
  EXPECT_EQ(c.learned_successes, 1);  // id 0
  EXPECT_DOUBLE_EQ(Score(c).learned_success_rate, 1.0 / 3.0);
  EXPECT_EQ(CountLog(HandBuiltLog()).learned_agents, 6);  // no heuristic: all are learned
}

TEST(Metrics, AllSuccessfulAndEmptyEpisodes) {
  sim::EpisodeLog log;
  log.num_steps = 200;
  for (int id = 0; id < 4; ++id) AddAgent(&log, id, 0, 50 + 10 * id, Event::kSuccess);
  SortByStep(&log);
  const EpisodeScore s = Score(CountLog(log));
  EXPECT_DOUBLE_EQ(s.success_rate, 1.0);
  EXPECT_DOUBLE_EQ(s.efficiency, 4.0 / 200);
  EXPECT_DOUBLE_EQ(s.safety, 0.0);
  const EpisodeScore empty = Score(CountLog(sim::EpisodeLog{}));
  EXPECT_EQ(empty.success_rate, 0.0);
  EXPECT_EQ(empty.efficiency, 0.0);
}

TEST(Metrics, SummaryIsMeanAndStdOverEpisodes) {
  EpisodeCounts a;
  a.length = 100;
  a.agents = 10;
  a.successes = 8;
  a.crash_vehicle = 2;  // success 0.8, efficiency 0.06, safety 2
  EpisodeCounts b;
  b.length = 200;
  b.agents = 10;
  b.successes = 4;
  b.out_of_road = 4;  // success 0.4, efficiency 0, safety 4
  const EvalSummary sum = Summarise({Score(a), Score(b)});
  EXPECT_EQ(sum.episodes, 2);
  EXPECT_DOUBLE_EQ(sum.success_rate.mean, 0.6);
  EXPECT_NEAR(sum.success_rate.std, 0.2, 1e-12);
  EXPECT_NEAR(sum.efficiency.mean, 0.03, 1e-12);
  EXPECT_NEAR(sum.efficiency.std, 0.03, 1e-12);
  EXPECT_DOUBLE_EQ(sum.safety.mean, 3.0);
  EXPECT_DOUBLE_EQ(sum.safety.std, 1.0);
  EXPECT_DOUBLE_EQ(sum.length.mean, 150.0);
}

TEST(Metrics, CsvHasEveryEpisodeThenMeanAndStd) {
  EpisodeScore s = Score(CountLog(HandBuiltLog()));
  s.seed = 7;
  std::vector<EpisodeScore> scores = {s, s};
  scores[1].episode = 1;
  const std::string path = ::testing::TempDir() + "/metrics_test.csv";
  ASSERT_TRUE(WriteCsv(path, scores, Summarise(scores)).ok());
  std::ifstream f(path);
  std::vector<std::string> lines;
  for (std::string l; std::getline(f, l);) lines.push_back(l);
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[0].substr(0, 36), "episode,seed,success_rate,efficiency");
  EXPECT_EQ(lines[1], "0,7,0.166667,-0.020000,3,100,6,1,1,1,1,1,6,1,0.166667");
  EXPECT_EQ(lines[3].substr(0, 31), "mean,,0.166667,-0.020000,3.0000");
  EXPECT_EQ(lines[4].substr(0, 30), "std,,0.000000,0.000000,0.0000,");
  EXPECT_FALSE(WriteCsv("/nonexistent/dir/x.csv", scores, Summarise(scores)).ok());
}

TEST(Metrics, JsonSummaryNamesTheTest) {
  const EvalLabel label{"intersection", "checkpoint results/\"a\"", "heuristic_fraction=0.25"};
  const std::string j = SummaryJson(label, Summarise({Score(CountLog(HandBuiltLog()))}));
  EXPECT_NE(j.find("\"test\":\"heuristic_fraction=0.25\""), std::string::npos);
  EXPECT_NE(j.find("\"policy\":\"checkpoint results/\\\"a\\\"\""), std::string::npos);
  EXPECT_NE(j.find("\"success_rate_mean\":0.166667"), std::string::npos);
  // The kernel the hash holds for, last.
  const std::string core = ",\"blas_core\":\"" + nn::BlasCoreName() + "\"}";
  EXPECT_EQ(j.substr(j.size() - core.size()), core);
}

// A recorded real episode scores exactly as the live counts of the episode runner.
TEST(Metrics, RecordedEpisodeAgreesWithLiveCounts) {
  proto::EnvConfig config;
  config.set_scenario("bottleneck");
  config.set_num_agents(8);
  config.set_max_episode_steps(300);
  // The kinematic car: random actions drive it about (the raycast car mostly shivers in
  // place), so the episode has failures to count.
  config.set_dynamics(proto::EnvConfig::KINEMATIC);
  auto env = sim::MultiAgentEnv::Create(config);
  ASSERT_TRUE(env.ok());
  auto policy = worker::MakeBuiltinPolicy("random", *env.value());
  sim::EpisodeRecorder recorder;
  worker::EpisodeHooks hooks;
  hooks.after_reset = [&](const sim::MultiAgentEnv& e) { recorder.Begin(e); };
  hooks.after_step = [&](const sim::MultiAgentEnv& e) { recorder.Record(e); };
  const worker::EpisodeResult live = worker::RunEpisode(*env.value(), *policy, 3, hooks);
  const EpisodeCounts c = CountLog(recorder.Take());
  EXPECT_GT(live.failures(), 0);  // random actions crash: the counts are not all zero
  EXPECT_EQ(c.length, live.steps);
  EXPECT_EQ(c.agents, live.agents);
  EXPECT_EQ(c.successes, live.successes);
  EXPECT_EQ(c.failures(), live.failures());
  EXPECT_EQ(c.horizon, live.horizon);
  EXPECT_EQ(c.unfinished, 0);
  EXPECT_DOUBLE_EQ(Score(c).success_rate, live.success_rate());
  EXPECT_DOUBLE_EQ(Score(c).efficiency, live.efficiency());
}

}  // namespace
}  // namespace copo::evaluation
