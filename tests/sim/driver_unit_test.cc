// The heuristic driver on hand-made situations: a subset of agents, a crossing conflict.
#include <gtest/gtest.h>

#include <vector>

#include "sim/heuristic_driver.h"
#include "tests/sim/test_util.h"

namespace copo::sim {
namespace {

using testing::LaneOf;
using testing::MakeEnv;
using testing::RoadByName;

TEST(HeuristicDriver, DrivesOnlyTheMaskedAgents) {
  auto env = MakeEnv("roundabout", 10);
  HeuristicDriver driver(*env);
  const size_t n = env->agent_ids().size();
  ASSERT_EQ(n, 10u);
  std::vector<uint8_t> mask(n);
  for (size_t i = 0; i < n; ++i) mask[i] = i % 2;
  std::vector<float> actions(2 * n, 7.0f);
  driver.Act(*env, mask, actions);
  for (size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 2; ++k) {
      if (mask[i]) {
        EXPECT_GE(actions[2 * i + k], -1.0f);
        EXPECT_LE(actions[2 * i + k], 1.0f);
      } else {
        EXPECT_EQ(actions[2 * i + k], 7.0f) << "agent " << i << " is not the driver's";
      }
    }
  }
  // Cars at rest on a free road set off.
  for (size_t i = 1; i < n; i += 2) EXPECT_GT(actions[2 * i + 1], 0.0f);
}

TEST(HeuristicDriver, TheLaterCarGivesWayAtACrossingAndNobodyCrashes) {
  auto env = MakeEnv("intersection", 2, /*respawn=*/false);
  // A is 12 m from the box, B 9 m: both go straight across; their paths cross in the box.
  const PlacedVehicle placed[] = {
      {LaneOf(*env, "arm0_in", 0), 48, 0, 8, 0, RoadByName(*env, "arm2_out")},
      {LaneOf(*env, "arm1_in", 0), 51, 0, 8, 0, RoadByName(*env, "arm3_out")}};
  ASSERT_TRUE(env->ResetWith(1, placed).ok());
  HeuristicDriver driver(*env);
  std::vector<float> actions(4);
  driver.Act(*env, {}, actions);
  float a[2];
  driver.ActOne(*env, env->vehicles()[0], a);
  EXPECT_TRUE(driver.last_decision().yielding);
  driver.ActOne(*env, env->vehicles()[1], a);
  EXPECT_FALSE(driver.last_decision().yielding);

  int successes = 0;
  for (int t = 0; t < 300 && !env->done(); ++t) {
    actions.assign(2 * env->agent_ids().size(), 0.0f);
    driver.Act(*env, {}, actions);
    const StepBatch& b = env->Step(actions);
    for (const AgentInfo& info : b.info) {
      EXPECT_FALSE(IsFailure(info.event)) << EventName(info.event);
      successes += info.event == Event::kSuccess;
    }
  }
  EXPECT_EQ(successes, 2);
}

}  // namespace
}  // namespace copo::sim
