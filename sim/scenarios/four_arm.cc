#include "sim/scenarios/four_arm.h"

#include <string>

namespace copo::sim {

void OrderFourArmSurfaces(ScenarioMap* map, int first_arm,
                          std::initializer_list<const char*> parts) {
  RoadNetwork& net = map->net;
  auto road = [&](int arm, const char* what) {
    return net.RoadByName("arm" + std::to_string(arm) + "_" + what);
  };
  map->surface_order = {road(first_arm, "entrance"), road(first_arm, "beyond"),
                        road(first_arm, "in"), road(first_arm, "out")};
  for (int p = 0; p < 4; ++p) {
    const int a = (first_arm + p) % 4;
    for (const char* part : parts) map->surface_order.push_back(road(a, part));
    if (p < 3) {
      const int exit = (first_arm + p + 1) % 4;
      map->surface_order.push_back(road(exit, "out"));
      map->surface_order.push_back(road(exit, "in"));
    }
  }
  for (int k = 0; k < 4; ++k)
    if (k != first_arm) net.mutable_road(road(k, "in")).negative = true;
  net.mutable_road(road(first_arm, "out")).negative = true;
  net.mutable_road(road(first_arm, "beyond")).negative = true;
}

}  // namespace copo::sim
