#include "sim/lane_surfaces.h"

#include <btBulletCollisionCommon.h>

#include <cmath>

#include "sim/scenario.h"

namespace copo::sim {
namespace {

// MetaDrive 0.2.5's DrivableAreaProperty (constants.py) and component/lane/abs_lane.py.
constexpr double kSidewalkLineDist = 0.6;  // SIDEWALK_LINE_DIST
constexpr double kSidewalkWidth = 3.0;     // SIDEWALK_WIDTH
constexpr double kSidewalkLength = 3.0;    // SIDEWALK_LENGTH
// SIDEWALK_THICKNESS x (1 + 0.1 x rand): the mean draw. Its height moves no body's centre.
constexpr double kSidewalkThickness = 0.4 * 1.05;
constexpr double kSegment = 4.0;             // LANE_SEGMENT_LENGTH (surfaces and lines)
constexpr double kStripe = 1.5;              // STRIPE_LENGTH
constexpr double kLineGhostHeight = 1.0;     // LANE_LINE_GHOST_HEIGHT
constexpr double kDetectorHalfHeight = 2.5;  // BulletCylinderShape(distance, 5)

}  // namespace

struct LaneSurfaceWorld::Impl {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btCollisionWorld world{&dispatcher, &broadphase, &config};
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btCollisionObject>> map_bodies;  // in MetaDrive's order
  std::vector<std::unique_ptr<btCollisionObject>> detectors;
  double line_width = 0.075;

  ~Impl() {
    for (auto& b : map_bodies) world.removeCollisionObject(b.get());
    for (auto& b : detectors) world.removeCollisionObject(b.get());
  }

  // A body as a Panda3D node of MetaDrive's places it: `lane` >= 0 marks a lane surface.
  void Add(std::unique_ptr<btCollisionShape> shape, const btTransform& pose, int lane) {
    auto obj = std::make_unique<btCollisionObject>();
    obj->setCollisionShape(shape.get());
    obj->setWorldTransform(pose);
    obj->setUserIndex(lane);
    shapes.push_back(std::move(shape));
    map_bodies.push_back(std::move(obj));
  }

  // AbstractLane.construct_lane_segment: a box (length + 0.1) x width, 0.2 thick, its top
  // at the road, turned by `theta` (Panda3D's heading, which is this frame's).
  void LaneSegment(int lane, Vec2 middle, double width, double length, double theta) {
    length += 0.1;
    auto shape = std::make_unique<btBoxShape>(btVector3(length / 2, 0.1, width / 2));
    // LQuaternionf(cos(t/2) cos(-pi/4), cos(t/2) sin(-pi/4), -sin(t/2) cos(-pi/4),
    //              sin(t/2) cos(-pi/4)): the heading after a -90 deg turn about x.
    const float c = static_cast<float>(std::cos(theta / 2)),
                s = static_cast<float>(std::sin(theta / 2));
    const float k = static_cast<float>(std::cos(-M_PI / 4)),
                ks = static_cast<float>(std::sin(-M_PI / 4));
    btTransform pose;
    pose.setIdentity();
    pose.setOrigin(btVector3(static_cast<float>(middle.x), static_cast<float>(middle.y), -0.1f));
    pose.setRotation(btQuaternion(c * ks, -s * k, s * k, c * k));
    Add(std::move(shape), pose, lane);
  }

  static btTransform Yaw(Vec2 at, double z, double theta) {
    btTransform pose;
    pose.setIdentity();
    pose.setOrigin(
        btVector3(static_cast<float>(at.x), static_cast<float>(at.y), static_cast<float>(z)));
    pose.setRotation(btQuaternion(0, 0, static_cast<float>(std::sin(theta / 2)),
                                  static_cast<float>(std::cos(theta / 2))));
    return pose;
  }

