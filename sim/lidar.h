// The 72-beam lidar of docs/spec.md 1.6 as an analytic 2D ray cast against oriented boxes.
//
// Why not Bullet's rayTest: one costs about 0.9 us here, so 40 agents x 72 beams would
// cap the Roundabout near 390 env steps/s. Beams see only boxes (vehicles and booths),
// so each candidate box within range is projected to the angular interval it covers,
// and only the beams inside that interval are tested against it (a slab test).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "sim/geometry.h"

namespace copo::sim {

struct Box2 {
  Vec2 center;
  double heading = 0;
  double half_length = 0, half_width = 0;
};

// Distance along the ray origin + t * dir (|dir| = 1) to the box, or a negative number
// when the ray misses. An origin inside the box gives 0.
double RayBoxDistance(Vec2 origin, Vec2 dir, const Box2& box);

// Fills `out` (size = beams) with hit distance / range, 1 where nothing is within range.
// Beam k points at heading - k * 2pi / beams: clockwise from the front, as MetaDrive's
// lidar runs in its mirrored frame (component/vehicle_module/distance_detector.py), so with
// 72 beams beam 18 looks right. Box `skip` (the ego vehicle's own box) is ignored.
void CastLidar(Vec2 origin, double heading, double range, std::span<const Box2> boxes,
               std::span<float> out, int skip = -1);

// Static boxes (lane lines) bucketed on a uniform grid, so that a detector only tests the
// boxes near it: the Tollgate has thousands of line pieces.
class BoxGrid {
 public:
  void Build(std::vector<Box2> boxes, double cell = 10.0);
  // Boxes that may lie within `range` of p, each once, into `out` (cleared first).
  void Near(Vec2 p, double range, std::vector<Box2>* out) const;
  size_t size() const { return boxes_.size(); }

 private:
  std::vector<Box2> boxes_;
  std::vector<std::vector<int>> cells_;
  double cell_ = 10, x0_ = 0, y0_ = 0;
  int nx_ = 0, ny_ = 0;
  mutable std::vector<unsigned> seen_;
  mutable unsigned stamp_ = 0;
};

// MetaDrive's lidar detector mask: MetaDrive casts a lidar beam only when it lies inside it,
// and a beam outside reads 1.0 whatever it would have hit (distance_detector.py perceive,
// :30 and :36-49). The mask is the union, over the objects near the lidar, of the beams
// around the direction to each object's centre within asin(half_span / d), d the distance
// between the centres; an object whose centre is nearer than half_span opens every beam
// (component/vehicle_module/lidar.py Lidar._get_lidar_mask, :107-135). half_span is
// (L + W) / 2 of the ego's car for every object: the other cars are the ego's type, and an
// object without LENGTH / WIDTH (MetaDrive's TollGateBuilding) takes the ego's (:116-117),
// so a 10 m booth is masked as if it were a car. Which objects count:
enum class MaskCandidates {
  // MetaDrive 0.2.5: those whose body meets a cylinder of radius `range` about the lidar
  // (lidar.py get_surrounding_objects, :137-152), i.e. whose box comes within range.
  kBroadPhase,
  // pgdrive of mid 2021 (scene_creator/vehicle_module/distance_detector.py
  // DetectorMask.update_mask): those whose centre lies within range + 2 x half_span.
  kCentreDistance,
};
// The mask can only hide a beam whose hit is not a car of the ego's size: such a car spans at
// most asin(half diagonal / d) < asin(half_span / d) about its centre (tests/sim/
// lidar_mask_test.cc), so it hides nothing unless some other object is within range.
// Fills `mask` (size = beams, the beam order of CastLidar) with 1 for the beams cast.
// Object `skip` (the ego's own box) is ignored.
void LidarDetectorMask(Vec2 origin, double heading, double range, double half_span,
                       MaskCandidates candidates, std::span<const Box2> objects,
                       std::span<uint8_t> mask, int skip = -1);

// Distance from p to the box (0 inside it).
double BoxDistance(Vec2 p, const Box2& box);

// True when two boxes overlap (separating axis test).
bool BoxesOverlap(const Box2& a, const Box2& b);

}  // namespace copo::sim
