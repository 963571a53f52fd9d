// Tollgate (SPEC 1.4): a 70 m road of 3 lanes per direction widens to 8 lanes over 35 m,
// runs 2 m and then through a 10 m toll block, narrows back to 3 lanes over 35 m and ends in
// a 70 m exit (222 m). Traffic runs both ways and each direction meets the same sequence,
// so the eastbound toll block lies at x = 107..117 and the westbound one at x = 115..105.
//
// In the toll block continuous lines separate the lanes and a booth fills every other lane,
// leaving 4 drivable lanes per direction; the engine applies the stop-time and speed rules
// on the roads listed in rules.toll_roads.
#include "sim/scenario.h"
#include "sim/scenarios/corridor.h"

namespace copo::sim {

std::unique_ptr<ScenarioMap> BuildTollgate() {
  auto map = std::make_unique<ScenarioMap>();
  map->name = "tollgate";
  map->default_agents = 40;
  map->default_lidar_range = 20.0;
  map->extra_obs = 2;  // in the toll block; stop time satisfied
  map->rules.speed_reward = 0.0;
  RoadNetwork& net = map->net;

  constexpr int kRoadLanes = 3;
  constexpr int kTollLanes = 8;
  constexpr double kBoothLength = 10.0;
  const LineType kYellow = LineType::kContinuousYellow;
  const LineType kBroken = LineType::kBrokenWhite;
  const std::vector<CorridorSection> sections = {
      {"entry", 70.0, kRoadLanes, kRoadLanes, kYellow, kBroken},
      {"widen", 35.0, kRoadLanes, kTollLanes, kYellow, kBroken},
      {"apron", 2.0, kTollLanes, kTollLanes, kYellow, kBroken},
      {"toll", kBoothLength, kTollLanes, kTollLanes, kYellow, LineType::kContinuousWhite},
      {"narrow", 35.0, kTollLanes, kRoadLanes, kYellow, kBroken},
      {"exit", 70.0, kRoadLanes, kRoadLanes, kYellow, kBroken},
  };
  constexpr int kTollSection = 3;
  const Corridor corridor = BuildCorridor(&net, sections);

  for (int road : {corridor.eastbound[kTollSection], corridor.westbound[kTollSection]}) {
    map->rules.toll_roads.push_back(road);
    // Booths on the odd lanes, so lanes 0, 2, 4 and 6 stay open.
    for (int i = 1; i < kTollLanes; i += 2) {
      const LaneShape& lane = net.lane(net.road(road).lanes[i]).shape;
      const double mid = lane.length() / 2;
      map->booths.push_back({lane.Position(mid, 0), lane.HeadingAt(mid), kBoothLength, kLaneWidth});
    }
  }

  // Each direction spawns on its 70 m entry road and drives to the far end.
  for (const std::vector<int>* roads : {&corridor.eastbound, &corridor.westbound}) {
    SpawnRoad spawn;
    spawn.road = roads->front();
    spawn.slots_per_lane = 7;
    spawn.destinations = {roads->back()};
    map->spawn_roads.push_back(spawn);
  }
  net.Finalize();
  return map;
}

}  // namespace copo::sim
