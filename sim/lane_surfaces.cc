#include "sim/lane_surfaces.h"

#include <btBulletCollisionCommon.h>

#include <algorithm>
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

  // A lane surface box as the query sees it: its footprint and its rank in the tree.
  struct Box {
    int lane, rank, body;
    double cx, cy, c, s, hx, hy;
  };
  std::vector<Box> boxes;
  double lo_x = 0, lo_y = 0, cell = 4;
  int nx = 0, ny = 0;
  std::vector<std::vector<int>> grid;                // box indices per cell
  mutable std::vector<std::pair<int, int>> scratch;  // (rank, lane)

  void Index();
  bool RayHitsBody(int body, Vec2 p) const;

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
    obj->setUserIndex2(static_cast<int>(map_bodies.size()));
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
  // PGBlock.create_in_world: each lane's surfaces, then the lines it builds.
  for (int rid : order) {
    const Road& road = net.road(rid);
    for (int lid : road.lanes) {
      const Lane& lane = net.lane(lid);
      w.Surfaces(lane);
      if (MetaDriveBuildsLine(road, lane, /*left=*/true))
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
      obj->setUserIndex2(-1);
      w.world.addCollisionObject(obj.get(), btBroadphaseProxy::SensorTrigger,
                                 btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::SensorTrigger);
      w.detectors.push_back(std::move(obj));
    }
    w.shapes.push_back(std::move(cylinder));
    for (auto& b : w.map_bodies) w.world.removeCollisionObject(b.get());
    for (auto& b : w.map_bodies) w.Insert(b.get());
  }
  w.Index();
}

bool LaneSurfaceWorld::Impl::RayHitsBody(int body, Vec2 p) const {
  struct Any : btCollisionWorld::RayResultCallback {
    btScalar addSingleResult(btCollisionWorld::LocalRayResult&, bool) override {
      hit = true;
      return m_closestHitFraction;
    }
    bool hit = false;
  } cb;
  const float x = static_cast<float>(p.x), y = static_cast<float>(p.y);
  // The broadphase first keeps the leaves whose bounds hold the ray (btRayAabb2).
  const btBroadphaseProxy* proxy = map_bodies[body]->getBroadphaseHandle();
  if (x < proxy->m_aabbMin.x() || x > proxy->m_aabbMax.x() || y < proxy->m_aabbMin.y() ||
      y > proxy->m_aabbMax.y())
    return false;
  btTransform from, to;
  from.setIdentity();
  to.setIdentity();
  from.setOrigin(btVector3(x, y, 1.0f));
  to.setOrigin(btVector3(x, y, -1.0f));
  const btCollisionObject* obj = map_bodies[body].get();
  btCollisionWorld::rayTestSingle(from, to, const_cast<btCollisionObject*>(obj),
                                  obj->getCollisionShape(), obj->getWorldTransform(), cb);
  return cb.hit;
}

