// Roundabout (docs/spec.md 1.4): MetaDrive 0.2.5's MultiAgentRoundaboutEnv map
// (envs/marl_envs/marl_inout_roundabout.py MARoundaboutMap: a FirstPGBlock of 2 lanes and a
// Roundabout block with exit radius 10, inner radius 30, angle 70 and 60 m exits), in this
// simulator's frame (MetaDrive's mirrored: x, -y).
//
// MetaDrive builds the ring from the first block's end as a chain of tangent arcs, and so
// do we (component/pgblock/roundabout.py _create_circular_part), following the outer lane:
//   entry bend   right turn, radius 10, 70 deg        (lane 0: 13.5)
//   ring         left turn, radius 40.5, 50 deg        (lane 0: 37)    merge -> diverge
//   exit bend    right turn, radius 10, 70 deg, onto the next arm's outbound road
//   ring         left turn, radius 15.25 / cos 70 - 10 = 34.588, 40 deg (lane 0: 31.088)
//                                                                      diverge -> next merge
// so the ring is eight arcs, not a circle. The four parts are the first one turned by
// 90 deg steps about the centre C = (105.4325, 1.75). Arm k points from C along k x 90 deg;
// arm 2 (west) is the first block: 50 m into the ring after a 10 m entrance road, and its
// outbound road ends at x = 10 (as in the Intersection).
#include <cmath>

#include "sim/scenario.h"
#include "sim/scenarios/four_arm.h"

