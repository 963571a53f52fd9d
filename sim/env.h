// The multi-agent environment: reset(seed) and step(actions) over a scenario, with
// vehicles that spawn, respawn and end within an episode (docs/spec.md 1.1, 1.5 - 1.7).
//
// Arrays are flat and agent-major. After Reset or Step, agent_ids() lists the agents
// that need an action, in order, and observations() holds their observations; Step takes
// one (steer, throttle) pair per listed agent, in the same order. A step's outcome for
// every agent that acted (including those that ended) is in last_step().
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "common/rng.h"
#include "common/status.h"
#include "proto/env_config.pb.h"
#include "sim/lidar.h"
#include "sim/scenario.h"
#include "sim/vehicle.h"

namespace copo::sim {

using AgentId = int64_t;

// How an agent's life ended (docs/spec.md 1.7).
enum class Event : uint8_t {
  kNone = 0,      // still driving
  kSuccess,       // reached its destination
  kCrashVehicle,  // touched a live or dead vehicle
  kCrashObject,   // touched a booth
  kOutOfRoad,     // left the surface, touched a continuous line or curb, toll rule
  kHorizon,       // its 1000 steps ran out (truncation, not failure)
};
const char* EventName(Event e);
inline bool IsFailure(Event e) {
  return e == Event::kCrashVehicle || e == Event::kCrashObject || e == Event::kOutOfRoad;
}

struct AgentInfo {
  Vec2 pos;
  double heading = 0;
  double speed = 0;  // m/s, signed
  Event event = Event::kNone;
  int steps = 0;  // env steps the agent has lived
};

// The outcome of one env step for the agents that acted, agent-major.
struct StepBatch {
  std::vector<AgentId> ids;
  std::vector<float> obs;  // ids.size() x obs_dim, the observation after the step
  std::vector<float> reward;
  std::vector<uint8_t> terminated;  // success or failure
  std::vector<uint8_t> truncated;   // horizon, or the episode's hard cap
  std::vector<AgentInfo> info;
  void Clear();
};

// A vehicle as the engine keeps it. Read-only outside the engine (heuristic driver,
// renderer, rollout worker).
struct Vehicle {
  AgentId id = -1;
  int slot = -1;  // collision slot
  VehicleState state;
  bool dead = false;  // crashed or out of road: an obstacle until removed
  int dead_steps_left = 0;
  bool leaving = false;  // dying time over: removed at the start of the next step
  Event event = Event::kNone;
  std::vector<int> route;  // road ids, spawn road to destination
  int route_index = 0;
  // The reference lane (MetaDrive's vehicle.lane): with MetaDrive's rule it may lie off the
  // route (env.reference_lane_nearest); ref_s, ref_d are the car's coordinates on it.
  int ref_lane = -1;
  double ref_s = 0, ref_d = 0;
  bool on_lane = true;     // a lane surface lies under the car (the last localisation)
  double reward_sign = 1;  // -1: MetaDrive's negative-road flip of this step's reward
  int steps = 0;
  float last_action[2] = {0, 0};  // (steer, throttle) of the step just taken, clipped
  float prev_action[2] = {0, 0};  // the one before: what MetaDrive's observation reports
  double yaw_rate = 0;            // |heading change| / 0.1 s over the last step (unsigned)
  int toll_steps = 0;             // env steps inside the toll block (the stay-time rule)
  int toll_obs_count = 0;         // observations made there (its observation flag)
  bool placed = false;            // put by ResetWith (tests), not spawned
  bool toll_left_early = false;
  bool toll_exit_pending = false;  // left the toll block too soon: ends in the next step
  int spawn_road = -1;             // index into ScenarioMap::spawn_roads (-1: placed by hand)
  int space = -1;                  // Parking Lot: reserved destination space
  int spawn_space = -1;            // Parking Lot: the space it started in
  Vec2 prev_pos;                   // at the start of the current step
  double prev_heading = 0;
  // Contacts found during the current step's substeps.
  bool hit_vehicle = false, hit_booth = false, hit_line = false, hit_curb = false;

