// Helpers shared by the simulator tests.
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "sim/env.h"

namespace copo::sim::testing {

// Rule tests place vehicles at exact speeds and hold them (HoldSpeedThrottle), so they run
// the kinematic model by default; the raycast vehicle, MetaDrive's and the default, has
// its own tests (vehicle_dynamics_test.cc) and the golden trajectories.
inline std::unique_ptr<MultiAgentEnv> MakeEnv(
    const std::string& scenario, int agents = 0, bool respawn = true,
    proto::EnvConfig::Dynamics dynamics = proto::EnvConfig::KINEMATIC,
    bool pgdrive_2021_vehicle = false) {
  proto::EnvConfig c;
  c.set_scenario(scenario);
  c.set_num_agents(agents);
  c.set_respawn(respawn);
  c.set_dynamics(dynamics);
  c.set_pgdrive_2021_vehicle(pgdrive_2021_vehicle);
  auto env = MultiAgentEnv::Create(c);
  EXPECT_TRUE(env.ok()) << env.status().message();
  return env.ok() ? std::move(env.value()) : nullptr;
}

inline int RoadByName(const MultiAgentEnv& env, const std::string& name) {
  for (const Road& r : env.map().net.roads())
    if (r.name == name) return r.id;
  ADD_FAILURE() << "no road named " << name;
  return -1;
}

inline int LaneOf(const MultiAgentEnv& env, const std::string& road, int index) {
  return env.map().net.road(RoadByName(env, road)).lanes.at(index);
}

// Throttle that holds the speed constant (the docs/spec.md 1.2 engine against rolling
// resistance and drag).
inline float HoldSpeedThrottle(const VehicleParams& p, double v) {
  return static_cast<float>((p.rolling_resistance + p.drag * v * v) /
                            (4 * p.engine_force_per_wheel / p.mass));
}

inline int IndexOf(const MultiAgentEnv& env, AgentId id) {
  const auto ids = env.agent_ids();
  for (size_t i = 0; i < ids.size(); ++i)
    if (ids[i] == id) return static_cast<int>(i);
  return -1;
}

}  // namespace copo::sim::testing
