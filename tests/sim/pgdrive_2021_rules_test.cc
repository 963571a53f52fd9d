// The rules of pgdrive's multi-agent envs of mid 2021 (env.pgdrive_2021_rules), each against
// MetaDrive 0.2.5's on the same hand-placed vehicles: the speed reward, the placement within
// a spawn slot, the 90-degree lane test of on_lane, the width of the lane lines and the
// Parking Lot's spaces; and pgdrive's cut of its lane lines until 2021-07-29
// (env.pgdrive_2021_line_cut).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "tests/sim/test_util.h"

namespace copo::sim {
namespace {

using testing::HoldSpeedThrottle;
using testing::LaneOf;
using testing::RoadByName;

std::unique_ptr<MultiAgentEnv> MakeEnv(const std::string& scenario, int agents, bool rules,
                                       bool respawn = false, bool line_cut = false,
                                       bool reserve_on_spawn = false) {
  proto::EnvConfig c;
  c.set_scenario(scenario);
  c.set_num_agents(agents);
  c.set_respawn(respawn);
  c.set_dynamics(proto::EnvConfig::KINEMATIC);  // holds placed speeds exactly
  c.set_pgdrive_2021_rules(rules);
  c.set_pgdrive_2021_line_cut(line_cut);
  c.set_parking_space_reserve_on_spawn(reserve_on_spawn);
  auto env = MultiAgentEnv::Create(c);
  EXPECT_TRUE(env.ok()) << env.status().message();
  return env.ok() ? std::move(env.value()) : nullptr;
}

// The event of the single placed agent after one step with `steer` and a throttle holding
// its speed.
Event OneStep(MultiAgentEnv& env, const PlacedVehicle& p, float* reward = nullptr) {
  EXPECT_TRUE(env.ResetWith(1, {&p, 1}).ok());
  const float a[2] = {0.0f, HoldSpeedThrottle(env.vehicle_params(), p.speed)};
  const StepBatch& b = env.Step(a);
  EXPECT_EQ(b.ids.size(), 1u);
  if (reward) *reward = b.reward[0];
  return b.info[0].event;
}

TEST(Pgdrive2021Rules, SpeedRewardIsHalfAPointPerEightyKmh) {
  for (bool rules : {false, true}) {
    auto env = MakeEnv("roundabout", 1, rules);
    PlacedVehicle p{LaneOf(*env, "arm0_in", 0), 5.0, 0.0, 10.0, 0.0, RoadByName(*env, "arm2_out")};
    float reward = 0;
    EXPECT_EQ(OneStep(*env, p, &reward), Event::kNone);
    // 1 m of progress in 0.1 s at 36 km/h, plus 0.5 (2021) or 0.1 (0.2.5) x 36 / 80.
    EXPECT_NEAR(reward, 1.0 + (rules ? 0.5 : 0.1) * 36.0 / 80.0, 1e-5) << "rules " << rules;
  }
}

TEST(Pgdrive2021Rules, CarsStandAnywhereInTheirSlotAtResetAndRespawn) {
  auto env = MakeEnv("roundabout", 48, /*rules=*/true, /*respawn=*/true);  // every slot taken
  ASSERT_EQ(env->vehicles().size(), 48u);
  double max_along = 0, max_across = 0;
  for (const Vehicle& v : env->vehicles()) {
    const int k = static_cast<int>(std::lround((v.ref_s - 4) / 8));
    const double along = std::fabs(v.ref_s - (4 + 8 * k));
    EXPECT_LE(along, 2.0 + 1e-9);
    EXPECT_LE(std::fabs(v.ref_d), 0.75 + 1e-9);
    max_along = std::max(max_along, along);
    max_across = std::max(max_across, std::fabs(v.ref_d));
  }
  // Beyond MetaDrive 0.2.5's +-1 m / +-0.25 m: 48 uniform draws all inside those have
  // probability 0.5^48 and (1/3)^48.
  EXPECT_GT(max_along, 1.0);
  EXPECT_GT(max_across, 0.25);

  // Respawned cars, placed at the slot centre in 0.2.5, are jittered too.
  auto fresh = MakeEnv("roundabout", 8, /*rules=*/true, /*respawn=*/true);
  ASSERT_TRUE(fresh->ResetWith(3, {}).ok());
  int respawned = 0, off_centre = 0;
  for (int t = 0; t < 8; ++t) {
    std::vector<float> actions(fresh->agent_ids().size() * 2, 0.0f);
    for (size_t i = 0; i < fresh->agent_ids().size(); ++i) actions[2 * i + 1] = -1;  // stay put
    fresh->Step(actions);
    for (const Vehicle& v : fresh->vehicles()) {
      if (v.steps != 0) continue;
      ++respawned;
      EXPECT_LE(std::fabs(v.ref_s - 4.0), 2.0 + 1e-9);
      EXPECT_LE(std::fabs(v.ref_d), 0.75 + 1e-9);
      if (std::fabs(v.ref_s - 4.0) > 1e-6 && std::fabs(v.ref_d) > 1e-6) ++off_centre;
    }
  }
  EXPECT_EQ(respawned, 8);
  EXPECT_EQ(off_centre, respawned);
}

TEST(Pgdrive2021Rules, ACarFacingAgainstEveryLaneUnderItIsOutOfRoad) {
  for (bool rules : {false, true}) {
    auto env = MakeEnv("roundabout", 1, rules);
    // The middle of the outer entry lane, turned round; no lane of the other direction is
    // within 0.6 m of it.
    PlacedVehicle back{LaneOf(*env, "arm0_in", 1),  10.0, 0.0, 0.0, M_PI,
                       RoadByName(*env, "arm2_out")};
    EXPECT_EQ(OneStep(*env, back, nullptr), rules ? Event::kOutOfRoad : Event::kNone)
        << "rules " << rules;
  }
}

TEST(Pgdrive2021Rules, OnLaneAcceptsHeadingsWithinNinetyDegrees) {
  auto env = MakeEnv("roundabout", 1, /*rules=*/true);
  const RoadNetwork& net = env->map().net;
  const LaneShape& lane = net.lane(LaneOf(*env, "arm0_in", 1)).shape;
  const Vec2 p = lane.Position(10.0, 0.0);
  const double h = lane.HeadingAt(10.0);
  EXPECT_TRUE(net.OnSurface(p));
  EXPECT_TRUE(net.OnSurface(p, h));
  EXPECT_TRUE(net.OnSurface(p, h + 89.0 * M_PI / 180.0));
  EXPECT_TRUE(net.OnSurface(p, h - 89.0 * M_PI / 180.0));
  EXPECT_FALSE(net.OnSurface(p, h + 91.0 * M_PI / 180.0));
  EXPECT_FALSE(net.OnSurface(p, h + M_PI));
}

TEST(Pgdrive2021Rules, LaneLinesAreFifteenCentimetresWide) {
  for (bool rules : {false, true}) {
    auto env = MakeEnv("roundabout", 1, rules);
    const int lane = LaneOf(*env, "arm0_in", 1);
    const double half_lane = env->map().net.lane(lane).width / 2;
    // The car's right side 5 cm inside the centre of the continuous edge line: within half
    // of a 0.15 m line, outside half of a 0.075 m one.
    const double d = half_lane - 0.05 - env->vehicle_params().width / 2;
    PlacedVehicle p{lane, 10.0, -d, 0.0, 0.0, RoadByName(*env, "arm2_out")};
    EXPECT_EQ(OneStep(*env, p, nullptr), rules ? Event::kOutOfRoad : Event::kNone)
        << "rules " << rules;
  }
}

// The Bottleneck's observation: the side detector's 4 beams (0 .. 3), 6 ego numbers, then
// the lane-line detector's 4 (10 .. 13); beam 0 to the right, then clockwise.
constexpr int kSideRight = 0, kLineRight = 10, kLineLeft = 12;

std::vector<float> ObservationAt(MultiAgentEnv& env, const PlacedVehicle& p) {
  EXPECT_TRUE(env.ResetWith(1, {&p, 1}).ok());
  const auto obs = env.observations();
  return {obs.begin(), obs.end()};
}

TEST(Pgdrive2021LineCut, BrokenLinesOfStraightLanesLookUnbroken) {
  // The second of the entry road's 4 lanes has broken lines on both sides, dashes on
  // [3i, 3i + 1.5] of its 50 m. At s = 17.25 the car's side beams pass between two dashes
  // in MetaDrive 0.2.5 (to the centre line 5.25 m to the left and the road edge 8.75 m to
  // the right); until 2021-07-29 pgdrive made the line one box over the lane, 1.75 m away
  // less its half-width (0.15 m lines: the cut is tested with the rules of 2021 on).
  for (bool cut : {false, true}) {
    auto env = MakeEnv("bottleneck", 1, /*rules=*/true, /*respawn=*/false, cut);
    const double range = env->map().observation.lane_line_range;
    PlacedVehicle p{LaneOf(*env, "entry_eb", 1), 17.25, 0.0, 0.0, 0.0, RoadByName(*env, "exit_eb")};
    const auto obs = ObservationAt(*env, p);
    if (cut) {
      EXPECT_NEAR(obs[kLineLeft] * range, 1.75 - 0.075, 1e-3);
      EXPECT_NEAR(obs[kLineRight] * range, 1.75 - 0.075, 1e-3);
    } else {
      EXPECT_NEAR(obs[kLineLeft] * range, 5.25 - 0.075, 1e-3);
      EXPECT_NEAR(obs[kLineRight] * range, 8.75 - 0.075, 1e-3);
    }
    // On a dash both cuts see the line.
    p.s = 15.75;
    const auto on_dash = ObservationAt(*env, p);
    EXPECT_NEAR(on_dash[kLineLeft] * range, 1.75 - 0.075, 1e-3);
  }
}

TEST(Pgdrive2021LineCut, ContinuousLinesOnArcsEndInAShortChord) {
  // The outer merge lane's first arc (radius 12.15 m, 11.75 m long) carries the road edge on
  // its right, the outside of the bend. MetaDrive 0.2.5 cuts that line into chords of 4 m and
  // 7.75 m (the remainder merged into the last), pgdrive until 2021-07-29 into 4, 4 and
  // 3.75 m. Half way along the long chord it sags some 0.7 m towards the car; the 2021
  // chords meet there and lie within a few centimetres of the arc.
  double seen[2] = {0, 0};
  for (bool cut : {false, true}) {
    auto env = MakeEnv("bottleneck", 1, /*rules=*/true, /*respawn=*/false, cut);
    const double range = env->map().observation.side_detector_range;
    const int lane = LaneOf(*env, "merge_wave3a_eb", 0);
    const double length = env->map().net.lane(lane).shape.length();
    ASSERT_NEAR(length, 11.75, 0.01);
    PlacedVehicle p{lane, (4 + length) / 2, 0.0, 0.0, 0.0, RoadByName(*env, "exit_eb")};
    seen[cut] = ObservationAt(*env, p)[kSideRight] * range;
  }
  EXPECT_NEAR(seen[1], 1.75 - 0.075, 0.05);
  EXPECT_LT(seen[0], seen[1] - 0.5);
}

TEST(Pgdrive2021Rules, ParkingLotArrivalsMayBeSentIntoAnOccupiedSpace) {
  // In 2021, as in MetaDrive 0.2.5, only a destination reserved a space: a road-end car
  // could be sent to one a car started in; copo's old rule (env.parking_space_reserve_on_spawn)
  // never did. Each space is still the destination of one car at most.
  enum World { kMetaDrive, kPgdrive2021, kCopoReserve };
  for (World world : {kMetaDrive, kPgdrive2021, kCopoReserve}) {
    auto env = MakeEnv("parkinglot", 10, world == kPgdrive2021, /*respawn=*/false,
                       /*line_cut=*/false, /*reserve_on_spawn=*/world == kCopoReserve);
    int into_occupied = 0;
    for (uint64_t seed = 0; seed < 30; ++seed) {
      env->Reset(seed);
      std::set<int> started_in, destinations;
      for (const Vehicle& v : env->vehicles())
        if (v.spawn_space >= 0) started_in.insert(v.spawn_space);
      for (const Vehicle& v : env->vehicles()) {
        if (v.space < 0) continue;
        EXPECT_TRUE(destinations.insert(v.space).second) << "seed " << seed;
        into_occupied += started_in.count(v.space);
      }
    }
    if (world == kCopoReserve)
      EXPECT_EQ(into_occupied, 0);
    else
      EXPECT_GT(into_occupied, 0) << "world " << world;
  }
}

TEST(Pgdrive2021Rules, ParkingLotRespawnsAtRoadEndsOnly) {
  for (bool rules : {false, true}) {
    auto env = MakeEnv("parkinglot", 10, rules, /*respawn=*/true);
    ASSERT_TRUE(env->ResetWith(1, {}).ok());
    for (int t = 0; t < 12; ++t) {
      std::vector<float> actions(env->agent_ids().size() * 2, 0.0f);  // stand still
      env->Step(actions);
    }
    int in_spaces = 0;
    for (const Vehicle& v : env->vehicles()) in_spaces += v.spawn_space >= 0;
    if (rules) {
      // One car at each of the 3 road ends, then their slots are taken.
      EXPECT_EQ(env->vehicles().size(), 3u);
      EXPECT_EQ(in_spaces, 0);
    } else {
      // MetaDrive 0.2.5: into the spaces too, one a step until num_agents stand (10 of the
      // 11 places, so at least 7 of them spaces).
      EXPECT_EQ(env->vehicles().size(), 10u);
      EXPECT_GE(in_spaces, 7);
    }
  }
}

}  // namespace
}  // namespace copo::sim
