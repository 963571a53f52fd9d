// Intersection (SPEC 1.4): an unsignalised 4-way junction of 60 m arms with 2 lanes per
// direction, centred at the origin.
//
// The junction box has half size h = 15.25 so that a right turn, centred at the box corner
// on its right, has radius h - 1.75 = 13.5 in lane 0 and 10 in lane 1, and a left turn,
// centred at the box corner on its left where it enters, has h + 1.75 = 17 in lane 0 and
// 20.5 in lane 1. A U-turn leads from inbound lane 0 (1.75 m off the axis) to outbound
// lane 1 (5.25 m off on the other side): a semicircle of radius 3.5, entered after a short
// straight so that the car is inside the box before it turns (its own minimum turning
// radius is about 3.3 m).
#include <cmath>

#include "sim/scenario.h"

namespace copo::sim {

std::unique_ptr<ScenarioMap> BuildIntersection() {
  auto map = std::make_unique<ScenarioMap>();
  map->name = "intersection";
  map->default_agents = 30;
  RoadNetwork& net = map->net;

  constexpr double kArmLength = 60.0;
  constexpr double kHalfBox = 15.25;
  constexpr double kUturnLead = 9.0;  // straight into the box before the U-turn
  constexpr double kUturnRadius = kLaneWidth;
  const double right_radius0 = kHalfBox - kLaneWidth / 2;  // 13.5
  const double left_radius0 = kHalfBox + kLaneWidth / 2;   // 17
  const LineType kNone = LineType::kNone;
  const LineType kYellow = LineType::kContinuousYellow;
  const LineType kBroken = LineType::kBrokenWhite;
  const LineType kEdge = LineType::kContinuousWhite;

  struct ArmNodes {
    int outer_in, box_in, box_out, outer_out, uturn_a, uturn_b;
  };
  ArmNodes nodes[4];
  for (ArmNodes& n : nodes) {
    n = {net.AddNode(), net.AddNode(), net.AddNode(), net.AddNode(), net.AddNode(), net.AddNode()};
  }

  // Arm k points along angle k * 90 deg; its inbound lanes lie to the left of the arm axis
  // seen from the centre, the outbound ones to the right.
  int outbound[4];
  for (int k = 0; k < 4; ++k) {
    const double theta = k * M_PI / 2;
    auto rot = [theta](Vec2 p) { return p.Rotated(theta); };
    const std::string arm = "arm" + std::to_string(k);
    const int in = net.AddRoad(nodes[k].outer_in, nodes[k].box_in, arm + "_in",
                               ParallelStraight(rot({kHalfBox + kArmLength, 0}), rot({kHalfBox, 0}),
                                                2, kYellow, kBroken, true));
    outbound[k] = net.AddRoad(nodes[k].box_out, nodes[k].outer_out, arm + "_out",
                              ParallelStraight(rot({kHalfBox, 0}), rot({kHalfBox + kArmLength, 0}),
                                               2, kYellow, kBroken, true));
    SpawnRoad spawn;
    spawn.road = in;
    spawn.slots_per_lane = 6;
    map->spawn_roads.push_back(spawn);
  }

  // Connectors from arm k; no lines cross the box except the sidewalk corner of right turns.
  for (int k = 0; k < 4; ++k) {
    const double theta = k * M_PI / 2;
    auto rot = [theta](Vec2 p) { return p.Rotated(theta); };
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

    // U-turn: lead in on lane 0's line, semicircle, lead out on outbound lane 1's line.
    const double in_y = kLaneWidth / 2;
    const double out_y = in_y - 2 * kUturnRadius;
    const double turn_x = kHalfBox - kUturnLead;
    LaneSpec lead_in, half_circle, lead_out;
    lead_in.shape = LaneShape::Straight(rot({kHalfBox, in_y}), rot({turn_x, in_y}));
    half_circle.shape =
        LaneShape::Arc(rot({turn_x, in_y - kUturnRadius}), kUturnRadius, theta + M_PI / 2, M_PI);
    lead_out.shape = LaneShape::Straight(rot({turn_x, out_y}), rot({kHalfBox, out_y}));
    net.AddRoad(box_in, nodes[k].uturn_a, from + "_uturn_in", {lead_in});
    net.AddRoad(nodes[k].uturn_a, nodes[k].uturn_b, from + "_uturn", {half_circle});
    net.AddRoad(nodes[k].uturn_b, nodes[k].box_out, from + "_uturn_out", {lead_out});
  }
  net.Finalize();

  // Any outbound arm is a destination, the one entered included (U-turn).
  for (SpawnRoad& s : map->spawn_roads) s.destinations.assign(outbound, outbound + 4);
  return map;
}

}  // namespace copo::sim
