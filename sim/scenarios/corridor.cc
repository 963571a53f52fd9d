#include "sim/scenarios/corridor.h"

#include <algorithm>
#include <cmath>

namespace copo::sim {
namespace {

// Distance from the centre line to the centre of `lane` at an end with `lanes` lanes.
double CenterOffset(int lane, int lanes) { return kLaneWidth * (0.5 + std::min(lane, lanes - 1)); }

// Lanes of one section driven from x_from to x_to.
std::vector<LaneSpec> SectionLanes(const CorridorSection& section, double x_from, double x_to,
                                   int lanes_from, int lanes_to) {
  // Right-hand traffic: eastbound lanes lie at y < 0, westbound ones at y > 0.
  const double right_y = x_to > x_from ? -1.0 : 1.0;
  const int n = std::max(lanes_from, lanes_to);
  std::vector<LaneSpec> lanes;
  for (int i = 0; i < n; ++i) {
    Vec2 start = {x_from, right_y * CenterOffset(i, lanes_from)};
    Vec2 end = {x_to, right_y * CenterOffset(i, lanes_to)};
    // A slanted lane's square end leaves a wedge uncovered against the wide end's cross
    // section (the car's centre there would read as off the road); running the lane on by
    // half its width times the slope closes it. Lane successors tolerate the overlap.
    const Vec2 dir = (end - start) * (1.0 / (end - start).Norm());
    const double overrun = kLaneWidth / 2 * std::fabs(dir.y / dir.x);
    if (lanes_to > lanes_from) {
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

}  // namespace

Corridor BuildCorridor(RoadNetwork* net, const std::vector<CorridorSection>& sections) {
  const int n = static_cast<int>(sections.size());
  std::vector<double> x = {0.0};  // section boundaries
  for (const CorridorSection& s : sections) x.push_back(x.back() + s.length);
  // Separate nodes per direction so that no route can turn around.
  std::vector<int> east_nodes, west_nodes;
  for (int i = 0; i <= n; ++i) {
    east_nodes.push_back(net->AddNode());
    west_nodes.push_back(net->AddNode());
  }
  Corridor corridor;
  for (int i = 0; i < n; ++i) {
    const CorridorSection& s = sections[i];
    corridor.eastbound.push_back(
        net->AddRoad(east_nodes[i], east_nodes[i + 1], s.name + "_eb",
                     SectionLanes(s, x[i], x[i + 1], s.lanes_west, s.lanes_east)));
  }
  for (int i = n - 1; i >= 0; --i) {
    const CorridorSection& s = sections[i];
    corridor.westbound.push_back(
        net->AddRoad(west_nodes[i + 1], west_nodes[i], s.name + "_wb",
                     SectionLanes(s, x[i + 1], x[i], s.lanes_east, s.lanes_west)));
  }
  return corridor;
}

}  // namespace copo::sim