  // construct_lane_in_block (abs_lane.py:117-132, straight_lane.py:74-84).
  void Surfaces(const Lane& lane) {
    const LaneShape& sh = lane.shape;
    const double length = sh.length();
    const double width = lane.width + 2 * kSidewalkLineDist;
    auto chord_heading = [](Vec2 a, Vec2 b) { return std::atan2(b.y - a.y, b.x - a.x); };
    if (!sh.is_arc()) {
      const Vec2 middle = sh.Position(length / 2, 0);
      LaneSegment(lane.id, middle, width, length, chord_heading(middle, sh.Position(length, 0)));
      return;
    }
    const int n = static_cast<int>(length / kSegment);
    if (n == 0) {
      // An arc shorter than 4 m: one box of its length, turned by MetaDrive's own heading
      // (heading_theta_at, not negated into Panda3D's frame): mirrored about the x axis.
      LaneSegment(lane.id, sh.Position(length / 2, 0), width, length, -sh.HeadingAt(length / 2));
      return;
    }
    for (int i = 0; i < n; ++i) {
      const Vec2 middle = sh.Position(length * (i + 0.5) / n, 0);
      const Vec2 end = sh.Position(length * (i + 1) / n, 0);
      LaneSegment(lane.id, middle, width, length * 1.3 / n, chord_heading(middle, end));
    }
  }

  // construct_lane_line_segment: a ghost box on the chord, 1 m tall about z 0.5.
  void LineSegment(Vec2 a, Vec2 b) {
    const Vec2 ab = b - a;
    const double length = ab.Norm();
    if (length <= 0) return;
    auto shape =
        std::make_unique<btBoxShape>(btVector3(length / 2, line_width / 2, kLineGhostHeight));
    Add(std::move(shape), Yaw((a + b) * 0.5, kLineGhostHeight / 2, std::atan2(ab.y, ab.x)), -1);
  }

  // construct_continuous_line / construct_broken_line / MetaDriveLane.construct_sidewalk at
  // lateral d (this frame's: positive to the left).
  void Line(const Lane& lane, double d, LineType type, bool sidewalk) {
    const LaneShape& sh = lane.shape;
    const double length = sh.length();
    if (type == LineType::kNone) return;
    if (IsContinuous(type)) {
      const int n = static_cast<int>(length / kSegment);
      if (n == 0) LineSegment(sh.Position(0, d), sh.Position(length, d));
      for (int i = 0; i < n; ++i)
        LineSegment(sh.Position(kSegment * i, d),
                    sh.Position(i == n - 1 ? length : kSegment * (i + 1), d));
    } else {
      const int n = static_cast<int>(length / (2 * kStripe));
      for (int i = 0; i < n; ++i)
        LineSegment(sh.Position(2 * kStripe * i, d),
                    sh.Position(i == n - 1 ? length - kStripe : 2 * kStripe * i + kStripe, d));
    }
    if (!sidewalk) return;
    // The factor goes by the lane's bend direction only (MetaDrive's direction 1, a
    // clockwise arc here, shrinks it); the push is along the chord's right normal here
    // (MetaDrive's (-dy, dx) in its mirrored frame), whichever side the line is on.
    double factor = 1;
    if (sh.is_arc()) {
      const double r = sh.radius();
      factor = sh.sweep() < 0 ? 1 - kSidewalkLineDist / r
                              : (1 + kSidewalkWidth / r) * (1 + kSidewalkLineDist / r);
    }
    const int n = static_cast<int>(length / kSidewalkLength);
    for (int i = 0; i < n; ++i) {
      const Vec2 a = sh.Position(i * kSidewalkLength, d);
      const Vec2 b = sh.Position(i == n - 1 ? length : (i + 1) * kSidewalkLength, d);
      const Vec2 ab = b - a;
      const double len = ab.Norm();
      if (len < 0.1) continue;
      const Vec2 right{ab.y / len, -ab.x / len};
      const Vec2 middle = (a + b) * 0.5 + right * (kSidewalkWidth / 2 + kSidewalkLineDist);
      auto shape = std::make_unique<btBoxShape>(btVector3(0.5, 0.5, 0.5));
      shape->setLocalScaling(btVector3(static_cast<float>(len * factor),
                                       static_cast<float>(kSidewalkWidth),
                                       static_cast<float>(kSidewalkThickness)));
      Add(std::move(shape), Yaw(middle, 0, std::atan2(ab.y, ab.x)), -1);
    }
  }

