// Collision detection on Bullet: vehicles, dead vehicles, booths, continuous lines and
// curbs as boxes; each substep reports which vehicles touch what. Only this module and
// sim/*.cc include Bullet headers.
#pragma once

#include <memory>
#include <vector>

#include "sim/geometry.h"

namespace copo::sim {

enum class BodyKind : int { kVehicle = 0, kBooth = 1, kLine = 2, kCurb = 3 };

struct Contact {
  int vehicle;  // slot of a vehicle
  BodyKind other_kind;
  int other;  // vehicle slot when other_kind == kVehicle, else a static index
};

class CollisionWorld {
 public:
  // `vehicle_slots`: the most vehicles present at once.
  CollisionWorld(int vehicle_slots, double vehicle_length, double vehicle_width,
                 double vehicle_height);
  ~CollisionWorld();
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  // Static boxes: added once, when the scenario is built.
  void AddStaticBox(BodyKind kind, Vec2 center, double heading, double length, double width,
                    double height);
  int num_static() const;

  void PlaceVehicle(int slot, Vec2 pos, double heading);  // adds the slot if absent
  void RemoveVehicle(int slot);
  void RemoveAllVehicles();

  // Runs the broad and narrow phase; fills the touching pairs (each vehicle-vehicle pair
  // once, with the smaller slot as `vehicle`).
  void Detect(std::vector<Contact>* out);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace copo::sim

namespace copo::sim {

// The machine's reference figure for `copo bench sim`: nanoseconds per Bullet rayTest of
// `range` metres in a world of `boxes` vehicle-sized boxes scattered over 100 m x 100 m.
double MeasureBulletRayTestNs(int boxes, double range, int rays);

}  // namespace copo::sim
