// MetaDrive 0.2.5's reference lane (Bullet's hit order on lane surfaces), its chord-box
// lane surfaces for out of road, and the negative-road sign flip of the reward, each
// against copo's rule of before (env.reference_lane_nearest, env.lane_surface_exact_arcs,
// env.negative_road_reward_flip), on hand-placed cars.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "sim/lane_surfaces.h"
#include "tests/sim/test_util.h"

namespace copo::sim {
namespace {

using testing::HoldSpeedThrottle;
using testing::LaneOf;
using testing::RoadByName;

std::unique_ptr<MultiAgentEnv> Env(const std::string& scenario,
                                   const std::function<void(proto::EnvConfig*)>& set = {}) {
  proto::EnvConfig c;
  c.set_scenario(scenario);
  c.set_respawn(false);
  c.set_dynamics(proto::EnvConfig::KINEMATIC);
  if (set) set(&c);
  auto env = MultiAgentEnv::Create(c);
  EXPECT_TRUE(env.ok()) << env.status().message();
  return env.ok() ? std::move(env.value()) : nullptr;
}

// The same static world as the env's (num_agents detectors, 40 m).
LaneSurfaceWorld WorldOf(const MultiAgentEnv& env) {
  LaneSurfaceWorld::Options o;
  o.detectors = env.num_agents();
  o.detector_radius = env.lidar_range();
  return LaneSurfaceWorld(env.map(), o);
}

// The first lane of `road` among the hits at p, or -1.
int FirstOfRoad(const RoadNetwork& net, const std::vector<int>& hits, int road) {
  for (int id : hits)
    if (net.lane(id).road == road) return id;
  return -1;
}

// A spot on lane 0 of `road`, 0.3 m either side of its line with lane 1 (both lanes'
// surfaces lie under it), where Bullet lists the far lane of the road first.
struct Spot {
  double s = 0, d = 0;
  int first = -1, nearest = -1;
};
bool FindSplitSpot(const MultiAgentEnv& env, const LaneSurfaceWorld& world, int road, Spot* out) {
  const RoadNetwork& net = env.map().net;
  const Lane& lane0 = net.lane(net.road(road).lanes[0]);
  std::vector<int> hits;
  for (double s = 0.5; s < lane0.shape.length() - 0.5; s += 0.25)
    for (double d : {-1.45, -2.05}) {
      const Vec2 p = lane0.shape.Position(s, d);
      world.Hits(p, &hits);
      const int first = FirstOfRoad(net, hits, road);
      const int nearest = net.NearestLaneOfRoad(road, p).lane;
      if (first >= 0 && first != nearest) {
        *out = {s, d, first, nearest};
        return true;
      }
    }
  return false;
}

const Vehicle& Only(const MultiAgentEnv& env) { return env.vehicles().at(0); }

TEST(ReferenceLane, BulletHitOrderPicksTheLaneAndItsLateral) {
  auto env = Env("intersection");
  auto nearest =
      Env("intersection", [](proto::EnvConfig* c) { c->set_reference_lane_nearest(true); });
  const LaneSurfaceWorld world = WorldOf(*env);
  const int road = RoadByName(*env, "arm0_in");
  Spot spot;
  ASSERT_TRUE(FindSplitSpot(*env, world, road, &spot));
  const PlacedVehicle car{LaneOf(*env, "arm0_in", 0),  spot.s, spot.d, 0, 0,
                          RoadByName(*env, "arm1_out")};
  for (MultiAgentEnv* e : {env.get(), nearest.get()}) {
    ASSERT_TRUE(e->ResetWith(1, {&car, 1}).ok());
    const float stop[2] = {0, 0};
    e->Step(stop);
  }
  // At rest the car stays where it was placed: MetaDrive's lane is the one Bullet lists
  // first, not the nearest, and the lateral observation is taken on it.
  EXPECT_EQ(Only(*env).ref_lane, spot.first);
  EXPECT_EQ(Only(*nearest).ref_lane, spot.nearest);
  double s, d;
  env->map().net.lane(spot.first).shape.LocalCoordinates(Only(*env).state.pos, &s, &d);
  const float lateral = static_cast<float>(std::clamp((-d * 2 / 4.5 + 1) / 2, 0.0, 1.0));
  EXPECT_NEAR(env->last_step().obs[8], lateral, 1e-6);
  EXPECT_GT(std::fabs(env->last_step().obs[8] - nearest->last_step().obs[8]), 0.2);
  EXPECT_GT(env->reference_stats().differ, 0);
}

TEST(ReferenceLane, ProgressIsMeasuredOnTheHitLaneOfARingArc) {
  // On the ring's concentric arcs (radii 37 and 40.5) the progress reward scales with the
  // chosen lane's radius.
  auto env = Env("roundabout");
  auto nearest =
      Env("roundabout", [](proto::EnvConfig* c) { c->set_reference_lane_nearest(true); });
  const LaneSurfaceWorld world = WorldOf(*env);
  const int road = RoadByName(*env, "arm0_ring");
  Spot spot;
  ASSERT_TRUE(FindSplitSpot(*env, world, road, &spot));
  const double v = 6.0;
  const RoadNetwork& net = env->map().net;
  const PlacedVehicle placed{net.road(road).lanes[0],     spot.s, spot.d, v, 0,
                             RoadByName(*env, "arm1_out")};
  double reward[2];
  int k = 0;
  for (MultiAgentEnv* e : {env.get(), nearest.get()}) {
    ASSERT_TRUE(e->ResetWith(1, {&placed, 1}).ok());
    const float act[2] = {0, HoldSpeedThrottle(e->vehicle_params(), v)};
    e->Step(act);
    ASSERT_EQ(e->last_step().info.at(0).event, Event::kNone);
    reward[k++] = e->last_step().reward.at(0);
  }
  const Vec2 start = net.lane(net.road(road).lanes[0]).shape.Position(spot.s, spot.d);
  auto progress = [&](int lane, Vec2 now) {
    double s0, d0, s1, d1;
    net.lane(lane).shape.LocalCoordinates(start, &s0, &d0);
    net.lane(lane).shape.LocalCoordinates(now, &s1, &d1);
    return s1 - s0;
  };
  const Vehicle& a = Only(*env);
  const double speed_term = 0.1 * std::fabs(a.state.speed) * 3.6 / 80;
  EXPECT_EQ(a.ref_lane, FirstOfRoad(
                            net,
                            [&] {
                              std::vector<int> h;
                              world.Hits(a.state.pos, &h);
                              return h;
                            }(),
                            road));
  EXPECT_NEAR(reward[0], progress(a.ref_lane, a.state.pos) + speed_term, 1e-4);
  EXPECT_NEAR(reward[1], progress(Only(*nearest).ref_lane, Only(*nearest).state.pos) + speed_term,
              1e-4);
  EXPECT_GT(std::fabs(reward[0] - reward[1]), 0.02);  // 0.6 m x (40.5 - 37) / 38.75
}

TEST(NegativeRoadRewardFlip, OffTheRouteOnANegativeRoadTheRewardChangesSign) {
  // 16 m into the junction from arm 3, bound left: only the straight-on connector's surface
  // lies under the car, 16 m along it (no checkpoint update), so the current road stays the
  // inbound arm, a negative road: MetaDrive measures the progress there and negates it.
  auto env = Env("intersection");
  auto no_flip =
      Env("intersection", [](proto::EnvConfig* c) { c->set_negative_road_reward_flip(false); });
  auto nearest =
      Env("intersection", [](proto::EnvConfig* c) { c->set_reference_lane_nearest(true); });
  const RoadNetwork& net = env->map().net;
  const int in = RoadByName(*env, "arm3_in");
  ASSERT_TRUE(net.road(in).negative);
  const double v = 5.0;
  const PlacedVehicle car{LaneOf(*env, "arm3_in", 0),  net.RoadLength(in) + 16, 0, v, 0,
                          RoadByName(*env, "arm2_out")};
  float reward[3];
  int k = 0;
  for (MultiAgentEnv* e : {env.get(), no_flip.get(), nearest.get()}) {
    ASSERT_TRUE(e->ResetWith(1, {&car, 1}).ok());
    const float act[2] = {0, HoldSpeedThrottle(e->vehicle_params(), v)};
    e->Step(act);
    ASSERT_EQ(e->last_step().info.at(0).event, Event::kNone) << k;
    reward[k++] = e->last_step().reward.at(0);
  }
  // The first lane Bullet lists there that points within 90 deg belongs to neither the
  // arm nor the left turn.
  const Vehicle& a = Only(*env);
  for (int r : a.route) EXPECT_NE(net.lane(a.ref_lane).road, r);
  EXPECT_EQ(a.route_index, 0);
  EXPECT_EQ(a.reward_sign, -1);
  const double speed_term = 0.1 * v * 3.6 / 80;
  EXPECT_NEAR(reward[0], -(0.5 + speed_term), 1e-3);  // 0.5 m of progress on the arm, negated
  EXPECT_NEAR(reward[1], 0.5 + speed_term, 1e-3);
  EXPECT_GT(reward[2], 0);
}

TEST(LaneSurfaces, ChordBoxesDecideOutOfRoadOnArcs) {
  // Somewhere beside or past an arc MetaDrive's chord boxes and the exact arc (0.05 m end
  // margins) disagree; a car at rest there is out of road under one rule only. (On the
  // Roundabout's islands between the bends; the Intersection's junction is covered by
  // other connectors wherever its arcs' two shapes differ.)
  for (const char* scenario : {"roundabout"}) {
    auto chords = Env(scenario);
    auto exact = Env(scenario, [](proto::EnvConfig* c) { c->set_lane_surface_exact_arcs(true); });
    const LaneSurfaceWorld world = WorldOf(*chords);
    const RoadNetwork& net = chords->map().net;
    std::vector<int> hits;
    int tried = 0, differing = 0;
    for (const Lane& lane : net.lanes()) {
      if (!lane.shape.is_arc()) continue;
      const double len = lane.shape.length();
      for (double s = -2; s <= len + 2 && tried < 40; s += 0.25)
        for (double d = -3; d <= 3 && tried < 40; d += 0.25) {
          const Vec2 p = lane.shape.Position(s, d);
          world.Hits(p, &hits);
          const bool on_chords = !hits.empty(), on_exact = net.OnSurface(p);
          if (on_chords == on_exact) continue;
          ++tried;
          const PlacedVehicle car{lane.id, s, d, 0, 0, lane.road};
          Event ev[2];
          int k = 0;
          for (MultiAgentEnv* e : {chords.get(), exact.get()}) {
            ASSERT_TRUE(e->ResetWith(1, {&car, 1}).ok());
            const float stop[2] = {0, 0};
            e->Step(stop);
            ev[k++] = e->last_step().info.at(0).event;
          }
          if (ev[0] == ev[1]) continue;  // a line or sidewalk decided it under both rules
          ++differing;
          EXPECT_EQ(ev[0] == Event::kOutOfRoad, !on_chords) << scenario << " lane " << lane.id;
          EXPECT_EQ(ev[1] == Event::kOutOfRoad, !on_exact) << scenario << " lane " << lane.id;
        }
    }
    EXPECT_GT(differing, 0) << scenario;
  }
}

TEST(LaneSurfaces, WorldHoldsEveryBodyOfTheMap) {
  auto env = Env("roundabout");
  LaneSurfaceWorld::Options o;
  const LaneSurfaceWorld bare(env->map(), o);
  const LaneSurfaceWorld world = WorldOf(*env);
  EXPECT_EQ(world.num_bodies(), bare.num_bodies() + env->num_agents());
  // A point on the middle of a lane finds that lane; a point far from the roads none.
  std::vector<int> hits;
  const int lane = LaneOf(*env, "arm0_in", 1);
  world.Hits(env->map().net.lane(lane).shape.Position(20, 0), &hits);
  EXPECT_EQ(hits, std::vector<int>{lane});
  world.Hits({-500, -500}, &hits);
  EXPECT_TRUE(hits.empty());
}

TEST(LaneSurfaces, TreeOrderIsBulletsRayTestOrder) {
  // Hits reads the order from the tree once; Bullet's own rayTest lists the same lanes in
  // the same order, on points along and across every lane of every map.
  for (const std::string& scenario : ScenarioNames()) {
    auto env = Env(scenario);
    const LaneSurfaceWorld world = WorldOf(*env);
    std::vector<int> a, b;
    int multi = 0;
    for (const Lane& lane : env->map().net.lanes())
      for (double s = 0.3; s < lane.shape.length(); s += 1.7)
        for (double d : {-2.05, -1.45, -0.3, 0.7, 1.45, 2.05}) {
          const Vec2 p = lane.shape.Position(s, d);
          world.Hits(p, &a);
          world.HitsByRayTest(p, &b);
          ASSERT_EQ(a, b) << scenario << " at (" << p.x << ", " << p.y << ")";
          if (a.size() > 1) ++multi;
        }
    EXPECT_GT(multi, 20) << scenario;
  }
}

}  // namespace
}  // namespace copo::sim
