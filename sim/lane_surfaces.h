// MetaDrive 0.2.5's static physics world, rebuilt body for body in a Bullet collision world,
// so that a vertical ray finds the lane surfaces under a point in the order Bullet lists
// them (utils/scene_utils.py ray_localization: `vehicle.lane` is the first such lane of
// the route, and `on_lane` is any lane surface under the car).
//
// The world holds what MetaDrive's static world holds: every lane's surface boxes (1.2 m
// wider than the lane; a straight lane one box 0.1 m longer than the lane, an arc int(L / 4)
// chord boxes of 1.3 L / n + 0.1 m, component/lane/abs_lane.py construct_lane_in_block and
// straight_lane.py), its lane-line boxes and sidewalk boxes, in the order the map's blocks
// create them (PGBlock.create_in_world: roads in the block graph's order, lanes by index),
// and the lidars' 40 m detector cylinders (component/vehicle_module/lidar.py:31-36) that
// every vehicle ever built leaves at the origin. btDbvtBroadphase lists ray hits in the
// depth-first order of its tree, which follows the insertion order; a new map is inserted
// each reset into a tree that already holds one detector per vehicle of the first episode
// (map_manager: the MARL map managers build a new map at every reset), so the world here is
// built as it stands from the second episode on: map, detectors, map removed, map again.
#pragma once

#include <memory>
#include <vector>

#include "sim/geometry.h"

namespace copo::sim {

struct ScenarioMap;

class LaneSurfaceWorld {
 public:
  struct Options {
    // Lidar detector cylinders in the tree (one per vehicle MetaDrive built: num_agents).
    int detectors = 0;
    double detector_radius = 40;  // the lidar range
    double line_width = 0.075;    // DrivableAreaProperty.LANE_LINE_WIDTH / 2
  };
  LaneSurfaceWorld(const ScenarioMap& map, const Options& options);
  ~LaneSurfaceWorld();
  LaneSurfaceWorld(const LaneSurfaceWorld&) = delete;
  LaneSurfaceWorld& operator=(const LaneSurfaceWorld&) = delete;

  // The lanes whose surface boxes a vertical ray through p (z 1 -> -1) hits, in the order
  // Bullet's rayTest reports them; a lane appears once per box hit. That order is the
  // depth-first order of the broadphase tree (btDbvt::rayTestInternal visits childs[1]
  // before childs[0]), read once after the tree is built: the boxes under p sorted by it.
  void Hits(Vec2 p, std::vector<int>* lanes) const;
  // The same from Bullet's own btCollisionWorld::rayTest (several times slower; tests).
  void HitsByRayTest(Vec2 p, std::vector<int>* lanes) const;
  // Number of bodies in the world (surfaces, lines, sidewalks, detectors).
  int num_bodies() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace copo::sim
