// Scenario dimensions against docs/spec.md 1.4, and the scenario-specific rules.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

#include "tests/sim/test_util.h"

namespace copo::sim {
namespace {

using testing::HoldSpeedThrottle;
using testing::MakeEnv;

int RoadByName(const ScenarioMap& map, const std::string& name) {
  for (const Road& r : map.net.roads())
    if (r.name == name) return r.id;
  ADD_FAILURE() << "no road named " << name;
  return 0;
}

double RouteLength(const RoadNetwork& net, const std::vector<int>& route) {
  double total = 0;
  for (int r : route) total += net.RoadLength(r);
  return total;
}

// Lane 0's start and end, in MetaDrive's frame (x, -y here), as MetaDrive 0.2.5 builds the
// map (its block code run on the MARL configs).
void ExpectLane0(const ScenarioMap& map, const std::string& road, Vec2 md_start, Vec2 md_end) {
  const LaneShape& l = map.net.lane(map.net.road(RoadByName(map, road)).lanes[0]).shape;
  EXPECT_NEAR(l.start().x, md_start.x, 2e-3) << road;
  EXPECT_NEAR(-l.start().y, md_start.y, 2e-3) << road;
  EXPECT_NEAR(l.end().x, md_end.x, 2e-3) << road;
  EXPECT_NEAR(-l.end().y, md_end.y, 2e-3) << road;
}

TEST(Dimensions, Roundabout) {
  auto map = BuildRoundabout();
  const RoadNetwork& net = map->net;
  auto radius = [&](const std::string& road, int lane) {
    return net.lane(net.road(RoadByName(*map, road)).lanes[lane]).shape.radius();
  };
  for (int k = 0; k < 4; ++k) {
    const std::string arm = "arm" + std::to_string(k);
    // Arm 2 is MetaDrive's first block: 50 m after a 10 m entrance road.
    const double length = k == 2 ? 50.0 : 60.0;
    EXPECT_NEAR(net.RoadLength(RoadByName(*map, arm + "_in")), length, 1e-9);
    EXPECT_NEAR(net.RoadLength(RoadByName(*map, arm + "_out")), length, 1e-9);
    // Bends: outer lane on the exit radius 10 m; the ring of eight arcs: 40.5 / 37 m over
    // 50 deg where an arm's bends join it, 34.588 / 31.088 m over 40 deg between.
    EXPECT_NEAR(radius(arm + "_entry", 1), 10.0, 1e-9);
    EXPECT_NEAR(radius(arm + "_exit", 1), 10.0, 1e-9);
    EXPECT_NEAR(radius(arm + "_ring", 0), 37.0, 1e-9);
    EXPECT_NEAR(radius(arm + "_ring", 1), 40.5, 1e-9);
    EXPECT_NEAR(radius(arm + "_ring_link", 0), 31.088, 1e-3);
    const auto& ring = net.lane(net.road(RoadByName(*map, arm + "_ring")).lanes[1]).shape;
    EXPECT_NEAR(ring.sweep(), Deg(50), 1e-9);  // counter-clockwise (right-hand traffic)
  }
  // MetaDrive's nodes 1O0_0_ (merge) and 1O0_1_ (diverge) of the first part, and its exit.
  ExpectLane0(*map, "arm2_entry", {60.0, 0.0}, {72.686, 8.883});
  ExpectLane0(*map, "arm2_ring", {72.686, 8.883}, {94.800, 30.997});
  ExpectLane0(*map, "arm2_ring_link", {94.800, 30.997}, {116.065, 30.997});
  ExpectLane0(*map, "arm3_out", {103.682, 43.682}, {103.682, 103.682});
  // MetaDrive builds its parts from the first block on: part 2 (1O2_0_ -> 1O2_1_) is arm 0.
  ExpectLane0(*map, "arm0_ring", {138.179, -12.383}, {116.065, -34.497});
}

TEST(Dimensions, Intersection) {
  auto map = BuildIntersection();
  const RoadNetwork& net = map->net;
  auto radius = [&](const std::string& road, int lane) {
    return net.lane(net.road(RoadByName(*map, road)).lanes[lane]).shape.radius();
  };
  for (int k = 0; k < 4; ++k) {
    const std::string arm = "arm" + std::to_string(k);
    EXPECT_NEAR(net.RoadLength(RoadByName(*map, arm + "_in")), k == 2 ? 50.0 : 60.0, 1e-9);
    EXPECT_EQ(net.road(RoadByName(*map, arm + "_in")).lanes.size(), 2u);
    EXPECT_NEAR(radius(arm + "_right", 0), 13.5, 1e-9);
    EXPECT_NEAR(radius(arm + "_right", 1), 10.0, 1e-9);
    EXPECT_NEAR(radius(arm + "_left", 0), 17.0, 1e-9);
    EXPECT_NEAR(radius(arm + "_left", 1), 20.5, 1e-9);
    // The U-turn: one 2-lane road of semicircles at the box mouth, lane k to lane k.
    EXPECT_NEAR(radius(arm + "_uturn", 0), 1.75, 1e-9);
    EXPECT_NEAR(radius(arm + "_uturn", 1), 5.25, 1e-9);
    // Every outbound arm is reachable, U-turn included, in three roads as in MetaDrive.
    for (int j = 0; j < 4; ++j)
      EXPECT_EQ(net.ShortestRoute(RoadByName(*map, arm + "_in"),
                                  RoadByName(*map, "arm" + std::to_string(j) + "_out"))
                    .size(),
                3u);
  }
  ExpectLane0(*map, "arm2_in", {10.0, 0.0}, {60.0, 0.0});
  ExpectLane0(*map, "arm2_right", {60.0, 0.0}, {73.5, 13.5});
  ExpectLane0(*map, "arm2_left", {60.0, 0.0}, {77.0, -17.0});
  ExpectLane0(*map, "arm2_uturn", {60.0, 0.0}, {60.0, -3.5});
  ExpectLane0(*map, "arm3_out", {73.5, 13.5}, {73.5, 73.5});
  ExpectLane0(*map, "arm0_in", {150.5, -3.5}, {90.5, -3.5});
}

TEST(Dimensions, TollgateLanesBoothsAndLength) {
  auto map = BuildTollgate();
  const RoadNetwork& net = map->net;
  ASSERT_EQ(map->rules.toll_roads.size(), 2u);
  for (int r : map->rules.toll_roads) {
    EXPECT_EQ(net.road(r).lanes.size(), 8u);
    EXPECT_NEAR(net.RoadLength(r), 10.0, 1e-9);
  }
  ASSERT_EQ(map->booths.size(), 8u);  // 4 per direction, on every other toll lane
  for (const StaticBox& b : map->booths) {
    EXPECT_EQ(b.length, 10.0);
    EXPECT_EQ(b.width, 3.5);
  }
  // MetaDrive's booths (tollgate.py) at x = 112 on lanes 1, 3, 5, 7 of each direction.
  EXPECT_NEAR(map->booths[0].center.x, 112.0, 1e-9);
  EXPECT_NEAR(map->booths[0].center.y, -3.5, 1e-9);
  EXPECT_NEAR(map->booths[4].center.x, 112.0, 1e-9);
  EXPECT_NEAR(map->booths[4].center.y, 7.0, 1e-9);
  for (const SpawnRoad& s : map->spawn_roads) {
    EXPECT_EQ(net.road(s.road).lanes.size(), 3u);
    // The first block's 60 m after its entrance, or the 70 m exit road, to the far end.
    const auto route = net.ShortestRoute(s.road, s.destinations.at(0));
    EXPECT_NEAR(RouteLength(net, route), 212.0, 1e-6);
    EXPECT_EQ(route.size(), 6u);  // entry, widen, apron, toll, narrow, exit
  }
  // The taper lanes: MetaDrive's wave of the outermost toll lane, two arcs of r = 21.875.
  const LaneShape& wave = net.lane(net.road(RoadByName(*map, "widen_wave5a_eb")).lanes[0]).shape;
  EXPECT_NEAR(wave.radius(), 21.875, 1e-3);
  EXPECT_NEAR(wave.end().x, 87.5, 1e-6);
  EXPECT_NEAR(wave.end().y, -15.75, 1e-6);
  EXPECT_EQ(map->rules.speed_reward, 0.0);
}

TEST(Dimensions, BottleneckNeck) {
  auto map = BuildBottleneck();
  const RoadNetwork& net = map->net;
  for (const SpawnRoad& s : map->spawn_roads) {
    EXPECT_EQ(net.road(s.road).lanes.size(), 4u);
    const auto route = net.ShortestRoute(s.road, s.destinations.at(0));
    EXPECT_NEAR(RouteLength(net, route), 170.0, 1e-6);  // from x = 10 (or 180) to 180 (10)
    int one_lane = 0;
    for (int r : route) {
      if (net.road(r).lanes.size() != 1) continue;
      // The merge's straight lane, the neck and the split's: 20 m each, with a continuous
      // yellow centre line (MetaDrive 0.2.5).
      const Lane& lane = net.lane(net.road(r).lanes[0]);
      EXPECT_NEAR(lane.shape.length(), 20.0, 1e-9);
      EXPECT_EQ(lane.left, LineType::kContinuousYellow);
      ++one_lane;
    }
    EXPECT_EQ(one_lane, 3);
  }
  // Lane 3's wave into the neck: two arcs of r = 12.149 (MetaDrive's Merge block).
  const LaneShape& wave = net.lane(net.road(RoadByName(*map, "merge_wave3a_eb")).lanes[0]).shape;
  EXPECT_NEAR(wave.radius(), 12.149, 1e-3);
  EXPECT_NEAR(wave.end().x, 70.0, 1e-6);
  EXPECT_NEAR(wave.end().y, -5.25, 1e-6);
}

TEST(Dimensions, ParkingLotSpaces) {
  auto map = BuildParkingLot();
  const RoadNetwork& net = map->net;
  ASSERT_EQ(map->spaces.size(), 8u);
  std::set<int> roads;
  for (const ParkingSpace& s : map->spaces) {
    const Lane& lane = net.lane(net.road(s.road).lanes[0]);
    EXPECT_NEAR(lane.shape.length(), 8.0, 1e-9);  // 8 m deep
    EXPECT_EQ(lane.width, 3.5);                   // 3.5 m wide
    EXPECT_NEAR(net.SuccessFromS(s.road), 3.0, 1e-9);
    roads.insert(s.road);
  }
  EXPECT_EQ(roads.size(), 8u);
  EXPECT_TRUE(map->rules.allow_reverse);
  EXPECT_FALSE(map->rules.white_lines_are_limits);
  EXPECT_TRUE(map->rules.yellow_lines_are_limits);
}

// Tollgate: a car on the toll block's lane 0 at a constant speed.
struct TollRun {
  int steps_in_toll = 0;
  Event event = Event::kNone;
  float reward_inside = 0;
  bool flag_in_toll = false, flag_satisfied_inside = false;
};
TollRun DriveThroughToll(double speed) {
  auto env = MakeEnv("tollgate", 1, /*respawn=*/false);
  const ScenarioMap& map = env->map();
  const int toll = map.rules.toll_roads[0];
  PlacedVehicle p{map.net.road(toll).lanes[0],       0.5, 0, speed, 0,
                  map.spawn_roads[0].destinations[0]};
  EXPECT_TRUE(env->ResetWith(1, {&p, 1}).ok());
  const float hold = HoldSpeedThrottle(env->vehicle_params(), speed);
  TollRun run;
  const int obs_dim = env->obs_dim();
  for (int t = 0; t < 60 && !env->agent_ids().empty(); ++t) {
    const float a[2] = {0, hold};
    const StepBatch& b = env->Step(a);
    const Vehicle* v = env->FindVehicle(b.ids[0]);
    if (v && v->route[v->route_index] == toll) {
      run.reward_inside = b.reward[0];
      run.flag_in_toll = b.obs[obs_dim - 2] == 1.0f;
      run.flag_satisfied_inside |= b.obs[obs_dim - 1] == 1.0f;
    }
    run.steps_in_toll = v ? v->toll_steps : run.steps_in_toll;
    if (b.info[0].event != Event::kNone) {
      run.event = b.info[0].event;
      break;
    }
  }
  return run;
}

TEST(Tollgate, LeavingBeforeThreeSecondsIsAFailure) {
  const TollRun run = DriveThroughToll(5.0);  // 9.5 m in about 1.9 s
  EXPECT_EQ(run.event, Event::kOutOfRoad);
  EXPECT_LT(run.steps_in_toll, 30);
  EXPECT_GE(run.steps_in_toll, 18);
  EXPECT_TRUE(run.flag_in_toll);
  EXPECT_FALSE(run.flag_satisfied_inside);
  // Inside, above 3 km/h: -0.5 x v_kmh / 80 replaces the progress reward (docs/spec.md 1.4).
  EXPECT_NEAR(run.reward_inside, -0.5 * 18.0 / 80.0, 1e-4);
}

TEST(Tollgate, ThreeSecondsInsidePasses) {
  const TollRun run = DriveThroughToll(2.7);  // 9.5 m in about 3.5 s
  EXPECT_EQ(run.event, Event::kNone);
  EXPECT_GE(run.steps_in_toll, 30);
  EXPECT_TRUE(run.flag_satisfied_inside);
}

// Steers gently left for `steps` steps from lane 0 of `lane`; returns the first event.
Event DriftLeft(const std::string& scenario, int lane, int destination, double s, int steps) {
  auto env = MakeEnv(scenario, 1, /*respawn=*/false);
  PlacedVehicle p{lane, s, 0, 4.0, 0, destination};
  EXPECT_TRUE(env->ResetWith(1, {&p, 1}).ok());
  const float hold = HoldSpeedThrottle(env->vehicle_params(), 4.0);
  for (int t = 0; t < steps && !env->agent_ids().empty(); ++t) {
    const float a[2] = {t < 8 ? 0.25f : -0.1f, hold};
    const StepBatch& b = env->Step(a);
    if (b.info[0].event != Event::kNone) return b.info[0].event;
  }
  return Event::kNone;
}

TEST(OutOfRoad, BottleneckCentreLineIsSolidThroughTheNeck) {
  // MetaDrive 0.2.5 (cross_yellow_line_done): crossing the centre line ends the agent on
  // the 4-lane road and in the neck alike.
  auto env = MakeEnv("bottleneck");
  const RoadNetwork& net = env->map().net;
  const SpawnRoad& sr = env->map().spawn_roads[0];
  const int neck = RoadByName(env->map(), "neck_eb");
  EXPECT_EQ(DriftLeft("bottleneck", net.road(sr.road).lanes[0], sr.destinations[0], 20, 20),
            Event::kOutOfRoad);
  EXPECT_EQ(DriftLeft("bottleneck", net.road(neck).lanes[0], sr.destinations[0], 2, 12),
            Event::kOutOfRoad);
}

TEST(OutOfRoad, ParkingLotYellowLinesAreLimits) {
  // MetaDrive's Parking Lot lets cars cross white lines, not yellow ones: drifting left
  // over the entry road's centre line ends the agent, as it does on the Roundabout.
  auto env = MakeEnv("parkinglot");
  const RoadNetwork& net = env->map().net;
  const int entry = testing::RoadByName(*env, "entry_in");
  const int dest = env->map().spaces[0].road;
  EXPECT_EQ(net.lane(net.road(entry).lanes[0]).left, LineType::kContinuousYellow);
  EXPECT_EQ(DriftLeft("parkinglot", net.road(entry).lanes[0], dest, 3, 12), Event::kOutOfRoad);
  auto ra = MakeEnv("roundabout");
  EXPECT_EQ(
      DriftLeft("roundabout", ra->map().net.road(testing::RoadByName(*ra, "arm0_in")).lanes[0],
                testing::RoadByName(*ra, "arm2_out"), 10, 12),
      Event::kOutOfRoad);
}

TEST(OutOfRoad, LeavingTheSurfaceEndsTheAgent) {
  // From the ring's outer lane where the bends attach (no edge line there) straight out
  // into the island between the entry and exit bends, on copo's exact arc surfaces
  // (env.lane_surface_exact_arcs; MetaDrive's chord boxes: reference_lane_test.cc).
  proto::EnvConfig config;
  config.set_scenario("roundabout");
  config.set_num_agents(1);
  config.set_respawn(false);
  config.set_dynamics(proto::EnvConfig::KINEMATIC);
  config.set_lane_surface_exact_arcs(true);
  auto env = std::move(MultiAgentEnv::Create(config).value());
  const int pass = testing::RoadByName(*env, "arm0_ring_link");
  const int outer = env->map().net.road(pass).lanes[1];
  const double half = env->map().net.lane(outer).shape.length() / 2;  // on the arm's axis
  PlacedVehicle p{outer, half, 0, 6, -M_PI / 2, testing::RoadByName(*env, "arm2_out")};
  ASSERT_TRUE(env->ResetWith(1, {&p, 1}).ok());
  const float a[2] = {0, 0.2f};
  Event e = Event::kNone;
  for (int t = 0; t < 20 && e == Event::kNone; ++t) e = env->Step(a).info[0].event;
  EXPECT_EQ(e, Event::kOutOfRoad);
  ASSERT_EQ(env->vehicles().size(), 1u);
  EXPECT_FALSE(env->vehicles()[0].hit_line);  // it was the surface test, not a line
  EXPECT_FALSE(env->map().net.OnSurface(env->vehicles()[0].state.pos));
}

TEST(Success, AtTheDestinationEndTheAgentIsRemovedAtOnce) {
  auto env = MakeEnv("roundabout", 1, /*respawn=*/false);
  const int out = testing::RoadByName(*env, "arm1_out");
  PlacedVehicle p{env->map().net.road(out).lanes[0],    50, 0, 10, 0,
                  testing::RoadByName(*env, "arm1_out")};
  ASSERT_TRUE(env->ResetWith(1, {&p, 1}).ok());
  // It reaches its destination's success zone first: success, removed at once.
  const float a[2] = {0, 0.2f};
  Event e = Event::kNone;
  for (int t = 0; t < 20 && e == Event::kNone; ++t) e = env->Step(a).info[0].event;
  EXPECT_EQ(e, Event::kSuccess);
  EXPECT_TRUE(env->vehicles().empty());
}

}  // namespace
}  // namespace copo::sim
