// env.broken_merge_split_centre_line: the centre line of the Merge and Split blocks as
// MetaDrive's master built it from 2022-07-22 (broken yellow), against the tag
// MetaDrive-0.2.5's (continuous yellow), on the Bottleneck and the Tollgate.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "tests/sim/test_util.h"

namespace copo::sim {
namespace {

using testing::HoldSpeedThrottle;
using testing::LaneOf;
using testing::RoadByName;

std::unique_ptr<MultiAgentEnv> MakeEnv(const std::string& scenario, bool broken) {
  proto::EnvConfig c;
  c.set_scenario(scenario);
  c.set_num_agents(1);
  c.set_respawn(false);
  c.set_dynamics(proto::EnvConfig::KINEMATIC);  // holds placed speeds exactly
  c.set_broken_merge_split_centre_line(broken);
  auto env = MultiAgentEnv::Create(c);
  EXPECT_TRUE(env.ok()) << env.status().message();
  return env.ok() ? std::move(env.value()) : nullptr;
}

LineType CentreLine(const MultiAgentEnv& env, const std::string& road) {
  return env.map().net.lane(LaneOf(env, road, 0)).left;
}

TEST(MergeSplitCentreLine, BrokenOnTheMergeAndSplitRoadsOnly) {
  // bottleneck.py of 2022-07-22: the Merge's taper and socket and the Split's taper take
  // solid_center_line (0: broken); the first block and the Split's socket stay continuous.
  const std::vector<std::string> bottleneck_broken = {"merge", "neck", "split"};
  const std::vector<std::string> bottleneck_solid = {"entrance", "entry", "exit"};
  const std::vector<std::string> tollgate_broken = {"widen", "narrow", "exit"};
  const std::vector<std::string> tollgate_solid = {"entrance", "entry", "apron", "toll"};
  for (bool broken : {false, true}) {
    const LineType changed = broken ? LineType::kBrokenYellow : LineType::kContinuousYellow;
    auto b = MakeEnv("bottleneck", broken);
    auto t = MakeEnv("tollgate", broken);
    for (const char* dir : {"_eb", "_wb"}) {
      for (const auto& r : bottleneck_broken) EXPECT_EQ(CentreLine(*b, r + dir), changed) << r;
      for (const auto& r : bottleneck_solid)
        EXPECT_EQ(CentreLine(*b, r + dir), LineType::kContinuousYellow) << r;
      for (const auto& r : tollgate_broken) EXPECT_EQ(CentreLine(*t, r + dir), changed) << r;
      for (const auto& r : tollgate_solid)
        EXPECT_EQ(CentreLine(*t, r + dir), LineType::kContinuousYellow) << r;
    }
  }
}

struct Drift {
  Event event = Event::kNone;
  double y = 0;  // where the car's centre was at the end (the centre line is y = 1.75)
};

// Steers gently left from lane 0 of the Bottleneck's neck for 14 steps, then back, 20 in all.
Drift DriftLeftInTheNeck(bool broken) {
  auto env = MakeEnv("bottleneck", broken);
  PlacedVehicle p{LaneOf(*env, "neck_eb", 0), 2.0, 0, 4.0, 0, RoadByName(*env, "exit_eb")};
  EXPECT_TRUE(env->ResetWith(1, {&p, 1}).ok());
  const AgentId id = env->agent_ids()[0];
  const float hold = HoldSpeedThrottle(env->vehicle_params(), 4.0);
  Drift d;
  for (int t = 0; t < 20 && !env->agent_ids().empty(); ++t) {
    const float a[2] = {t < 14 ? 0.25f : -0.1f, hold};
    const StepBatch& b = env->Step(a);
    if (const Vehicle* v = env->FindVehicle(id)) d.y = v->state.pos.y;
    if (b.info[0].event != Event::kNone) {
      d.event = b.info[0].event;
      break;
    }
  }
  return d;
}

TEST(MergeSplitCentreLine, CrossingItInTheNeckEndsNoAgent) {
  // The same drift over the centre line: out of road on the tag's continuous line
  // (cross_yellow_line_done), nothing on the broken one, which no rule reads, though the
  // car's centre ends over the westbound lane (measured: 0.64 m past the line).
  EXPECT_EQ(DriftLeftInTheNeck(false).event, Event::kOutOfRoad);
  const Drift broken = DriftLeftInTheNeck(true);
  EXPECT_EQ(broken.event, Event::kNone);
  EXPECT_GT(broken.y, 1.75 + 0.3);
}

// The Bottleneck's observation: the side detector's 4 beams (0 .. 3), 6 ego numbers, then
// the lane-line detector's 4 (10 .. 13); beam 0 to the right, then clockwise.
constexpr int kSideLeft = 2, kLineLeft = 12;

std::vector<float> ObservationAt(MultiAgentEnv& env, double s) {
  PlacedVehicle p{LaneOf(env, "merge_eb", 0), s, 0.0, 0.0, 0.0, RoadByName(env, "exit_eb")};
  EXPECT_TRUE(env.ResetWith(1, {&p, 1}).ok());
  const auto obs = env.observations();
  return {obs.begin(), obs.end()};
}

TEST(MergeSplitCentreLine, DetectorsSeeOneSetOfDashes) {
  // The merge's centre line is 20 m long. MetaDrive builds it once, from the eastbound lane:
  // dashes on [3i, 3i + 1.5] m from x = 60, the last on [75, 78.5]. A copy built from the
  // westbound lane would have its dashes on [61.5, 65], [66.5, 68], ... and fill the gap
  // at x = 62.25. The side detector sees continuous lines only.
  const double near_face = 1.75 - 0.075 / 2;  // the line 1.75 m to the left, 0.075 m wide
  for (bool broken : {false, true}) {
    auto env = MakeEnv("bottleneck", broken);
    const double line_range = env->map().observation.lane_line_range;
    const double side_range = env->map().observation.side_detector_range;
    const auto on_dash = ObservationAt(*env, 0.75);
    const auto in_gap = ObservationAt(*env, 2.25);
    EXPECT_NEAR(on_dash[kLineLeft] * line_range, near_face, 1e-3) << broken;
    if (broken) {
      EXPECT_GT(in_gap[kLineLeft] * line_range, near_face + 3.0);
      EXPECT_GT(on_dash[kSideLeft] * side_range, near_face + 3.0);
    } else {
      EXPECT_NEAR(in_gap[kLineLeft] * line_range, near_face, 1e-3);
      EXPECT_NEAR(on_dash[kSideLeft] * side_range, near_face, 1e-3);
    }
  }
}

TEST(MergeSplitCentreLine, RefusedWithPgdrivesLineCut) {
  // pgdrive's cut of 2021 would draw the broken centre line as one box.
  proto::EnvConfig c;
  c.set_scenario("bottleneck");
  c.set_broken_merge_split_centre_line(true);
  c.set_pgdrive_2021_line_cut(true);
  auto env = MultiAgentEnv::Create(c);
  ASSERT_FALSE(env.ok());
  EXPECT_NE(env.status().message().find("pgdrive_2021_line_cut"), std::string::npos);
}

}  // namespace
}  // namespace copo::sim
