// A scenario is data on the shared engine: its road network, where agents spawn and
// where they may go, static obstacles, and a few rule switches (docs/spec.md 1.4). The
// scenarios are listed by name in one table, kScenarios in sim/scenario.cc, each with its
// builder (sim/scenarios/NAME.cc, compiled by sim/CMakeLists.txt's glob); everything that
// lists or checks scenario names (the CLI, sweeps, the Python module) reads ScenarioNames().
// The engine never branches on a scenario's name: what differs is data in ScenarioMap.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "sim/road_network.h"

namespace copo::sim {

// A static box obstacle (toll booth), seen by lidar and collided with.
struct StaticBox {
  Vec2 center;
  double heading = 0;
  double length = 0, width = 0;
};

// Roads on which agents start. Slots lie every 8 m along each lane, the first centred
// 4 m from the road start (docs/spec.md 1.5); `slots_per_lane` of them.
struct SpawnRoad {
  int road = -1;
  int slots_per_lane = 0;
  // Destination roads an agent spawned here may be given (drawn uniformly).
  std::vector<int> destinations;
  // Parking Lot: this spawn road is a parking space (index into ScenarioMap::spaces).
  int space = -1;
  // Used when every destination is a parking space reserved by another agent.
  std::vector<int> fallback_destinations;
};

// Parking Lot: a space is a destination that one agent at a time may reserve.
struct ParkingSpace {
  int road = -1;        // the straight lane into the space; success from 3 m into it
  int spawn_road = -1;  // the road an agent starting in this space leaves by
};

struct ScenarioRules {
  // Negative throttle drives backwards (Parking Lot only, docs/spec.md 1.2).
  bool allow_reverse = false;
  // What is out of road besides the sidewalk (MetaDrive's _is_out_of_road of each env):
  // touching a continuous yellow line (every scenario), a continuous white line (not in the
  // Tollgate or the Parking Lot), leaving every lane's surface (not in the Tollgate).
  bool yellow_lines_are_limits = true;
  bool white_lines_are_limits = true;
  bool off_surface_is_limit = true;
  // Weight of the speed reward 0.1 * v_kmh / 80 (0 in Tollgate, docs/spec.md 1.7).
  double speed_reward = 0.1;
  // Tollgate: roads forming the toll block, the stop time and speed rule (docs/spec.md 1.4).
  std::vector<int> toll_roads;
  int toll_min_steps = 30;
  // Leaving the toll block early ends the agent as out of road; MetaDrive gives it the
  // ordinary step reward, not the -10 penalty.
  bool toll_left_early_penalised = false;
  double toll_speed_kmh = 3.0;
  double toll_speed_penalty = 0.5;
  // MetaDriveEnv.reward_function (metadrive_env.py:228-246): off the route's lanes on a
  // negative road, progress and speed reward change sign. The Tollgate and Bottleneck
  // override the reward without it.
  bool negative_road_reward_flip = true;
};

struct ScenarioMap {
  std::string name;
  RoadNetwork net;
  int default_agents = 0;
  double default_lidar_range = 40.0;
  std::vector<SpawnRoad> spawn_roads;
  std::vector<StaticBox> booths;
  std::vector<ParkingSpace> spaces;
  ScenarioRules rules;
  // Extra observation entries after the lidar (Tollgate: 2 flags).
  int extra_obs = 0;
  // The observation's layout (MetaDrive's vehicle_config of the scenario's MARL env).
  struct ObservationLayout {
    // 0: the two distances to the road edges; else a side detector (beams on continuous
    // lines and road edges, clockwise from the right).
    int side_detector_beams = 0;
    double side_detector_range = 50;
    // 0: the lateral offset on the lane; else a lane-line detector (every line).
    int lane_line_beams = 0;
    double lane_line_range = 20;
    bool navigation = true;  // the 10 route numbers (the Tollgate has none)
  };
  ObservationLayout observation;
  // Roads in the order MetaDrive 0.2.5 puts their bodies into its static physics world
  // (blocks in map order, each block's graph in insertion order; sim/lane_surfaces.h).
  // Empty: the order of `net`.
  std::vector<int> surface_order;

  // Number of spawn slots over all spawn roads (the cap on num_agents).
  int SpawnCapacity() const;
};

// The env settings that change a map's roads themselves (a builder ignores those that do
// not concern its scenario).
struct MapOptions {
  // env.broken_merge_split_centre_line: MetaDrive master's Merge and Split blocks of
  // 2022-07-22 on, whose centre line is broken yellow (proto/env_config.proto).
  bool broken_merge_split_centre_line = false;

  bool operator<(const MapOptions& o) const {
    // Every field, in order, so that the shared maps' cache keeps each variant apart.
    return std::tie(broken_merge_split_centre_line) < std::tie(o.broken_merge_split_centre_line);
  }
};

using ScenarioBuilder = std::function<std::unique_ptr<ScenarioMap>(const MapOptions&)>;

// The names of kScenarios, sorted.
std::vector<std::string> ScenarioNames();
// Builds the named scenario; nullptr for an unknown name.
std::unique_ptr<ScenarioMap> BuildScenario(const std::string& name, const MapOptions& options = {});
// The named scenario's map, built once per process and options and shared, immutable, by
// every env; nullptr for an unknown name.
std::shared_ptr<const ScenarioMap> SharedScenario(const std::string& name,
                                                  const MapOptions& options = {});

// Builders of the paper's five scenarios (docs/spec.md 1.4).
std::unique_ptr<ScenarioMap> BuildRoundabout(const MapOptions& options = {});
std::unique_ptr<ScenarioMap> BuildIntersection(const MapOptions& options = {});
std::unique_ptr<ScenarioMap> BuildTollgate(const MapOptions& options = {});
std::unique_ptr<ScenarioMap> BuildBottleneck(const MapOptions& options = {});
std::unique_ptr<ScenarioMap> BuildParkingLot(const MapOptions& options = {});

}  // namespace copo::sim