  void Insert(btCollisionObject* obj) {
    // btDiscreteDynamicsWorld::addRigidBody's groups for a static body; a ghost's differ,
    // which moves nothing in the tree.
    world.addCollisionObject(obj, btBroadphaseProxy::StaticFilter,
                             btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);
  }
};

LaneSurfaceWorld::LaneSurfaceWorld(const ScenarioMap& map, const Options& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& w = *impl_;
  w.line_width = options.line_width;
  const RoadNetwork& net = map.net;
  std::vector<int> order = map.surface_order;
  if (order.empty())
    for (int r = 0; r < net.num_roads(); ++r) order.push_back(r);
  // PGBlock.create_in_world: each lane's surfaces, then its lines; lane 0 of a positive
  // road builds both of its lines, every other lane only its right one (the left one is
  // its neighbour's right, or the centre line of the positive road).
  for (int rid : order) {
    const Road& road = net.road(rid);
    for (int lid : road.lanes) {
      const Lane& lane = net.lane(lid);
      w.Surfaces(lane);
      if (lane.index == 0 && !road.negative)
        w.Line(lane, lane.width / 2, lane.left, lane.curb_left);
      w.Line(lane, -lane.width / 2, lane.right, lane.curb_right);
    }
  }
  for (auto& b : w.map_bodies) w.Insert(b.get());
  if (options.detectors > 0) {
    // The first episode's vehicles add their lidars' cylinders (at the origin; the static
    // world is never stepped, so their bounds never move); the next reset's map goes into
    // the tree they left.
    auto cylinder = std::make_unique<btCylinderShapeZ>(
        btVector3(options.detector_radius, options.detector_radius, kDetectorHalfHeight));
    for (int i = 0; i < options.detectors; ++i) {
      auto obj = std::make_unique<btCollisionObject>();
      obj->setCollisionShape(cylinder.get());
      obj->setUserIndex(-1);
      w.world.addCollisionObject(obj.get(), btBroadphaseProxy::SensorTrigger,
                                 btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::SensorTrigger);
      w.detectors.push_back(std::move(obj));
    }
    w.shapes.push_back(std::move(cylinder));
    for (auto& b : w.map_bodies) w.world.removeCollisionObject(b.get());
    for (auto& b : w.map_bodies) w.Insert(b.get());
  }
}

LaneSurfaceWorld::~LaneSurfaceWorld() = default;

int LaneSurfaceWorld::num_bodies() const {
  return static_cast<int>(impl_->map_bodies.size() + impl_->detectors.size());
}

namespace {
// btCollisionWorld::AllHitsRayResultCallback's order, kept to the lane surfaces.
struct LaneHits : btCollisionWorld::RayResultCallback {
  std::vector<int>* out = nullptr;
  bool needsCollision(btBroadphaseProxy* proxy) const override {
    return static_cast<const btCollisionObject*>(proxy->m_clientObject)->getUserIndex() >= 0;
  }
  btScalar addSingleResult(btCollisionWorld::LocalRayResult& hit, bool) override {
    out->push_back(hit.m_collisionObject->getUserIndex());
    return m_closestHitFraction;
  }
};
}  // namespace

void LaneSurfaceWorld::Hits(Vec2 p, std::vector<int>* lanes) const {
  lanes->clear();
  LaneHits cb;
  cb.out = lanes;
  const float x = static_cast<float>(p.x), y = static_cast<float>(p.y);
  impl_->world.rayTest(btVector3(x, y, 1.0f), btVector3(x, y, -1.0f), cb);
}

}  // namespace copo::sim