  int destination() const { return route.back(); }
};

// A vehicle placed by hand (tests, custom starts): on `lane` at (s, d), at rest unless
// `speed` is set, heading along the lane plus `heading_offset`, bound for `destination`.
struct PlacedVehicle {
  int lane = -1;
  double s = 0, d = 0;
  double speed = 0;           // m/s
  double heading_offset = 0;  // radians
  int destination = -1;       // a road reachable from the lane's road
};

class MultiAgentEnv {
 public:
  // Validates the config against the scenario (docs/spec.md defaults fill zero fields).
  static StatusOr<std::unique_ptr<MultiAgentEnv>> Create(const proto::EnvConfig& config);
  ~MultiAgentEnv();

  void Reset(uint64_t seed);
  // Starts an episode with exactly these vehicles instead of random slots (respawning
  // still follows the config). Fails, leaving no vehicles, when a placement is invalid.
  Status ResetWith(uint64_t seed, std::span<const PlacedVehicle> vehicles);
  // REQUIRES: actions.size() == 2 * agent_ids().size().
  const StepBatch& Step(std::span<const float> actions);

  std::span<const AgentId> agent_ids() const { return active_ids_; }
  std::span<const float> observations() const { return active_obs_; }
  const StepBatch& last_step() const { return batch_; }
  bool done() const { return done_; }
  int episode_step() const { return step_; }

  int obs_dim() const { return obs_dim_; }
  // Where the 72 lidar beams start in an observation (19; 24 in the Bottleneck, 82 in the
  // Tollgate).
  int lidar_offset() const { return lidar_offset_; }
  int num_agents() const { return num_agents_; }
  double lidar_range() const { return lidar_range_; }
  const proto::EnvConfig& config() const { return config_; }
  const ScenarioMap& map() const { return *map_; }
  const VehicleParams& vehicle_params() const { return params_; }
  // Vehicles present now (live and dead).
  const std::vector<Vehicle>& vehicles() const { return vehicles_; }
  const Vehicle* FindVehicle(AgentId id) const;
  // Agents that have taken part in this episode so far.
  int64_t agents_spawned() const { return next_id_; }

  // Per-step timing of the engine's parts, summed since Reset (benchmarks).
  struct Timing {
    double physics_s = 0, lidar_s = 0, observation_s = 0, other_s = 0;
    // Inside physics_s: Bullet's dynamics world (the raycast vehicles) and its collision
    // world (vehicle, line, sidewalk and booth contacts).
    double bullet_dynamics_s = 0, bullet_contacts_s = 0;
  };
  const Timing& timing() const { return timing_; }

  // How MetaDrive's reference lane (env.reference_lane_nearest off) compares with the
  // route road's nearest lane, over every localisation since Create (measurements).
  struct ReferenceStats {
    int64_t steps = 0;      // localisations
    int64_t differ = 0;     // the lane is not the route road's nearest
    int64_t off_route = 0;  // ... and lies on another road
    // (route road, chosen lane) -> localisations, where they differ.
    std::map<std::pair<int, int>, int64_t> picks;
  };
  const ReferenceStats& reference_stats() const { return reference_stats_; }
  void set_timing_enabled(bool on) { timing_enabled_ = on; }

 private:
  MultiAgentEnv() = default;
  struct Slot {
    int road_index;  // into map_->spawn_roads
    int lane;
    int k;  // slot number along the lane
  };
  void BuildStatics();
  void AddLineBoxes(const Lane& lane, double d, LineType type, bool limit, std::vector<Box2>* all,
                    std::vector<Box2>* continuous);
  float* CastDetector(const BoxGrid& lines, const VehicleState& st, double range, int beams,
                      float* out) const;
  void AddSidewalk(const Lane& lane, double d, double outward);
  bool SpawnAt(const Slot& slot, bool jitter, bool assign_destination);
  bool PickDestination(int spawn_road_index, int* dest);
  void SetDestination(Vehicle* v, int spawn_road_index, int dest);
  bool SlotFree(const Slot& slot) const;
  // Moves the vehicle's reference lane along its route; returns the progress along the
  // route since the start of the step, metres (docs/spec.md 1.7), with reward_sign applied.
  double UpdateReference(Vehicle* v);
  // MetaDrive's localisation (env.reference_lane_nearest off): Bullet's hit order.
  double UpdateReferenceByHits(Vehicle* v);
  // copo's on_lane of before issue 22 (env.lane_surface_exact_arcs): exact arcs.
  bool OnExactSurface(const Vehicle& v) const;
  // The phases of Step, in order.
  void TakeActions(std::span<const float> actions);
  void RunPhysics();
  void ScoreAgents();
  void ObserveActed();
  void RemoveEnded();
  bool Respawn();
  void NextAgents(bool spawned);
  void ComputeObservation(int vehicle_index, float* out) const;
  // ComputeObservation after the Tollgate's per-observation count (MetaDrive counts calls).
  void Observe(int vehicle_index, float* out);
  bool SharesTollCounter(const Vehicle& v) const;
  void RebuildBoxes();
  void ReleaseVehicle(int vehicle_index);
  void ClearEpisode(uint64_t seed);
  // Releases the vehicles for which gone() holds, keeping the others' order and indices.
  void DropVehicles(const std::function<bool(const Vehicle&)>& gone);
  // The dying vehicles whose time ended in the last step (env.dying_leaves_before_step).
  void ReleaseLeaving();
  void FinishReset();
  int RouteId(int spawn_road_index, int destination_road);

