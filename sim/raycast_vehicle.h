// MetaDrive 0.2.5's vehicle dynamics: Bullet's own btRaycastVehicle with the parameters of
// its StaticDefaultVehicle (component/vehicle/base_vehicle.py, vehicle_type.py,
// utils/space.py STATIC_BASE_VEHICLE), set up as Panda3D's BulletVehicle does.
//
// Every vehicle is a rigid chassis in one Bullet dynamics world per environment, stepped at
// the 0.02 s physics substep. With chassis contacts on (MetaDrive's rule), the chassis
// collide with each other and with the toll booths in this world and bounce, and Contacts()
// reports the pairs that touch; lines and sidewalks are found by CollisionWorld. With them
// off, the chassis meet the ground only and CollisionWorld finds every crash. The road is
// the flat plane z = 0, so the wheel rays meet it analytically (GroundRaycaster) instead of
// through a broadphase query. The world frame is this simulator's (MetaDrive's Panda3D
// world: x, y with y to the left of x, z up).
#pragma once

#include <memory>
#include <vector>

#include "sim/geometry.h"
#include "sim/vehicle.h"

namespace copo::sim {

// The numbers of MetaDrive 0.2.5's StaticDefaultVehicle and of Bullet's defaults that
// Panda3D leaves in place (rest length, max suspension force).
struct RaycastVehicleParams {
  double half_width = 0.926, half_length = 2.255, half_height = 0.595;  // chassis box, m
  double box_z = 0.595;             // box centre above the body origin (centre of mass), m
  double mass = 1100;               // kg
  double wheel_x = 0.815;           // LATERAL_TIRE_TO_CENTER
  double front_y = 1.05234;         // FRONT_WHEELBASE
  double rear_y = 1.4166;           // REAR_WHEELBASE
  double wheel_radius = 0.313;      // TIRE_RADIUS
  double wheel_to_axis = 0.2;       // CHASSIS_TO_WHEEL_AXIS: connection height = r - 0.2
  double rest_length = 0.4;         // Panda3D BulletVehicle::create_wheel
  double max_travel_cm = 15;        // SUSPENSION_LENGTH
  double stiffness = 40;            // SUSPENSION_STIFFNESS (Bullet scales it by mass)
  double damping_relaxation = 4.8;  // wheels damping relaxation
  double damping_compression = 1.2;
  double friction_slip = 0.9;  // wheel_friction
  double roll_influence = 0.5;
  double max_suspension_force = 6000;  // btVehicleTuning default, N
  double max_engine_force = 800;       // per wheel, all four driven
  double max_brake = 150;              // per wheel: an impulse per physics step in Bullet
  double coast_brake = 2.0;            // set whenever throttle >= 0 (_apply_throttle_brake)
  double max_steering_deg = 40;        // front wheels
  double max_speed_kmh = 80;           // no engine force above
  double spawn_height = 0.595 + 1.0;   // BaseVehicle.reset: HEIGHT / 2 + 1 above the road
  // The rolling-friction (brake) impulse of Bullet 2.83.7, which Panda3D's wheels (and so
  // MetaDrive and pgdrive) link: each wheel's impulse is the one that would stop the car at
  // that wheel alone, not divided by the wheels on the ground as in Bullet 3.x, so below its
  // cap (under 1 m/s at full brake) the four wheels together overshoot and a braked car
  // never comes to rest: it jitters under 1 km/h and creeps backwards. false: the linked
  // Bullet's own rule (the env's setting, env.bullet_2_83_rolling_friction, defaults to
  // MetaDrive's).
  bool bullet_2_83_rolling_friction = false;
};

// The vehicle of PGDrive's multi-agent envs before 2021-08-11, which the CoPO authors'
// published populations were trained with (env.pgdrive_2021_vehicle): the body of
// pgdrive/scene_creator/vehicle/base_vehicle.py (_add_chassis, _create_wheel) with
// VehicleParameterSpace.BASE_VEHICLE (utils/pg_space.py) and the vehicle_config of
// PGDriveEnvV2 (envs/pgdrive_env_v2.py), which MultiAgentPGDrive extended then: a 4 x 1.5 x
// 1 m box 0.6 m above an 800 kg body, 0.25 m tyres, 40 cm / 30 suspension, roll influence
// 1.5, friction 0.8, 1000 N per wheel, brake 100. Same steering (40 deg) and 80 km/h limit.
RaycastVehicleParams Pgdrive2021Vehicle();

// A touch found in the last substep: two chassis, or a chassis and a booth (other < 0).
struct FleetContact {
  int slot = -1, other = -1;
};

// The vehicles of one environment, by collision slot.
class RaycastFleet {
 public:
  // chassis_contacts: the chassis collide with each other and with the static boxes.
  RaycastFleet(int slots, const RaycastVehicleParams& params = {}, bool chassis_contacts = false);
  ~RaycastFleet();
  RaycastFleet(const RaycastFleet&) = delete;
  RaycastFleet& operator=(const RaycastFleet&) = delete;

  // Puts the vehicle of `slot` at (pos, heading). A spawned vehicle (drop = true) starts
  // at rest spawn_height above the road and falls onto its wheels, as MetaDrive's do; a
  // placed one (drop = false) starts at its settled height moving at `speed` m/s.
  void Spawn(int slot, Vec2 pos, double heading, double speed, bool drop);
  // Takes the vehicle out of the world (it keeps its last state, frozen).
  void Remove(int slot);
  // A vehicle that ended: it stays in the world where it is, an immovable obstacle to the
  // others (MetaDrive's set_static at finish), with no engine, wheels or speed.
  void MakeStatic(int slot);
  // A toll booth: a static box (length along heading, width across, half its height up and
  // down from the road: MetaDrive's invisible wall, scene_utils.py:281-316).
  void AddStaticBox(Vec2 center, double heading, double length, double width, double half_height);
  void RemoveAll();
  bool active(int slot) const;

  // MetaDrive's BaseVehicle._set_action for one env step: front wheels at steer x 40 deg;
  // throttle >= 0 drives all four wheels with 800 x throttle N (none above 80 km/h, judged
  // now) against the coasting brake 2; throttle < 0 brakes with 150 x |throttle|, or,
  // where reversing is allowed, drives backwards with 800 x throttle.
  void SetControls(int slot, double steer, double throttle, bool allow_reverse);
  // One physics substep for every vehicle in the world.
  void Step(double dt);
  // The chassis that touch another chassis or a static box after the last Step: every pair
  // whose contact manifold holds a point (Bullet adds one when the shapes come within its
  // contact threshold, as Panda3D's contact-added callback sees them). Empty without
  // chassis contacts.
  void Contacts(std::vector<FleetContact>* out) const;

  // The vehicle's state in the plane: chassis origin, heading of its forward axis, speed
  // as the planar norm of the velocity signed by its direction, steering command.
  VehicleState State(int slot) const;
  double Height(int slot) const;   // chassis origin above the road, m
  double YawRate(int slot) const;  // rad/s, positive counter-clockwise
  int WheelsOnGround(int slot) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace copo::sim