namespace copo::sim {
std::unique_ptr<ScenarioMap> BuildRoundabout(const MapOptions& /*options: none concern it*/) {
  auto map = std::make_unique<ScenarioMap>();
  map->name = "roundabout";
  map->default_agents = 40;
  RoadNetwork& net = map->net;

  constexpr double kArmLength = 60.0;  // Roundabout.EXIT_PART_LENGTH
  constexpr double kEntrance = 10.0;   // FirstPGBlock.ENTRANCE_LENGTH
  constexpr int kFirstArm = 2;
  constexpr double kBendRadius = 10.0;               // exit_radius, outer lane
  const double kBendAngle = Deg(70);                 // angle
  const double ring_radius = 30.0 + 3 * kLaneWidth;  // inner_radius + (2n - 1) w, outer lane
  const double ring_merge_sweep = 2 * kBendAngle - M_PI / 2;  // 50 deg
  const double ring_link_sweep = M_PI - 2 * kBendAngle;       // 40 deg
  const double link_radius = (1.5 * kLaneWidth + kBendRadius) / std::cos(kBendAngle) - kBendRadius;
  const LineType kNone = LineType::kNone;
  const LineType kYellow = LineType::kContinuousYellow;
  const LineType kBroken = LineType::kBrokenWhite;
  const LineType kEdge = LineType::kContinuousWhite;

  // Part of the first arm, chained along the outer lane from the first block's end
  // (outer lane at (60, -3.5), heading east).
  const Vec2 first_end_outer{60.0, -kLaneWidth};
  const LaneShape entry = LaneShape::ArcFrom(first_end_outer, 0, kBendRadius, -kBendAngle);
  const Vec2 merge = entry.end();
  const double merge_heading = -kBendAngle;
  const LaneShape ring = LaneShape::ArcFrom(merge, merge_heading, ring_radius, ring_merge_sweep);
  const Vec2 diverge = ring.end();
  const double diverge_heading = merge_heading + ring_merge_sweep;
  const LaneShape exit = LaneShape::ArcFrom(diverge, diverge_heading, kBendRadius, -kBendAngle);
  const Vec2 exit_end = exit.end();
  const LaneShape link = LaneShape::ArcFrom(diverge, diverge_heading, link_radius, ring_link_sweep);
  // The exit road's outer lane runs south from exit_end; the centre line is 1.5 w east of it.
  const Vec2 center{exit_end.x + 1.5 * kLaneWidth, kLaneWidth / 2};
  const double mouth = center.x - 60.0;  // arm mouths lie this far from C

  struct Nodes {
    int outer_in, mouth_in, merge, diverge, mouth_out, outer_out, entrance, beyond;
  };
  Nodes nodes[4];
  for (auto& n : nodes)
    n = {net.AddNode(), net.AddNode(), net.AddNode(), net.AddNode(),
         net.AddNode(), net.AddNode(), net.AddNode(), net.AddNode()};

  for (int k = 0; k < 4; ++k) {
    // The first arm's part turned onto arm k about C.
    const double turn = (k - kFirstArm) * M_PI / 2;
    auto place = [&](Vec2 p) { return center + (p - center).Rotated(turn); };
    const Nodes& n = nodes[k];
    const std::string arm = "arm" + std::to_string(k);
    const double length = k == kFirstArm ? kArmLength - kEntrance : kArmLength;
    // Arm k in the first arm's frame: from the west towards C along y = 0 (lane 0).
    const Vec2 axis_mouth{center.x - mouth, center.y};
    auto arm_point = [&](double from_mouth) {
      return place({axis_mouth.x - from_mouth, axis_mouth.y});
    };
    const int in =
        net.AddRoad(n.outer_in, n.mouth_in, arm + "_in",
                    ParallelStraight(arm_point(length), arm_point(0), 2, kYellow, kBroken, true));
    net.AddRoad(n.mouth_out, n.outer_out, arm + "_out",
                ParallelStraight(arm_point(0), arm_point(length), 2, kYellow, kBroken, true));
    if (k == kFirstArm) {
      net.AddRoad(
          n.entrance, n.outer_in, arm + "_entrance",
          ParallelStraight(arm_point(kArmLength), arm_point(length), 2, kYellow, kBroken, true));
      net.AddRoad(
          n.outer_out, n.beyond, arm + "_beyond",
          ParallelStraight(arm_point(length), arm_point(kArmLength), 2, kYellow, kBroken, true));
    }

    // The bends and ring pieces, lane 0 inside the outer lane by one lane width.
    net.AddRoad(
        n.mouth_in, n.merge, arm + "_entry",
        ConcentricArcs(place(entry.center()), kBendRadius + kLaneWidth, entry.start_angle() + turn,
                       -kBendAngle, 2, kNone, kNone, kEdge, true));
    net.AddRoad(
        n.merge, n.diverge, arm + "_ring",
        ConcentricArcs(place(ring.center()), ring_radius - kLaneWidth, ring.start_angle() + turn,
                       ring_merge_sweep, 2, kYellow, kBroken, kEdge, true));
    const Nodes& next = nodes[(k + 1) % 4];
    net.AddRoad(
        n.diverge, next.mouth_out, arm + "_exit",
        ConcentricArcs(place(exit.center()), kBendRadius + kLaneWidth, exit.start_angle() + turn,
                       -kBendAngle, 2, kNone, kNone, kEdge, true));
    net.AddRoad(
        n.diverge, next.merge, arm + "_ring_link",
        ConcentricArcs(place(link.center()), link_radius - kLaneWidth, link.start_angle() + turn,
                       ring_link_sweep, 2, kYellow, kBroken, kBroken, false));

    SpawnRoad spawn;
    spawn.road = in;
    spawn.slots_per_lane = 6;  // floor((exit_length 60 - 10) / 8)
    map->spawn_roads.push_back(spawn);
  }
  net.Finalize();
  // MetaDrive's order of bodies (sim/lane_surfaces.h): the FirstPGBlock's four roads, then
  // Roundabout._create_circular_part for parts p = 0 .. 3 around from the first arm (arm a =
  // 2 + p): its entry bend, ring, exit bend and ring link (the exit bend and the link share
  // their start node), then (p < 3) the exit road and its adverse (inbound) road. Negative
  // roads: the adverse roads, the first block's outbound roads and the last exit bend,
  // which ends on the first block's outbound road.
  OrderFourArmSurfaces(map.get(), kFirstArm, {"entry", "ring", "exit", "ring_link"});
  auto road = [&](int arm, const std::string& what) {
    return net.RoadByName("arm" + std::to_string(arm) + "_" + what);
  };
  net.mutable_road(road((kFirstArm + 3) % 4, "exit")).negative = true;
  // Destinations: any outbound arm, the entry arm included (a full loop).
  for (SpawnRoad& s : map->spawn_roads) {
    for (const Road& r : net.roads())
      if (r.name.size() > 4 && r.name.compare(r.name.size() - 4, 4, "_out") == 0)
        s.destinations.push_back(r.id);
  }
  return map;
}

}  // namespace copo::sim
