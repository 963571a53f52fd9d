// Intersection (docs/spec.md 1.4): MetaDrive 0.2.5's MultiAgentIntersectionEnv map
// (envs/marl_envs/marl_intersection.py MAIntersectionMap: a FirstPGBlock of 2 lanes and an
// InterSection block of radius 10 with 60 m exits, U-turns on), in this simulator's frame:
// MetaDrive's 2D frame mirrored (x, -y), so its numbers read the same with y negated.
//
// The junction box is 30.5 m square (the straight lanes are 2 r + 3 w long) centred at
// C = (75.25, 1.75). A right turn is centred at the box corner on its right: radius 13.5 in
// lane 0 and 10 in lane 1 (whose edge carries the corner's sidewalk); a left turn at the
// corner on its left: 17 and 20.5. A U-turn is one 2-lane road of semicircles centred on
// the centre line at the box mouth: radius 1.75 (lane 0 -> outbound lane 0) and 5.25.
//
// Arm k points from C along k x 90 deg. Arm 2 (west) is MetaDrive's first block: its road
// into the junction is 50 m long (x = 10 .. 60) after a 10 m entrance road, so its spawn
// slots lie 10 m nearer the junction than on the other arms, and its outbound road ends
// (the destination) at x = 10, with the 10 m road to x = 0 beyond it.
#include <cmath>

#include "sim/scenario.h"
#include "sim/scenarios/four_arm.h"

namespace copo::sim {

std::unique_ptr<ScenarioMap> BuildIntersection(const MapOptions& /*options: none concern it*/) {
  auto map = std::make_unique<ScenarioMap>();
  map->name = "intersection";
  map->default_agents = 30;
  RoadNetwork& net = map->net;

  const Vec2 kCenter{75.25, 1.75};
  constexpr double kArmLength = 60.0;                      // InterSection.EXIT_PART_LENGTH
  constexpr double kEntrance = 10.0;                       // FirstPGBlock.ENTRANCE_LENGTH
  constexpr int kFirstArm = 2;                             // the arm of the first block (west)
  constexpr double kHalfBox = 15.25;                       // (2 x 10 + 3 x 3.5) / 2
  const double right_radius0 = kHalfBox - kLaneWidth / 2;  // 13.5
  const double left_radius0 = kHalfBox + kLaneWidth / 2;   // 17
  const double uturn_radius0 = kLaneWidth / 2;             // 1.75
  const LineType kNone = LineType::kNone;
  const LineType kYellow = LineType::kContinuousYellow;
  const LineType kBroken = LineType::kBrokenWhite;
  const LineType kEdge = LineType::kContinuousWhite;

  struct ArmNodes {
    int outer_in, box_in, box_out, outer_out, entrance, exit_end;
  };
  ArmNodes nodes[4];
  for (ArmNodes& n : nodes) {
    n = {net.AddNode(), net.AddNode(), net.AddNode(), net.AddNode(), net.AddNode(), net.AddNode()};
  }

  // Arm k in its own frame: it points along +x from C; its inbound lanes lie at y > 0
  // (right of the inbound direction), the outbound ones at y < 0.
  int outbound[4];
  for (int k = 0; k < 4; ++k) {
    const double theta = k * M_PI / 2;
    auto rot = [&](Vec2 p) { return kCenter + p.Rotated(theta); };
    const std::string arm = "arm" + std::to_string(k);
    const double length = k == kFirstArm ? kArmLength - kEntrance : kArmLength;
    const int in = net.AddRoad(nodes[k].outer_in, nodes[k].box_in, arm + "_in",
                               ParallelStraight(rot({kHalfBox + length, 0}), rot({kHalfBox, 0}), 2,
                                                kYellow, kBroken, true));
    outbound[k] = net.AddRoad(nodes[k].box_out, nodes[k].outer_out, arm + "_out",
                              ParallelStraight(rot({kHalfBox, 0}), rot({kHalfBox + length, 0}), 2,
                                               kYellow, kBroken, true));
    if (k == kFirstArm) {
      // The first block's entrance (x = 0 .. 10) and its continuation outbound: road
      // surface and lines, on no route.
      const double far = kHalfBox + kArmLength;
      net.AddRoad(
          nodes[k].entrance, nodes[k].outer_in, arm + "_entrance",
          ParallelStraight(rot({far, 0}), rot({kHalfBox + length, 0}), 2, kYellow, kBroken, true));
      net.AddRoad(
          nodes[k].outer_out, nodes[k].exit_end, arm + "_beyond",
          ParallelStraight(rot({kHalfBox + length, 0}), rot({far, 0}), 2, kYellow, kBroken, true));
    }
    SpawnRoad spawn;
    spawn.road = in;
    spawn.slots_per_lane = 6;  // floor((exit_length 60 - 10) / 8)
    map->spawn_roads.push_back(spawn);
  }

  // Connectors from arm k; no lines in the box except the sidewalk corner of right turns.
  for (int k = 0; k < 4; ++k) {
    const double theta = k * M_PI / 2;
    auto rot = [&](Vec2 p) { return kCenter + p.Rotated(theta); };
    const std::string from = "arm" + std::to_string(k);
    const int box_in = nodes[k].box_in;

    net.AddRoad(box_in, nodes[(k + 1) % 4].box_out, from + "_right",
                ConcentricArcs(rot({kHalfBox, kHalfBox}), right_radius0, theta - M_PI / 2,
                               -M_PI / 2, 2, kNone, kNone, kEdge, true));
    net.AddRoad(box_in, nodes[(k + 2) % 4].box_out, from + "_straight",
                ParallelStraight(rot({kHalfBox, 0}), rot({-kHalfBox, 0}), 2, kNone, kNone, false));
    net.AddRoad(box_in, nodes[(k + 3) % 4].box_out, from + "_left",
                ConcentricArcs(rot({kHalfBox, -kHalfBox}), left_radius0, theta + M_PI / 2, M_PI / 2,
                               2, kNone, kNone, kNone, false));
    net.AddRoad(box_in, nodes[k].box_out, from + "_uturn",
                ConcentricArcs(rot({kHalfBox, 0}), uturn_radius0, theta + M_PI / 2, M_PI, 2, kNone,
                               kNone, kNone, false));
  }
  net.Finalize();

  // MetaDrive's order of bodies (sim/lane_surfaces.h): the FirstPGBlock's four roads, then
  // InterSection._try_plug_into_previous_block's: part p enters from arm a = 2 + p (mod 4)
  // and adds its left turn, U-turn, straight and right turn, then (p < 3) the exit road of
  // its right turn and that road's adverse (inbound) road. Negative roads (an end node
  // named with '-'): the adverse roads, the first block's outbound roads, and the four
  // connectors that end on the first block's outbound road.
  OrderFourArmSurfaces(map.get(), kFirstArm, {"left", "uturn", "straight", "right"});
  auto road = [&](int arm, const std::string& what) {
    return net.RoadByName("arm" + std::to_string(arm) + "_" + what);
  };
  net.mutable_road(road(kFirstArm, "uturn")).negative = true;
  net.mutable_road(road((kFirstArm + 1) % 4, "left")).negative = true;
  net.mutable_road(road((kFirstArm + 2) % 4, "straight")).negative = true;
  net.mutable_road(road((kFirstArm + 3) % 4, "right")).negative = true;

  // Any outbound arm is a destination, the one entered included (U-turn).
  for (SpawnRoad& s : map->spawn_roads) s.destinations.assign(outbound, outbound + 4);
  return map;
}

}  // namespace copo::sim
