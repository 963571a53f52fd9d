// Tollgate (docs/spec.md 1.4): MetaDrive 0.2.5's MultiAgentTollgateEnv map
// (envs/marl_envs/marl_tollgate.py MATollGateMap: a FirstPGBlock of 3 lanes and 70 m, a
// Split to 8 lanes over 35 m with a 2 m apron, a 10 m TollGate block, a Merge back to 3
// lanes over 35 m and a 70 m exit), traffic both ways (sim/scenarios/corridor.h):
//
//   x    0 .. 10    entrance, 3 lanes           (on no route)
//   x   10 .. 70    entry, 3 lanes              spawn road
//   x   70 .. 105   widen: lanes 0 - 2 straight on, five waves fan out from lane 2
//   x  105 .. 107   apron, 8 lanes
//   x  107 .. 117   toll, 8 lanes separated by continuous lines; a booth (10 x 3.5 m) on
//                   every odd lane, so lanes 0, 2, 4, 6 are open
//   x  117 .. 152   narrow: lanes 0 - 2 straight on, lanes 3 - 7 wave into lane 2
//   x  152 .. 222   exit, 3 lanes               destination
//
// The westbound half is the eastbound one mirrored about the centre line, so it meets the
// narrowing first and the toll block at the same x; its destination ends at x = 10.
// With env.broken_merge_split_centre_line (MetaDrive master from 2022-07-22) the centre
// line of the Split's taper (widen), the Merge's taper (narrow) and the Merge's socket (the
// exit) is broken yellow.
// Rules (marl_tollgate.py): out of road is a sidewalk or the yellow line only; at most
// 3 km/h in the toll block, and at least 30 env steps there.
#include "sim/scenario.h"
#include "sim/scenarios/corridor.h"

namespace copo::sim {

std::unique_ptr<ScenarioMap> BuildTollgate(const MapOptions& options) {
  auto map = std::make_unique<ScenarioMap>();
  map->name = "tollgate";
  map->default_agents = 40;
  map->default_lidar_range = 20.0;
  map->extra_obs = 2;  // in the toll block; stop time satisfied
  // TollGateObservation: a side detector of 72 beams and a lane-line detector of 4, both
  // 20 m, no navigation: 72 + 6 + 4 + 72 + 2 = 156 numbers.
  map->observation.side_detector_beams = 72;
  map->observation.side_detector_range = 20;
  map->observation.lane_line_beams = 4;
  map->observation.lane_line_range = 20;
  map->observation.navigation = false;
  map->rules.speed_reward = 0.0;
  map->rules.white_lines_are_limits = false;
  map->rules.off_surface_is_limit = false;
  map->rules.toll_left_early_penalised = false;
  RoadNetwork& net = map->net;
  TwoWayCorridor road(&net);

  constexpr double kBoothLength = 10.0;
  const std::vector<LaneLines> three = {{"Cy", "B"}, {"B", "B"}, {"B", "S"}};
  // bottleneck.py Merge and Split: the tapers and the Merge's socket take the block's centre
  // line type; the Split's socket (the apron) keeps the default, continuous.
  const char* centre = options.broken_merge_split_centre_line ? "By" : "Cy";
  const std::vector<LaneLines> open3 = {{centre, "-"}, {"-", "-"}, {"-", "-"}};
  const std::vector<LaneLines> exit3 = {{centre, "B"}, {"B", "B"}, {"B", "S"}};
  std::vector<LaneLines> apron = {{"Cy", "B"}}, toll = {{"Cy", "C"}};
  for (int k = 1; k < 7; ++k) {
    apron.push_back({"B", "B"});
    toll.push_back({"C", "C"});
  }
  apron.push_back({"B", "S"});
  toll.push_back({"C", "S"});

  road.Add("start", "first", "entrance", StraightLanes(0, 10, three));
  const auto entry = road.Add("first", "widen", "entry", StraightLanes(10, 70, three));
  road.Add("widen", "apron", "widen", StraightLanes(70, 105, open3));
  road.Add("apron", "toll", "apron", StraightLanes(105, 107, apron));
  const auto [toll_eb, toll_wb] = road.Add("toll", "narrow", "toll", StraightLanes(107, 117, toll));
  road.Add("narrow", "exit", "narrow", StraightLanes(117, 152, open3));
  const auto exit = road.Add("exit", "end", "exit", StraightLanes(152, 222, exit3));
  // Lanes 3 - 7 fan out from lane 2 over the widening and wave back into it over the
  // narrowing; the outermost wave carries the road edge.
  for (int k = 1; k <= 5; ++k) {
    const LaneLines lines = k == 5 ? LaneLines{"-", "S"} : LaneLines{"-", "-"};
    const std::string n = std::to_string(k);
    const auto [w1, w2] = WaveLane(70, 105, -2 * kLaneWidth, k * kLaneWidth, lines);
    road.Add("widen", "widen_wave" + n, "widen_wave" + n + "a", {w1});
    road.Add("widen_wave" + n, "apron", "widen_wave" + n + "b", {w2});
    const auto [n1, n2] = WaveLane(117, 152, -(2 + k) * kLaneWidth, -k * kLaneWidth, lines);
    road.Add("narrow", "narrow_wave" + n, "narrow_wave" + n + "a", {n1});
    road.Add("narrow_wave" + n, "exit", "narrow_wave" + n + "b", {n2});
  }
  net.Finalize();
  // MetaDrive's order of bodies: FirstPGBlock, Split (taper "widen", socket "apron"),
  // TollGate, Merge (taper "narrow", socket "exit").
  FirstBlockOrder(net, &map->surface_order);
  SplitOrder(net, "widen", "apron", "widen_wave", 5, &map->surface_order);
  map->surface_order.push_back(toll_eb);
  map->surface_order.push_back(toll_wb);
  MergeOrder(net, "narrow", "exit", "narrow_wave", 5, &map->surface_order);
  map->rules.negative_road_reward_flip = false;  // marl_tollgate.py's own reward_function

  for (int r : {toll_eb, toll_wb}) {
    map->rules.toll_roads.push_back(r);
    // tollgate.py _add_building_and_speed_limit: booths on the odd lanes, at their middle.
    for (int i = 1; i < 8; i += 2) {
      const LaneShape& lane = net.lane(net.road(r).lanes[i]).shape;
      const double mid = lane.length() / 2;
      map->booths.push_back({lane.Position(mid, 0), lane.HeadingAt(mid), kBoothLength, kLaneWidth});
    }
  }
  // floor((70 - 10) / 8) = 7 slots a lane on each entry road.
  map->spawn_roads = CorridorSpawns(entry, exit, 7);
  return map;
}

}  // namespace copo::sim
