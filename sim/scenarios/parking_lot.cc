// Parking Lot (SPEC 1.4): a 20 m entry road along +x leads into an aisle with 4 parking
// spaces on each side (3.5 m wide, 8 m deep), which ends in a T-junction with two 10 m exits
// going +y and -y. One lane per direction everywhere.
//
// Every space is reached from both aisle lanes: from the near lane by a right bend of
// radius 4 and from the far lane, across the centre line, by a left bend of radius
// 4 + 3.5 = 7.5. Both bends end 5.75 m off the aisle axis, 2.25 m inside the space, so they
// end at the same point and so do the two bends leaving it. Because the far radius exceeds
// the near one by the space pitch, the far bend of one space starts where the near bend of
// its neighbour does, which keeps the aisle pieces between attachment points few. Entering
// from the far lane is what lets cars from the T-junction reach the spaces on the south
// side and cars from the entry road those on the north side.
#include <algorithm>
#include <cmath>

#include "sim/scenario.h"

namespace copo::sim {

std::unique_ptr<ScenarioMap> BuildParkingLot() {
  auto map = std::make_unique<ScenarioMap>();
  map->name = "parkinglot";
  map->default_agents = 10;
  map->rules.allow_reverse = true;
  map->rules.white_lines_are_limits = false;
  RoadNetwork& net = map->net;

  constexpr double kEntryLength = 20.0;
  constexpr double kExitLength = 10.0;
  constexpr int kSpacesPerSide = 4;
  constexpr double kSpaceWidth = 3.5;
  constexpr double kSpaceDepth = 8.0;
  constexpr double kMouth = kLaneWidth;  // |y| of the aisle edges, where the spaces open
  constexpr double kNearRadius = 4.0;
  constexpr double kFarRadius = kNearRadius + kSpaceWidth;
  constexpr double kTurnDepth = kLaneWidth / 2 + kNearRadius;  // |y| where bends meet spaces
  constexpr double kSuccessDepth = 3.0;                        // SPEC 1.4
  // The aisle just holds the far bends of the outer spaces.
  constexpr double kAisleStart = kEntryLength;
  constexpr double kFirstSpaceX = kAisleStart + kFarRadius;  // centre line of the first space
  constexpr double kLastSpaceX = kFirstSpaceX + (kSpacesPerSide - 1) * kSpaceWidth;
  constexpr double kAisleEnd = kLastSpaceX + kFarRadius;
  // T-junction box: its right turns have radius kNearRadius as well.
  constexpr double kJunctionHalf = kNearRadius + kLaneWidth / 2;
  constexpr double kJunctionX = kAisleEnd + kJunctionHalf;
  const LineType kNone = LineType::kNone;
  const LineType kYellow = LineType::kContinuousYellow;
  const LineType kSide = LineType::kContinuousWhite;

  // Aisle pieces run between the points where bends leave or join the aisle.
  std::vector<double> aisle_x = {kAisleStart, kAisleEnd};
  for (int k = 0; k < kSpacesPerSide; ++k) {
    for (double offset : {-kFarRadius, -kNearRadius, kNearRadius, kFarRadius}) {
      aisle_x.push_back(kFirstSpaceX + k * kSpaceWidth + offset);
    }
  }
  std::sort(aisle_x.begin(), aisle_x.end());
  aisle_x.erase(std::unique(aisle_x.begin(), aisle_x.end(),
                            [](double a, double b) { return std::fabs(a - b) < 1e-6; }),
                aisle_x.end());
  // Nodes along each aisle lane; heading +1 is the eastbound lane (y < 0), -1 the westbound.
  std::vector<int> east_nodes, west_nodes;
  for (size_t i = 0; i < aisle_x.size(); ++i) {
    east_nodes.push_back(net.AddNode());
    west_nodes.push_back(net.AddNode());
  }
  auto aisle_node = [&](int heading, double x) {
    const auto it = std::find_if(aisle_x.begin(), aisle_x.end(),
                                 [x](double a) { return std::fabs(a - x) < 1e-6; });
    const size_t i = it - aisle_x.begin();
    return heading > 0 ? east_nodes[i] : west_nodes[i];
  };

  // Entry road and aisle.
  const int entry_start = net.AddNode(), entry_end = net.AddNode();
  const int entry_in =
      net.AddRoad(entry_start, east_nodes.front(), "entry_in",
                  ParallelStraight({0, 0}, {kAisleStart, 0}, 1, kYellow, kNone, true));
  const int entry_out =
      net.AddRoad(west_nodes.front(), entry_end, "entry_out",
                  ParallelStraight({kAisleStart, 0}, {0, 0}, 1, kYellow, kNone, true));
  // The aisle's edges and curbs stop where the near bends of the end spaces leave it: the
  // inner side of a radius-4 bend sweeps past the space's side near the mouth.
  const double open_from = kFirstSpaceX - kNearRadius, open_to = kLastSpaceX + kNearRadius;
  for (size_t i = 0; i + 1 < aisle_x.size(); ++i) {
    const double x0 = aisle_x[i], x1 = aisle_x[i + 1];
    const bool edge = x1 <= open_from + 1e-6 || x0 >= open_to - 1e-6;
    const std::string name = "aisle" + std::to_string(i);
    net.AddRoad(east_nodes[i], east_nodes[i + 1], name + "_eb",
                ParallelStraight({x0, 0}, {x1, 0}, 1, LineType::kBrokenYellow, kNone, edge));
    net.AddRoad(west_nodes[i + 1], west_nodes[i], name + "_wb",
                ParallelStraight({x1, 0}, {x0, 0}, 1, LineType::kBrokenYellow, kNone, edge));
  }

  // T-junction at the aisle's end: exits along x = kJunctionX, out of a box that reaches
  // kJunctionHalf from the aisle axis.
  const int north_out_start = net.AddNode(), north_out_end = net.AddNode();
  const int north_in_start = net.AddNode(), north_in_end = net.AddNode();
  const int south_out_start = net.AddNode(), south_out_end = net.AddNode();
  const int south_in_start = net.AddNode(), south_in_end = net.AddNode();
  const Vec2 north_mouth = {kJunctionX, kJunctionHalf},
             north_end = {kJunctionX, kJunctionHalf + kExitLength};
  const Vec2 south_mouth = {kJunctionX, -kJunctionHalf},
             south_end = {kJunctionX, -kJunctionHalf - kExitLength};
  const int north_out =
      net.AddRoad(north_out_start, north_out_end, "north_exit_out",
                  ParallelStraight(north_mouth, north_end, 1, kYellow, kNone, true));
  const int north_in =
      net.AddRoad(north_in_start, north_in_end, "north_exit_in",
                  ParallelStraight(north_end, north_mouth, 1, kYellow, kNone, true));
  const int south_out =
      net.AddRoad(south_out_start, south_out_end, "south_exit_out",
                  ParallelStraight(south_mouth, south_end, 1, kYellow, kNone, true));
  const int south_in =
      net.AddRoad(south_in_start, south_in_end, "south_exit_in",
                  ParallelStraight(south_end, south_mouth, 1, kYellow, kNone, true));
  const int aisle_in = east_nodes.back(), aisle_out = west_nodes.back();
  const Vec2 north_corner = {kAisleEnd, kJunctionHalf}, south_corner = {kAisleEnd, -kJunctionHalf};
  const double left_radius = kJunctionHalf + kLaneWidth / 2;
  // Right turns hug the sidewalk corners; the far side of the box is the through lane's edge.
  net.AddRoad(aisle_in, south_out_start, "junction_aisle_south",
              ConcentricArcs(south_corner, kNearRadius, M_PI / 2, -M_PI / 2, 1, kNone, kNone,
                             LineType::kContinuousWhite, true));
  net.AddRoad(aisle_in, north_out_start, "junction_aisle_north",
              ConcentricArcs(north_corner, left_radius, -M_PI / 2, M_PI / 2, 1, kNone, kNone, kNone,
                             false));
  net.AddRoad(north_in_end, aisle_out, "junction_north_aisle",
              ConcentricArcs(north_corner, kNearRadius, 0.0, -M_PI / 2, 1, kNone, kNone,
                             LineType::kContinuousWhite, true));
  net.AddRoad(
      south_in_end, aisle_out, "junction_south_aisle",
      ConcentricArcs(south_corner, left_radius, 0.0, M_PI / 2, 1, kNone, kNone, kNone, false));
  net.AddRoad(north_in_end, south_out_start, "junction_north_south",
              ParallelStraight(north_mouth, south_mouth, 1, kNone, kNone, false));
  net.AddRoad(south_in_end, north_out_start, "junction_south_north",
              ParallelStraight(south_mouth, north_mouth, 1, kNone, kNone, true));

  // Spaces: side -1 is south of the aisle, +1 north.
  const std::vector<int> exits = {entry_out, north_out, south_out};
  std::vector<int> space_in_roads;
  for (int side : {-1, 1}) {
    for (int k = 0; k < kSpacesPerSide; ++k) {
      const double x = kFirstSpaceX + k * kSpaceWidth;
      const std::string name = std::string(side < 0 ? "south" : "north") + std::to_string(k);
      const int in_start = net.AddNode(), in_end = net.AddNode();
      const int out_start = net.AddNode(), out_end = net.AddNode();

      // The lane into the space runs from the mouth to the back.
      LaneSpec in_lane;
      in_lane.shape = LaneShape::Straight({x, side * kMouth}, {x, side * (kMouth + kSpaceDepth)});
      in_lane.left = in_lane.right = kSide;
      const int in_road = net.AddRoad(in_start, in_end, name + "_in", {in_lane});
      net.mutable_road(in_road).success_from_s = kSuccessDepth;

      // Leaving: forward from the back to where the exit bends start. This shorter lane
      // carries the lot's curb along the outer side of an end space, clear of the bends'
      // inner sides at the mouth. Left of the lane is +x on the north side.
      LaneSpec out_lane;
      out_lane.shape =
          LaneShape::Straight({x, side * (kMouth + kSpaceDepth)}, {x, side * kTurnDepth});
      out_lane.left = out_lane.right = kSide;
      const bool west_end = k == 0, east_end = k == kSpacesPerSide - 1;
      out_lane.curb_left = side > 0 ? east_end : west_end;
      out_lane.curb_right = side > 0 ? west_end : east_end;
      const int out_road = net.AddRoad(out_start, out_end, name + "_out", {out_lane});

      // Bends to and from the eastbound (heading +1) and westbound (-1) aisle lanes. The turn
      // between heading h along x and heading `side` along y is a left one when h * side > 0.
      // Centres lie level with where the bends meet the space lanes, so an in-bend starts on
      // the aisle lane straight across from its centre and an out-bend level with it.
      for (int heading : {1, -1}) {
        const double turn = heading * side;
        const double radius = kTurnDepth + turn * kLaneWidth / 2;
        const std::string lane = heading > 0 ? "_eb" : "_wb";
        LaneSpec in_bend, out_bend;
        in_bend.shape = LaneShape::Arc({x - heading * radius, side * kTurnDepth}, radius,
                                       -side * M_PI / 2, turn * M_PI / 2);
        out_bend.shape = LaneShape::Arc({x + heading * radius, side * kTurnDepth}, radius,
                                        heading > 0 ? M_PI : 0.0, turn * M_PI / 2);
        net.AddRoad(aisle_node(heading, x - heading * radius), in_start, name + "_from" + lane,
                    {in_bend});
        net.AddRoad(out_end, aisle_node(heading, x + heading * radius), name + "_to" + lane,
                    {out_bend});
      }

      space_in_roads.push_back(in_road);
      map->spaces.push_back({in_road, out_road});
      SpawnRoad spawn;
      spawn.road = out_road;
      spawn.slots_per_lane = 1;
      spawn.space = static_cast<int>(map->spaces.size()) - 1;
      spawn.destinations = exits;  // leaving a space: any way out
      map->spawn_roads.push_back(spawn);
    }
  }

  // Cars arriving by road look for a space; when every space is taken (cars waiting in
  // them hold theirs until they leave) they drive through to one of the other exits.
  const std::pair<int, int> road_ends[] = {
      {entry_in, entry_out}, {north_in, north_out}, {south_in, south_out}};
  for (const auto& [in, out] : road_ends) {
    SpawnRoad spawn;
    spawn.road = in;
    spawn.slots_per_lane = 1;
    spawn.destinations = space_in_roads;
    for (int exit : exits)
      if (exit != out) spawn.fallback_destinations.push_back(exit);
    map->spawn_roads.push_back(spawn);
  }
  net.Finalize();
  return map;
}

}  // namespace copo::sim
