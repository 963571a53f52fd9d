// Parking Lot (docs/spec.md 1.4): MetaDrive 0.2.5's MultiAgentParkingLotEnv map
// (envs/marl_envs/marl_parking_lot.py MAParkingLotMap: a FirstPGBlock of 1 lane and 20 m, a
// ParkingLot block with 4 spaces a side, component/pgblock/parking_lot.py, and a
// TInterSection of radius 10 with 10 m exits, component/pgblock/t_intersection.py), in this
// simulator's frame: MetaDrive's 2D frame mirrored (x, -y), so its numbers read the same with
// y negated. One lane per direction everywhere: eastbound lanes at y = 0, westbound at
// y = 3.5, the aisle axis at y = 1.75.
//
//   x  0 .. 10     first block's entrance                      (on no route)
//   x 10 .. 20     first block's road: spawn road eastbound, destination westbound
//   x 20 .. 38.5   aisle (2 r + 3 w), a broken white centre line and no edges
//   x 38.5 .. 42.5 socket, broken yellow centre, sidewalks both sides
//   x 42.5 ..      T-junction: right turn r = 10 to the exit going -y at x = 52.5, left turn
//                  r = 13.5 to the exit going +y at x = 56; 10 m exits, through lanes
//                  x = 52.5 / 56 between the two arms (there is no straight-on arm)
//
// A space is 3.5 m wide and 8 m deep, 5.75 .. 13.75 m off the aisle axis, and one physical
// lane used both ways: an in-road from the mouth to the back (the destination) and an
// out-road from the back to the mouth (a spawn road, cars facing the aisle). Spaces 1 - 4
// (MetaDrive's parts 1P1 .. 1P4) lie at y > 0, x = 34.5, 31, 27.5, 24, next to the westbound
// lane; spaces 5 - 8 are the same layout turned 180 degrees about the aisle's centre
// (29.25, 1.75): y < 0, x = 24, 27.5, 31, 34.5, next to the eastbound lane. From its own
// ("near") aisle lane a space is entered by a straight along the lane and a right bend of
// radius 4 that ends at the space's mouth; from the far lane, across the centre line, by a
// straight, a left bend of radius 4 and a 3.5 m straight to the mouth. Leaving, a car turns
// right onto the near lane (bend, then straight to the aisle's end), or drives 3.5 m on and
// turns left onto the far lane. Parallel roads overlap where MetaDrive's do: every access
// straight is a road of its own along an aisle lane. Lines between spaces are continuous
// white (x = 22.25 ... 36.25); the end spaces and the bends around the aisle's corners carry
// sidewalks; the back of a space has none.
//
// Rules (MultiAgentParkingLotEnv._is_out_of_road): a continuous yellow line, a sidewalk or
// leaving every lane's surface ends the agent; white lines may be crossed; reversing is on.
// Spawning (ParkingLotSpawnManager): one slot, 4 m into the lane, on each of the three road
// ends (the first block's road and the T's two in-roads) and on each space's out-road. A car
// from a road end parks in a free space, reserved until it ends; a car leaving a space drives
// to one of the three ways out.
#include <cmath>
#include <string>

#include "sim/scenario.h"
#include "sim/scenarios/corridor.h"