void LaneSurfaceWorld::Impl::Index() {
  // Rank every leaf in rayTestInternal's visiting order: a stack, childs[0] pushed first.
  std::vector<int> rank_of(map_bodies.size(), -1);
  std::vector<const btDbvtNode*> stack;
  if (broadphase.m_sets[0].m_root) stack.push_back(broadphase.m_sets[0].m_root);
  int rank = 0;
  while (!stack.empty()) {
    const btDbvtNode* node = stack.back();
    stack.pop_back();
    if (node->isinternal()) {
      stack.push_back(node->childs[0]);
      stack.push_back(node->childs[1]);
      continue;
    }
    const auto* proxy = static_cast<const btBroadphaseProxy*>(node->data);
    const auto* obj = static_cast<const btCollisionObject*>(proxy->m_clientObject);
    if (obj->getUserIndex2() >= 0) rank_of[obj->getUserIndex2()] = rank;
    ++rank;
  }
  double hi_x = -1e300, hi_y = -1e300;
  lo_x = lo_y = 1e300;
  for (size_t i = 0; i < map_bodies.size(); ++i) {
    const btCollisionObject& obj = *map_bodies[i];
    if (obj.getUserIndex() < 0) continue;
    const auto& shape = static_cast<const btBoxShape&>(*obj.getCollisionShape());
    const btVector3 half = shape.getHalfExtentsWithMargin();  // (length, thickness, width) / 2
    const btTransform& t = obj.getWorldTransform();
    const btVector3 along = t.getBasis().getColumn(0);
    Box b;
    b.lane = obj.getUserIndex();
    b.rank = rank_of[i];
    b.body = static_cast<int>(i);
    b.cx = t.getOrigin().x();
    b.cy = t.getOrigin().y();
    const double n = std::sqrt(double(along.x()) * along.x() + double(along.y()) * along.y());
    b.c = along.x() / n;
    b.s = along.y() / n;
    b.hx = half.x();
    b.hy = half.z();
    boxes.push_back(b);
    btVector3 mn, mx;
    obj.getCollisionShape()->getAabb(t, mn, mx);
    lo_x = std::min(lo_x, double(mn.x()));
    lo_y = std::min(lo_y, double(mn.y()));
    hi_x = std::max(hi_x, double(mx.x()));
    hi_y = std::max(hi_y, double(mx.y()));
  }
  if (boxes.empty()) return;
  nx = static_cast<int>((hi_x - lo_x) / cell) + 1;
  ny = static_cast<int>((hi_y - lo_y) / cell) + 1;
  grid.assign(static_cast<size_t>(nx) * ny, {});
  for (size_t i = 0; i < boxes.size(); ++i) {
    const Box& b = boxes[i];
    const double ex = std::fabs(b.c) * b.hx + std::fabs(b.s) * b.hy;
    const double ey = std::fabs(b.s) * b.hx + std::fabs(b.c) * b.hy;
    const int x0 = static_cast<int>((b.cx - ex - lo_x) / cell),
              x1 = static_cast<int>((b.cx + ex - lo_x) / cell);
    const int y0 = static_cast<int>((b.cy - ey - lo_y) / cell),
              y1 = static_cast<int>((b.cy + ey - lo_y) / cell);
    for (int y = std::max(0, y0); y <= std::min(ny - 1, y1); ++y)
      for (int x = std::max(0, x0); x <= std::min(nx - 1, x1); ++x)
        grid[static_cast<size_t>(y) * nx + x].push_back(static_cast<int>(i));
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
  const Impl& w = *impl_;
  const int x = static_cast<int>(std::floor((p.x - w.lo_x) / w.cell));
  const int y = static_cast<int>(std::floor((p.y - w.lo_y) / w.cell));
  if (x < 0 || y < 0 || x >= w.nx || y >= w.ny) return;
  auto& found = w.scratch;
  found.clear();
  for (int i : w.grid[static_cast<size_t>(y) * w.nx + x]) {
    const Impl::Box& b = w.boxes[i];
    const double dx = p.x - b.cx, dy = p.y - b.cy;
    const double out =
        std::max(std::fabs(dx * b.c + dy * b.s) - b.hx, std::fabs(dy * b.c - dx * b.s) - b.hy);
    // Bullet's ray test (btSubsimplexConvexCast) accepts points up to about a centimetre
    // outside a box; within 5 cm of its sides the answer is Bullet's own.
    if (out > 0.05 || (out > -0.05 && !w.RayHitsBody(b.body, p))) continue;
    found.push_back({b.rank, b.lane});
  }
  std::sort(found.begin(), found.end());
  for (const auto& [rank, lane] : found) lanes->push_back(lane);
}

void LaneSurfaceWorld::HitsByRayTest(Vec2 p, std::vector<int>* lanes) const {
  lanes->clear();
  LaneHits cb;
  cb.out = lanes;
  const float x = static_cast<float>(p.x), y = static_cast<float>(p.y);
  impl_->world.rayTest(btVector3(x, y, 1.0f), btVector3(x, y, -1.0f), cb);
}

}  // namespace copo::sim
