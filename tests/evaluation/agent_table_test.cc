// evaluation/agent_table.h: one row per agent, on hand-placed cars where every field is
// known, and on a real episode, where the rows must add up to the episode runner's counts.
#include "evaluation/agent_table.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "rollout_worker/episode_runner.h"
#include "rollout_worker/policy.h"

namespace copo::evaluation {
namespace {

using sim::Event;

int RoadByName(const sim::MultiAgentEnv& env, const std::string& name) {
  for (const sim::Road& r : env.map().net.roads())
    if (r.name == name) return r.id;
  ADD_FAILURE() << "no road named " << name;
  return -1;
}

// A at 10 m/s runs into B, which stands 10 m ahead on the same lane; C waits on another arm.
TEST(AgentTable, ACrashNamesItsPartnerAndWhereItHappened) {
  proto::EnvConfig c;
  c.set_scenario("roundabout");
  c.set_num_agents(3);
  c.set_respawn(false);
  c.set_dynamics(proto::EnvConfig::KINEMATIC);
  auto made = sim::MultiAgentEnv::Create(c);
  ASSERT_TRUE(made.ok()) << made.status().message();
  sim::MultiAgentEnv& env = *made.value();
  const int in0 = env.map().net.road(RoadByName(env, "arm0_in")).lanes.at(0);
  const int in1 = env.map().net.road(RoadByName(env, "arm1_in")).lanes.at(0);
  const int dest = RoadByName(env, "arm2_out");
  const sim::PlacedVehicle placed[] = {
      {in0, 5, 0, 10, 0, dest}, {in0, 15, 0, 0, 0, dest}, {in1, 5, 0, 0, 0, dest}};
  ASSERT_TRUE(env.ResetWith(1, placed).ok());
  AgentTable table;
  table.Begin(env, 0, 1);
  int crash_step = -1;
  for (int t = 0; t < 20 && crash_step < 0; ++t) {
    const float a[6] = {0, 0.3f, 0, -1, 0, -1};
    const sim::StepBatch& b = env.Step(a);
    table.Record(env);
    for (const sim::AgentInfo& info : b.info)
      if (info.event == Event::kCrashVehicle) crash_step = env.episode_step();
  }
  ASSERT_GT(crash_step, 0);
  const auto& rows = table.rows();
  ASSERT_EQ(rows.size(), 3u);
  const sim::Vec2 start_a = env.map().net.lane(in0).shape.Position(5, 0);
  EXPECT_NEAR(rows[0].spawn_x, start_a.x, 1e-6);
  EXPECT_NEAR(rows[0].spawn_y, start_a.y, 1e-6);
  EXPECT_EQ(rows[0].spawn_step, 0);
  EXPECT_EQ(rows[0].spawn_lane, 0);
  EXPECT_EQ(rows[0].route.rfind("arm0_in", 0), 0u) << rows[0].route;
  EXPECT_NE(rows[0].route.find("arm2_out"), std::string::npos) << rows[0].route;
  for (int k : {0, 1}) {
    EXPECT_EQ(rows[k].event, Event::kCrashVehicle);
    EXPECT_EQ(rows[k].end_step, crash_step);
    EXPECT_EQ(rows[k].partner, 1 - k);  // the other car of the pair, not C
    EXPECT_GT(rows[k].partner_distance, 0);
    EXPECT_LT(rows[k].partner_distance, 6);
    EXPECT_EQ(rows[k].end_road, "arm0_in");
    EXPECT_EQ(rows[k].car_contact_steps, 1);  // it ended at its first contact
    EXPECT_EQ(rows[k].first_contact_step, crash_step);
  }
  // A ended where it was at the end of the crash step, a few metres past its start.
  EXPECT_GT(std::hypot(rows[0].x - start_a.x, rows[0].y - start_a.y), 2);
  EXPECT_EQ(rows[2].event, Event::kNone);
  EXPECT_EQ(rows[2].end_step, -1);
  EXPECT_EQ(rows[2].partner, -1);
  EXPECT_EQ(rows[2].car_contact_steps, 0);
  EXPECT_EQ(rows[2].first_contact_step, -1);
}

// Random actions on the kinematic car, with respawns: every agent the runner counted has
// one row, and the rows' events add up to its counts.
TEST(AgentTable, RowsAddUpToTheEpisodeCounts) {
  proto::EnvConfig c;
  c.set_scenario("bottleneck");
  c.set_num_agents(8);
  c.set_max_episode_steps(300);
  c.set_dynamics(proto::EnvConfig::KINEMATIC);
  auto env = sim::MultiAgentEnv::Create(c);
  ASSERT_TRUE(env.ok());
  auto policy = worker::MakeBuiltinPolicy("random", *env.value());
  AgentTable table;
  worker::EpisodeHooks hooks;
  hooks.after_reset = [&](const sim::MultiAgentEnv& e) { table.Begin(e, 0, 3); };
  hooks.after_step = [&](const sim::MultiAgentEnv& e) { table.Record(e); };
  const worker::EpisodeResult live = worker::RunEpisode(*env.value(), *policy, 3, hooks);
  ASSERT_GT(live.agents, 8);  // some respawned
  ASSERT_EQ(static_cast<int>(table.rows().size()), live.agents);
  std::map<Event, int> n;
  int respawned = 0;
  for (const AgentRecord& r : table.rows()) {
    ++n[r.event];
    if (r.spawn_step > 0) ++respawned;
    if (r.event != Event::kNone) {
      EXPECT_GT(r.end_step, r.spawn_step);
    }
  }
  EXPECT_EQ(respawned, live.agents - 8);
  EXPECT_EQ(n[Event::kSuccess], live.successes);
  EXPECT_EQ(n[Event::kCrashVehicle], live.crash_vehicle);
  EXPECT_EQ(n[Event::kCrashObject], live.crash_object);
  EXPECT_EQ(n[Event::kOutOfRoad], live.out_of_road);
  EXPECT_EQ(n[Event::kHorizon] + n[Event::kNone], live.agents - live.successes - live.failures());

  const std::string path = ::testing::TempDir() + "agent_table_test.csv";
  ASSERT_TRUE(table.WriteCsv(path).ok());
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("episode,seed,agent,spawn_step,", 0), 0u) << line;
  int lines = 0;
  while (std::getline(in, line)) ++lines;
  EXPECT_EQ(lines, live.agents);
  std::remove(path.c_str());
  EXPECT_FALSE(table.WriteCsv("/nonexistent-dir/agents.csv").ok());
}

}  // namespace
}  // namespace copo::evaluation