namespace copo::sim {
namespace {

constexpr double kW = kLaneWidth;
// FirstPGBlock: the entrance (ENTRANCE_LENGTH) and the road to exit_length.
constexpr double kEntrance = 10.0;
constexpr double kFirstBlockEnd = 20.0;
// ParkingLot (PARKING_LOT_PARAMETER, SOCKET_LENGTH).
constexpr int kSpacesPerSide = 4;
constexpr double kBendRadius = 4.0;
constexpr double kSpaceDepth = 8.0;
constexpr double kSocketLength = 4.0;
constexpr double kAisleStart = kFirstBlockEnd;
constexpr double kAisleEnd = kAisleStart + 2 * kBendRadius + (kSpacesPerSide - 1) * kW;  // 38.5
constexpr double kSocketEnd = kAisleEnd + kSocketLength;                                 // 42.5
// TInterSection (radius 10, EXIT_PART_LENGTH set to 10 by the env).
constexpr double kTRadius = 10.0;
constexpr double kTExitLength = 10.0;
// The lot's two halves are each other turned 180 degrees about this point.
constexpr Vec2 kLotCentre{(kAisleStart + kAisleEnd) / 2, kW / 2};

// One lane with MetaDrive's line codes [left, right] (sim/scenarios/corridor.h).
std::vector<LaneSpec> OneLane(const LaneShape& shape, LaneLines lines) {
  LaneSpec spec;
  spec.shape = shape;
  SetLines(&spec, lines);
  return {spec};
}

// The shape turned 180 degrees about kLotCentre.
LaneShape Turned(const LaneShape& sh) {
  auto turn = [](Vec2 p) { return kLotCentre * 2 - p; };
  if (sh.is_arc())
    return LaneShape::Arc(turn(sh.center()), sh.radius(), sh.start_angle() + M_PI, sh.sweep());
  return LaneShape::Straight(turn(sh.start()), turn(sh.end()));
}

// The aisle ends that one half of the lot attaches to: its near lane (the one its spaces
// open onto, on the lane's right) and the far lane, each by the nodes where the lane starts
// and ends.
struct HalfNodes {
  int near_start, near_end, far_start, far_end;
};

struct SpaceRoads {
  int in_road, out_road;
};

// Adds the 4 spaces of one half of the lot. They are laid out as MetaDrive's parts 1 - 4,
// at y > 0 off the westbound lane, and turned 180 degrees for parts 5 - 8 (`turned`).
// Part `first_part + i` lies i lanes along its near lane from that lane's start.
std::vector<SpaceRoads> AddHalf(RoadNetwork& net, const HalfNodes& nodes, int first_part,
                                bool turned) {
  const double r = kBendRadius;
  const LaneLines none{"-", "-"};
  std::vector<SpaceRoads> spaces;
  for (int i = 0; i < kSpacesPerSide; ++i) {
    const int far_lanes = kSpacesPerSide - 1 - i;  // lanes along the far lane to the bend
    const double x = kAisleEnd - i * kW - r;       // the space's centre line
    const double mouth = kW + r, back = mouth + kSpaceDepth;
    const std::string name = "space" + std::to_string(first_part + i);
    auto add = [&](int from, int to, const std::string& part, const LaneShape& shape,
                   LaneLines lines) {
      return net.AddRoad(from, to, name + "_" + part,
                         OneLane(turned ? Turned(shape) : shape, lines));
    };
    const int mouth_node = net.AddNode(), back_node = net.AddNode();
    const int out_back = net.AddNode(), out_mouth = net.AddNode();

    // The space: in-road mouth -> back (MetaDrive 1Pk_1_ -> 1Pk_2_), out-road back -> mouth
    // (1Pk_5_ -> 1Pk_6_) on the same centre line. The divider is the in-lane's left line; the
    // lot's outer edge is the in-lane's right side in the first space and the out-lane's
    // right side in the last one.
    const int in_road = add(mouth_node, back_node, "in", LaneShape::Straight({x, mouth}, {x, back}),
                            i == 0 ? LaneLines{"C", "S"} : LaneLines{"C", "-"});
    const int out_road = add(out_back, out_mouth, "out", LaneShape::Straight({x, back}, {x, mouth}),
                             far_lanes == 0 ? LaneLines{"-", "S"} : none);

    // From the near lane (westbound, y = w): along it by i lanes (-> 1Pk_0_), then a right
    // bend (-> 1Pk_1_), with the corner's sidewalk at the lot's end.
    int bend_from = nodes.near_start;
    if (i > 0) {
      bend_from = net.AddNode();
      add(nodes.near_start, bend_from, "near_straight",
          LaneShape::Straight({kAisleEnd, kW}, {kAisleEnd - i * kW, kW}), none);
    }
    add(bend_from, mouth_node, "near_bend",
        LaneShape::ArcFrom({kAisleEnd - i * kW, kW}, M_PI, r, -M_PI / 2),
        i == 0 ? LaneLines{"-", "S"} : none);

    // From the far lane (eastbound, y = 0): along it (-> 1Pk_3_), a left bend (-> 1Pk_4_),
    // 3.5 m to the mouth (1Pk_4_ -> 1Pk_1_).
    int far_from = nodes.far_start;
    if (far_lanes > 0) {
      far_from = net.AddNode();
      add(nodes.far_start, far_from, "far_straight",
          LaneShape::Straight({kAisleStart, 0}, {kAisleStart + far_lanes * kW, 0}), none);
    }
    const int far_bend_end = net.AddNode();
    add(far_from, far_bend_end, "far_bend",
        LaneShape::ArcFrom({kAisleStart + far_lanes * kW, 0}, 0, r, M_PI / 2), none);
    add(far_bend_end, mouth_node, "far_link", LaneShape::Straight({x, r}, {x, mouth}), none);

    // Out onto the near lane: a right bend (1Pk_6_ -> 1Pk_7_), then along the lane to its end
    // (-> ->>> for parts 1 - 4).
    int near_join = nodes.near_end;
    if (far_lanes > 0) near_join = net.AddNode();
    add(out_mouth, near_join, "exit_near_bend",
        LaneShape::ArcFrom({x, mouth}, -M_PI / 2, r, -M_PI / 2),
        far_lanes == 0 ? LaneLines{"-", "S"} : none);
    if (far_lanes > 0)
      add(near_join, nodes.near_end, "exit_near_straight",
          LaneShape::Straight({x - r, kW}, {kAisleStart, kW}), none);

    // Out onto the far lane: 3.5 m on (1Pk_6_ -> 1Pk_8_), a left bend (-> 1Pk_9_), then along
    // the lane to its end (-> 1P0_0_ for parts 1 - 4).
    const int link_end = net.AddNode();
    add(out_mouth, link_end, "exit_far_link", LaneShape::Straight({x, mouth}, {x, r}), none);
    int far_join = nodes.far_end;
    if (i > 0) far_join = net.AddNode();
    add(link_end, far_join, "exit_far_bend", LaneShape::ArcFrom({x, r}, -M_PI / 2, r, M_PI / 2),
        none);
    if (i > 0)
      add(far_join, nodes.far_end, "exit_far_straight",
          LaneShape::Straight({x + r, 0}, {kAisleEnd, 0}), none);

    spaces.push_back({in_road, out_road});
  }
  return spaces;
}

}  // namespace

std::unique_ptr<ScenarioMap> BuildParkingLot(const MapOptions& /*options: none concern it*/) {
  auto map = std::make_unique<ScenarioMap>();
  map->name = "parkinglot";
  map->default_agents = 10;
  map->rules.allow_reverse = true;  // vehicle_config enable_reverse
  map->rules.yellow_lines_are_limits = true;
  map->rules.white_lines_are_limits = false;
  map->rules.off_surface_is_limit = true;
  RoadNetwork& net = map->net;
  const LaneLines none{"-", "-"};
  auto straight = [](Vec2 a, Vec2 b) { return LaneShape::Straight(a, b); };

  // First block: MetaDrive's > >> >>> eastbound and their negatives westbound.
  const int east_0 = net.AddNode(), east_10 = net.AddNode(), east_aisle = net.AddNode();
  const int west_aisle = net.AddNode(), west_10 = net.AddNode(), west_0 = net.AddNode();
  net.AddRoad(east_0, east_10, "entrance_in",
              OneLane(straight({0, 0}, {kEntrance, 0}), {"Cy", "S"}));
  net.AddRoad(west_10, west_0, "entrance_out",
              OneLane(straight({kEntrance, kW}, {0, kW}), {"Cy", "S"}));
  const int entry_in =
      net.AddRoad(east_10, east_aisle, "entry_in",
                  OneLane(straight({kEntrance, 0}, {kFirstBlockEnd, 0}), {"Cy", "S"}));
  const int entry_out =
      net.AddRoad(west_aisle, west_10, "entry_out",
                  OneLane(straight({kFirstBlockEnd, kW}, {kEntrance, kW}), {"Cy", "S"}));

  // Aisle (>>> -> 1P0_0_ and back) and socket (1P0_0_ -> 1P0_1_ and back).
  const int east_socket = net.AddNode(), east_t = net.AddNode();
  const int west_t = net.AddNode(), west_socket = net.AddNode();
  net.AddRoad(east_aisle, east_socket, "aisle_east",
              OneLane(straight({kAisleStart, 0}, {kAisleEnd, 0}), {"B", "-"}));
  net.AddRoad(west_socket, west_aisle, "aisle_west",
              OneLane(straight({kAisleEnd, kW}, {kAisleStart, kW}), {"B", "-"}));
  net.AddRoad(east_socket, east_t, "socket_east",
              OneLane(straight({kAisleEnd, 0}, {kSocketEnd, 0}), {"By", "S"}));
  net.AddRoad(west_t, west_socket, "socket_west",
              OneLane(straight({kSocketEnd, kW}, {kAisleEnd, kW}), {"By", "S"}));

  // Spaces 1 - 4 off the westbound lane (it runs from the socket to the first block), 5 - 8
  // off the eastbound one.
  std::vector<SpaceRoads> spaces =
      AddHalf(net, {west_socket, west_aisle, east_aisle, east_socket}, 1, false);
  for (const SpaceRoads& s :
       AddHalf(net, {east_aisle, east_socket, west_socket, west_aisle}, 5, true))
    spaces.push_back(s);

  // T-junction. Its arms point -y (MetaDrive's 2T0, reached by a right turn) and +y (2T2, by
  // a left turn); each has an exit (outbound, away from the junction) and an in-road.
  const double right_radius = kTRadius, left_radius = kTRadius + kW;
  const LaneShape right_turn = LaneShape::ArcFrom({kSocketEnd, 0}, 0, right_radius, -M_PI / 2);
  const LaneShape left_turn = LaneShape::ArcFrom({kSocketEnd, 0}, 0, left_radius, M_PI / 2);
  const Vec2 south_mouth = right_turn.end(),
             north_mouth = left_turn.end();  // (52.5, -10), (56, 13.5)
  const Vec2 south_in_mouth = south_mouth + Vec2{kW, 0}, north_in_mouth = north_mouth - Vec2{kW, 0};
  const Vec2 exit_run{0, kTExitLength};
  const int south_out_start = net.AddNode(), south_out_end = net.AddNode();
  const int south_in_start = net.AddNode(), south_in_end = net.AddNode();
  const int north_out_start = net.AddNode(), north_out_end = net.AddNode();
  const int north_in_start = net.AddNode(), north_in_end = net.AddNode();
  net.AddRoad(east_t, south_out_start, "t_right", OneLane(right_turn, {"-", "S"}));
  net.AddRoad(east_t, north_out_start, "t_left", OneLane(left_turn, none));
  const int south_out =
      net.AddRoad(south_out_start, south_out_end, "t_south_out",
                  OneLane(straight(south_mouth, south_mouth - exit_run), {"Cy", "S"}));
  const int south_in =
      net.AddRoad(south_in_start, south_in_end, "t_south_in",
                  OneLane(straight(south_in_mouth - exit_run, south_in_mouth), {"Cy", "S"}));
  const int north_out =
      net.AddRoad(north_out_start, north_out_end, "t_north_out",
                  OneLane(straight(north_mouth, north_mouth + exit_run), {"Cy", "S"}));
  const int north_in =
      net.AddRoad(north_in_start, north_in_end, "t_north_in",
                  OneLane(straight(north_in_mouth + exit_run, north_in_mouth), {"Cy", "S"}));
  // From the in-roads: into the socket (the south arm turns left, the north arm right) or
  // through the junction to the other arm's exit. The far side of the box (x = 57.75) is the
  // south through lane's sidewalk.
  net.AddRoad(south_in_end, west_t, "t_south_left",
              OneLane(LaneShape::ArcFrom(south_in_mouth, M_PI / 2, left_radius, M_PI / 2), none));
  net.AddRoad(
      north_in_end, west_t, "t_north_right",
      OneLane(LaneShape::ArcFrom(north_in_mouth, -M_PI / 2, right_radius, -M_PI / 2), {"-", "S"}));
  net.AddRoad(south_in_end, north_out_start, "t_south_through",
              OneLane(straight(south_in_mouth, north_mouth), {"By", "S"}));
  net.AddRoad(north_in_end, south_out_start, "t_north_through",
              OneLane(straight(north_in_mouth, south_mouth), none));
  net.Finalize();
  // MetaDrive's negative roads (Road.is_negative_road: the end node's name has a '-'):
  // those ending on a node of an adverse road, i.e. on the westbound side of the first
  // block, aisle and socket, or on the T-junction's inbound arms. The static world's body
  // order is not rebuilt for this map (net's order, docs/simulator.md).
  std::vector<bool> negative_node(net.num_nodes(), false);
  for (const char* adverse :
       {"entrance_out", "entry_out", "aisle_west", "socket_west", "t_south_in", "t_north_in"}) {
    const Road& r = net.road(net.RoadByName(adverse));
    negative_node[r.from] = negative_node[r.to] = true;
  }
  for (const Road& r : net.roads())
    if (negative_node[r.to]) net.mutable_road(r.id).negative = true;

  // Success in a space: MetaDrive's arrive_destination (base_vehicle.py) holds when the car
  // is within 5 m of the final lane's end along it (L - 5 < s < L + 5) and within the lane
  // across it. On the 8 m space lane that is from s = 3; past its end, at s = 8.05, the car
  // has left the lane surface, so the upper bound never decides.
  std::vector<int> space_in_roads;
  for (const SpaceRoads& s : spaces) {
    net.mutable_road(s.in_road).success_from_s = kSpaceDepth - 5.0;
    space_in_roads.push_back(s.in_road);
    map->spaces.push_back({s.in_road, s.out_road});
  }

  // Spawn roads in MetaDrive's order: in_spawn_roads (the first block's road, the T's two
  // in-roads), then the spaces' out-roads 1 - 8. One slot each: floor((exit_length 20 - 10) /
  // 8) = 1 at s = 4, so 14 m along the first block, 4 m into a T in-road and 4 m back from a
  // space's mouth (9.75 m off the aisle axis), facing the aisle.
  // From a road end: a free space, reserved until the car ends (get_parking_space). When
  // every space is reserved MetaDrive would fail (np_random.choice of nothing); here the car
  // drives through to one of the other ways out instead.
  // From a space: -choice(in_spawn_roads), the outbound road of a road end: the first
  // block's westbound road (success from x = 15) or a T exit.
  const int exits[] = {entry_out, south_out, north_out};
  const std::pair<int, int> road_ends[] = {
      {entry_in, entry_out}, {south_in, south_out}, {north_in, north_out}};
  for (const auto& [in, out] : road_ends) {
    SpawnRoad spawn;
    spawn.road = in;
    spawn.slots_per_lane = 1;
    spawn.destinations = space_in_roads;
    for (int exit : exits)
      if (exit != out) spawn.fallback_destinations.push_back(exit);
    map->spawn_roads.push_back(spawn);
  }
  for (int k = 0; k < static_cast<int>(spaces.size()); ++k) {
    SpawnRoad spawn;
    spawn.road = spaces[k].out_road;
    spawn.slots_per_lane = 1;
    spawn.space = k;
    spawn.destinations.assign(std::begin(exits), std::end(exits));
    map->spawn_roads.push_back(spawn);
  }
  return map;
}

}  // namespace copo::sim
