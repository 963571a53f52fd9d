// Roundabout (SPEC 1.4): four 60 m arms with 2 lanes per direction into a 2-lane ring
// (outer lane centre 38 m from the centre), joined by entry and exit bends of radius 10 m.
//
// Each bend is tangent to its ring lane: a right bend of radius r around C touches the
// ring circle of radius R from outside when |C| = R + r. With the outer lanes (r = 10,
// R = 38) that puts C at distance 48 and, for the arm lane 5.25 m off the arm axis, at
// angle alpha = asin((5.25 + 10) / 48); the inner lanes (r = 13.5, R = 34.5) share C.
#include <cmath>

#include "sim/scenario.h"

namespace copo::sim {

std::unique_ptr<ScenarioMap> BuildRoundabout() {
  auto map = std::make_unique<ScenarioMap>();
  map->name = "roundabout";
  map->default_agents = 40;
  RoadNetwork& net = map->net;

  constexpr double kArmLength = 60.0;
  constexpr double kBendRadius = 10.0;
  constexpr double kRingOuter = 38.0;                     // centre of ring lane 1
  constexpr double kRingInner = kRingOuter - kLaneWidth;  // centre of ring lane 0
  const double c_dist = kRingOuter + kBendRadius;         // |C|
  const double c_off = 1.5 * kLaneWidth + kBendRadius;    // C's offset from the arm axis
  const double alpha = std::asin(c_off / c_dist);
  const double c_x = c_dist * std::cos(alpha);  // where arms meet the bends
  const double bend_sweep = M_PI / 2 - alpha;

  struct ArmNodes {
    int outer_in, bend_in, exit, merge, arm_out, outer_out;
  };
  ArmNodes nodes[4];
  for (auto& n : nodes) {
    n = {net.AddNode(), net.AddNode(), net.AddNode(), net.AddNode(), net.AddNode(), net.AddNode()};
  }
  const LineType kYellow = LineType::kContinuousYellow;
  const LineType kBroken = LineType::kBrokenWhite;
  const LineType kEdge = LineType::kContinuousWhite;

  for (int k = 0; k < 4; ++k) {
    const double theta = k * M_PI / 2;
    auto rot = [theta](Vec2 p) { return p.Rotated(theta); };
    const ArmNodes& n = nodes[k];
    const std::string arm = "arm" + std::to_string(k);

    // Inbound arm towards the centre; its lanes lie left of the arm axis seen from outside.
    const int in = net.AddRoad(
        n.outer_in, n.bend_in, arm + "_in",
        ParallelStraight(rot({c_x + kArmLength, 0}), rot({c_x, 0}), 2, kYellow, kBroken, true));
    // Entry bend: a right turn onto the ring, centre on the inbound side.
    auto entry = ConcentricArcs(rot({c_x, c_off}), kBendRadius + kLaneWidth, theta - M_PI / 2,
                                -bend_sweep, 2, LineType::kNone, kBroken, kEdge, true);
    net.AddRoad(n.bend_in, n.merge, arm + "_entry", entry);
    // Exit bend: a right turn off the ring, mirror image on the outbound side.
    auto exit = ConcentricArcs(rot({c_x, -c_off}), kBendRadius + kLaneWidth, theta + M_PI - alpha,
                               -bend_sweep, 2, LineType::kNone, kBroken, kEdge, true);
    net.AddRoad(n.exit, n.arm_out, arm + "_exit", exit);
    const int out = net.AddRoad(
        n.arm_out, n.outer_out, arm + "_out",
        ParallelStraight(rot({c_x, 0}), rot({c_x + kArmLength, 0}), 2, kYellow, kBroken, true));

    // Ring pieces, counter-clockwise: the stretch passing this arm (bends attach on its
    // outside, so no outer edge there) and the stretch to the next arm.
    auto pass = ConcentricArcs({0, 0}, kRingInner, theta - alpha, 2 * alpha, 2, kEdge, kBroken,
                               LineType::kNone, false);
    pass[0].curb_left = true;
    net.AddRoad(n.exit, n.merge, arm + "_ring_pass", pass);
    auto between = ConcentricArcs({0, 0}, kRingInner, theta + alpha, M_PI / 2 - 2 * alpha, 2, kEdge,
                                  kBroken, kEdge, true);
    between[0].curb_left = true;
    net.AddRoad(n.merge, nodes[(k + 1) % 4].exit, arm + "_ring", between);

    SpawnRoad spawn;
    spawn.road = in;
    spawn.slots_per_lane = 6;
    map->spawn_roads.push_back(spawn);
    (void)out;
  }
  net.Finalize();
  // Destinations: any outbound arm, the entry arm included (a full loop).
  for (SpawnRoad& s : map->spawn_roads) {
    for (const Road& r : net.roads())
      if (r.name.size() > 4 && r.name.compare(r.name.size() - 4, 4, "_out") == 0)
        s.destinations.push_back(r.id);
  }
  return map;
}

}  // namespace copo::sim
