#include "sim/scenario.h"

#include <map>
#include <mutex>
#include <utility>

namespace copo::sim {
namespace {

// Every scenario, by the name settings and commands give it (a new one: add its line).
const std::map<std::string, ScenarioBuilder>& Registry() {
  static const auto* kScenarios = new std::map<std::string, ScenarioBuilder>{
      {"roundabout", BuildRoundabout}, {"intersection", BuildIntersection},
      {"tollgate", BuildTollgate},     {"bottleneck", BuildBottleneck},
      {"parkinglot", BuildParkingLot},
  };
  return *kScenarios;
}

}  // namespace

int ScenarioMap::SpawnCapacity() const {
  int n = 0;
  for (const SpawnRoad& s : spawn_roads)
    n += s.slots_per_lane * static_cast<int>(net.road(s.road).lanes.size());
  return n;
}

std::vector<std::string> ScenarioNames() {
  std::vector<std::string> names;
  for (const auto& [name, builder] : Registry()) names.push_back(name);
  return names;
}

std::shared_ptr<const ScenarioMap> SharedScenario(const std::string& name,
                                                  const MapOptions& options) {
  // Built once per process and never changed after: every env of a worker reads the
  // same roads, lanes and grids.
  static std::mutex mu;
  static auto* cache =
      new std::map<std::pair<std::string, MapOptions>, std::shared_ptr<const ScenarioMap>>();
  std::lock_guard<std::mutex> lock(mu);
  const auto key = std::make_pair(name, options);
  auto it = cache->find(key);
  if (it != cache->end()) return it->second;
  std::shared_ptr<const ScenarioMap> map = BuildScenario(name, options);
  if (map) (*cache)[key] = map;
  return map;
}

std::unique_ptr<ScenarioMap> BuildScenario(const std::string& name, const MapOptions& options) {
  auto it = Registry().find(name);
  if (it == Registry().end()) return nullptr;
  return it->second(options);
}

}  // namespace copo::sim
