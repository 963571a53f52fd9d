#include "sim/scenarios/corridor.h"

#include <algorithm>
#include <cmath>

namespace copo::sim {
namespace {

// Distance from the centre line to the centre of `lane` at an end with `lanes` lanes.
double CenterOffset(int lane, int lanes) { return kLaneWidth * (0.5 + std::min(lane, lanes - 1)); }

// Lanes of one section for a car driving along +x from u0 to u1, in a frame where the
// centre line is y = 0 and the lanes lie at y < 0 (right-hand traffic).
std::vector<LaneSpec> SectionLanes(const CorridorSection& section, double u0, double u1) {
  const int n = std::max(section.lanes_in, section.lanes_out);
  std::vector<LaneSpec> lanes;
  for (int i = 0; i < n; ++i) {
    Vec2 start = {u0, -CenterOffset(i, section.lanes_in)};
    Vec2 end = {u1, -CenterOffset(i, section.lanes_out)};
    // A slanted lane's square end leaves a wedge uncovered against the wide end's cross
    // section (a car's centre there would read as off the road); running the lane on by
    // half its width times the slope closes it. Lane successors tolerate the overlap.
    const Vec2 dir = (end - start) * (1.0 / (end - start).Norm());
    const double overrun = kLaneWidth / 2 * std::fabs(dir.y / dir.x);
    if (section.lanes_out > section.lanes_in) {
      end = end + dir * overrun;
    } else {
      start = start - dir * overrun;
    }
    LaneSpec spec;
    spec.shape = LaneShape::Straight(start, end);
    const bool outer = i == n - 1;
    spec.left = i == 0 ? section.center : section.separator;
    spec.right = outer ? LineType::kContinuousWhite : section.separator;
    spec.curb_right = outer;
    lanes.push_back(spec);
  }
  return lanes;
}

// `lanes` turned by 180 degrees about (length / 2, 0).
std::vector<LaneSpec> TurnedAround(std::vector<LaneSpec> lanes, double length) {
  auto turn = [length](Vec2 p) { return Vec2{length - p.x, -p.y}; };
  for (LaneSpec& spec : lanes)
    spec.shape = LaneShape::Straight(turn(spec.shape.start()), turn(spec.shape.end()));
  return lanes;
}

}  // namespace

Corridor BuildCorridor(RoadNetwork* net, const std::vector<CorridorSection>& sections) {
  double length = 0;
  for (const CorridorSection& s : sections) length += s.length;
  // Separate nodes per direction, so that no route turns around.
  int east_node = net->AddNode(), west_node = net->AddNode();
  Corridor corridor;
  double u = 0;
  for (const CorridorSection& s : sections) {
    const std::vector<LaneSpec> lanes = SectionLanes(s, u, u + s.length);
    const int east_next = net->AddNode(), west_next = net->AddNode();
    corridor.eastbound.push_back(net->AddRoad(east_node, east_next, s.name + "_eb", lanes));
    corridor.westbound.push_back(
        net->AddRoad(west_node, west_next, s.name + "_wb", TurnedAround(lanes, length)));
    east_node = east_next;
    west_node = west_next;
    u += s.length;
  }
  return corridor;
}

}  // namespace copo::sim
