// Bottleneck (docs/spec.md 1.4): MetaDrive 0.2.5's MultiAgentBottleneckEnv map
// (envs/marl_envs/marl_bottleneck.py MABottleneckMap: a FirstPGBlock of 4 lanes and 60 m,
// a Merge to 1 lane and a Split back to 4, each with 20 m tapers and a 20 m neck), traffic
// both ways (sim/scenarios/corridor.h for the frame):
//
//   x    0 .. 10    entrance, 4 lanes           (on no route)
//   x   10 .. 60    entry, 4 lanes              spawn road
//   x   60 .. 80    merge: lane 0 straight on, lanes 1 - 3 wave into it (two arcs each)
//   x   80 .. 100   neck, 1 lane, sidewalk on its edge
//   x  100 .. 120   split: lane 0 straight on, waves fan out to lanes 1 - 3
//   x  120 .. 180   exit, 4 lanes               destination
//
// The centre line is continuous yellow everywhere, tapers and neck included, and crossing
// it ends the agent (cross_yellow_line_done). With env.broken_merge_split_centre_line
// (MetaDrive master from 2022-07-22, Merge and Split with solid_center_line 0) it is broken
// yellow over the merge, the neck (the Merge's socket) and the split, x 60 - 120. The
// westbound half is the eastbound one mirrored about the centre line; its destination ends
// at x = 10.
#include "sim/scenario.h"
#include "sim/scenarios/corridor.h"

namespace copo::sim {

std::unique_ptr<ScenarioMap> BuildBottleneck(const MapOptions& options) {
  auto map = std::make_unique<ScenarioMap>();
  map->name = "bottleneck";
  map->default_agents = 20;
  // marl_bottleneck.py: a side detector (4 beams, 50 m) instead of the edge distances and a
  // lane-line detector (4 beams, 20 m) instead of the lane offset: 96 numbers.
  map->observation.side_detector_beams = 4;
  map->observation.side_detector_range = 50;
  map->observation.lane_line_beams = 4;
  map->observation.lane_line_range = 20;
  RoadNetwork& net = map->net;
  TwoWayCorridor road(&net);

  const std::vector<LaneLines> four = {{"Cy", "B"}, {"B", "B"}, {"B", "B"}, {"B", "S"}};
  road.Add("start", "first", "entrance", StraightLanes(0, 10, four));
  const auto entry = road.Add("first", "merge", "entry", StraightLanes(10, 60, four));
  // bottleneck.py Merge and Split: the taper roads and the Merge's socket take the block's
  // centre line type; the Split's socket (the exit) keeps the default, continuous.
  const char* centre = options.broken_merge_split_centre_line ? "By" : "Cy";
  road.Add("merge", "neck", "merge", StraightLanes(60, 80, {{centre, "-"}}));
  road.Add("neck", "split", "neck", StraightLanes(80, 100, {{centre, "S"}}));
  road.Add("split", "widened", "split", StraightLanes(100, 120, {{centre, "-"}}));
  const auto exit = road.Add("widened", "end", "exit", StraightLanes(120, 180, four));
  // Lanes 1 - 3 wave into lane 0 over the merge and out of it over the split; the outer
  // wave carries the road edge.
  for (int k = 1; k <= 3; ++k) {
    const LaneLines lines = k == 3 ? LaneLines{"-", "S"} : LaneLines{"-", "-"};
    const std::string n = std::to_string(k);
    const auto [m1, m2] = WaveLane(60, 80, -k * kLaneWidth, -k * kLaneWidth, lines);
    road.Add("merge", "merge_wave" + n, "merge_wave" + n + "a", {m1});
    road.Add("merge_wave" + n, "neck", "merge_wave" + n + "b", {m2});
    const auto [s1, s2] = WaveLane(100, 120, 0, k * kLaneWidth, lines);
    road.Add("split", "split_wave" + n, "split_wave" + n + "a", {s1});
    road.Add("split_wave" + n, "widened", "split_wave" + n + "b", {s2});
  }
  net.Finalize();
  // MetaDrive's order of bodies: FirstPGBlock, Merge (taper "merge", socket "neck"), Split
  // (taper "split", socket "exit").
  FirstBlockOrder(net, &map->surface_order);
  MergeOrder(net, "merge", "neck", "merge_wave", 3, &map->surface_order);
  SplitOrder(net, "split", "exit", "split_wave", 3, &map->surface_order);
  map->rules.negative_road_reward_flip = false;  // marl_bottleneck.py's own reward_function

  // Each direction spawns on its entry road (floor((60 - 10) / 8) = 6 slots a lane) and
  // drives to the far end: eastbound the exit road, westbound the first block's road.
  map->spawn_roads = CorridorSpawns(entry, exit, 6);
  return map;
}

}  // namespace copo::sim
