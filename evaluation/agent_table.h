// One row per agent of a set of test episodes: where it appeared, its route, how, when and
// where it ended, and, for a crash into a car, the car nearest to it at that moment (its
// partner). `copo eval --agents-csv` writes it, so that crashes can be sorted by junction
// arm and turn (tools/crash_table.py) without re-running the episodes.
#pragma once

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "common/status.h"
#include "sim/env.h"

namespace copo::evaluation {

struct AgentRecord {
  int episode = 0;
  uint64_t seed = 0;
  sim::AgentId id = -1;
  int spawn_step = 0;  // 0: placed at reset; else the step it respawned in
  double spawn_x = 0, spawn_y = 0;
  int spawn_lane = -1;  // lane index on its spawn road (0 next to the centre line)
  std::string route;    // road names from the spawn road to the destination, space-separated
  int end_step = -1;    // -1: still driving when the episode ended
  sim::Event event = sim::Event::kNone;
  double x = 0, y = 0, heading = 0, speed = 0;  // at the end of its last step
  std::string end_road;                         // the route's current road at its end
  std::string end_lane;  // its reference lane then, "road.index" (may lie off the route)
  // Crash into a car: the nearest other vehicle (live or a wreck) at the end of the step.
  sim::AgentId partner = -1;
  double partner_distance = -1;  // between the centres, metres
  // Steps in which it touched another car, and the first of them (-1: none); not the
  // step it arrives in, whose vehicle is gone when the step is read. With env.crash_done
  // false a crash does not end the agent, so these count the crashes it drove on from.
  int car_contact_steps = 0;
  int first_contact_step = -1;
};

// Fed by the episode runner's hooks:
//   table.Begin(env, episode, seed);  // after env.Reset
//   table.Record(env);                // after every env.Step
class AgentTable {
 public:
  void Begin(const sim::MultiAgentEnv& env, int episode, uint64_t seed);
  void Record(const sim::MultiAgentEnv& env);
  const std::vector<AgentRecord>& rows() const { return rows_; }
  // Header and one row per agent, in episode then appearance order.
  Status WriteCsv(const std::string& path) const;

 private:
  void AddNewVehicles(const sim::MultiAgentEnv& env);

  std::vector<AgentRecord> rows_;
  std::unordered_map<sim::AgentId, size_t> index_;  // this episode's agents -> rows_
  int episode_ = 0;
  uint64_t seed_ = 0;
};

}  // namespace copo::evaluation