  proto::EnvConfig config_;
  std::shared_ptr<const ScenarioMap> map_;  // shared by every env of the process
  VehicleParams params_;
  double hidden_above_ = 0;  // a chassis origin higher than this is under no lidar ray, m
  double speed_reward_ = 0;  // the speed term of the step reward, per km/h / 80
  std::unique_ptr<class CollisionWorld> collision_;
  std::unique_ptr<class RaycastFleet> fleet_;  // null with the kinematic model
  // The chassis collide in fleet_ (MetaDrive's contacts; not env.freeze_on_contact).
  bool physical_contacts_ = false;
  // MetaDrive's static world of lane surfaces; null when neither the reference lane nor
  // on_lane needs it (env.reference_lane_nearest and env.lane_surface_exact_arcs).
  std::unique_ptr<class LaneSurfaceWorld> surfaces_;
  std::vector<int> hits_;  // UpdateReference's scratch
  Rng rng_;

  int num_agents_ = 0;
  double lidar_range_ = 40;
  int obs_dim_ = 0;
  int lidar_offset_ = 0;
  int dead_steps_ = 20;

  std::vector<Slot> slots_;               // every spawn slot
  std::vector<int> first_slots_;          // respawn points: index into slots_
  std::vector<std::vector<int>> routes_;  // precomputed routes, indexed by route id
  std::vector<std::vector<std::pair<int, int>>> route_ids_;  // per spawn road: (dest, id)
  // Navigation features of each road (docs/spec.md 1.6), fixed for the map.
  struct RoadNav {
    float radius = 0, direction = 0.5f, angle = 0.5f;  // radius in metres, 0 when straight
  };
  std::vector<RoadNav> road_nav_;
  std::vector<uint8_t> is_toll_road_;
  std::vector<int> space_of_road_;  // Parking Lot: space index of a destination road, or -1

  std::vector<Vehicle> vehicles_;
  std::vector<int> free_slots_;       // collision slots not in use
  std::vector<AgentId> space_owner_;  // Parking Lot reservations, -1 free
  AgentId next_id_ = 0;
  int shared_toll_obs_count_ = 0;  // see Observe
  int step_ = 0;
  bool done_ = false;

  std::vector<AgentId> active_ids_;
  std::vector<int> active_index_;  // vehicles_ index of each active id
  std::vector<float> active_obs_;
  StepBatch batch_;
  std::vector<Box2> boxes_;                   // lidar-visible boxes, rebuilt per step
  BoxGrid continuous_grid_, all_lines_grid_;  // the same, bucketed (BuildStatics)
  mutable std::vector<Box2> near_lines_;      // ComputeObservation's scratch
  std::vector<int> box_owner_;                // vehicle index per box, -1 for booths
  std::vector<struct Contact> contacts_;
  std::vector<struct FleetContact> fleet_contacts_;
  std::vector<int> vehicle_of_slot_;  // collision slot -> vehicles_ index, during a step
  ReferenceStats reference_stats_;
  mutable Timing timing_;  // ComputeObservation (const) adds its lidar time
  bool timing_enabled_ = false;
};

// Hash of an episode's trajectory, fed one step at a time (determinism checks).
uint64_t HashStep(uint64_t seed_hash, const StepBatch& step);

}  // namespace copo::sim
