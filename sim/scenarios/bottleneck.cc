// Bottleneck (SPEC 1.4): 60 m of 4 lanes per direction, a 20 m taper down to a 1-lane neck
// 20 m long, a 20 m taper back to 4 lanes and 60 m of 4 lanes (180 m), traffic both ways.
// The centre line is broken through the tapers and the neck, where overtaking into the
// opposite half is allowed, and continuous elsewhere.
#include "sim/scenario.h"
#include "sim/scenarios/corridor.h"

namespace copo::sim {

std::unique_ptr<ScenarioMap> BuildBottleneck() {
  auto map = std::make_unique<ScenarioMap>();
  map->name = "bottleneck";
  map->default_agents = 20;
  RoadNetwork& net = map->net;

  constexpr int kRoadLanes = 4;
  constexpr int kNeckLanes = 1;
  const LineType kSolid = LineType::kContinuousYellow;
  const LineType kOpen = LineType::kBrokenYellow;
  const LineType kBroken = LineType::kBrokenWhite;
  const Corridor corridor =
      BuildCorridor(&net, {
                              {"entry", 60.0, kRoadLanes, kRoadLanes, kSolid, kBroken},
                              {"narrow", 20.0, kRoadLanes, kNeckLanes, kOpen, kBroken},
                              {"neck", 20.0, kNeckLanes, kNeckLanes, kOpen, kBroken},
                              {"widen", 20.0, kNeckLanes, kRoadLanes, kOpen, kBroken},
                              {"exit", 60.0, kRoadLanes, kRoadLanes, kSolid, kBroken},
                          });

  // Each direction spawns on its 60 m entry road and drives to the far end.
  for (const std::vector<int>* roads : {&corridor.eastbound, &corridor.westbound}) {
    SpawnRoad spawn;
    spawn.road = roads->front();
    spawn.slots_per_lane = 6;
    spawn.destinations = {roads->back()};
    map->spawn_roads.push_back(spawn);
  }
  net.Finalize();
  return map;
}

}  // namespace copo::sim
