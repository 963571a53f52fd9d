#include "sim/collision.h"

#include <btBulletCollisionCommon.h>

#include <chrono>

namespace copo::sim {

namespace {
constexpr int kGroupVehicle = 1;
constexpr int kGroupStatic = 2;
}  // namespace

struct CollisionWorld::Impl {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btCollisionWorld world{&dispatcher, &broadphase, &config};
  btBoxShape vehicle_shape;
  std::vector<std::unique_ptr<btBoxShape>> static_shapes;
  std::vector<std::unique_ptr<btCollisionObject>> statics;
  std::vector<std::unique_ptr<btCollisionObject>> vehicles;
  std::vector<bool> present;
  double vehicle_half_height;

  explicit Impl(btVector3 half) : vehicle_shape(half), vehicle_half_height(half.z()) {}
};

static btTransform Pose(Vec2 c, double heading, double z) {
  btTransform t;
  t.setIdentity();
  t.setOrigin(btVector3(c.x, c.y, z));
  t.setRotation(btQuaternion(btVector3(0, 0, 1), heading));
  return t;
}

CollisionWorld::CollisionWorld(int vehicle_slots, double vehicle_length, double vehicle_width,
                               double vehicle_height)
    : impl_(std::make_unique<Impl>(
          btVector3(vehicle_length / 2, vehicle_width / 2, vehicle_height / 2))) {
  // Only moving vehicles need their bounds refreshed each substep.
  impl_->world.setForceUpdateAllAabbs(false);
  impl_->vehicle_shape.setMargin(0.0);
  for (int i = 0; i < vehicle_slots; ++i) {
    auto obj = std::make_unique<btCollisionObject>();
    obj->setCollisionShape(&impl_->vehicle_shape);
    obj->setUserIndex(static_cast<int>(BodyKind::kVehicle));
    obj->setUserIndex2(i);
    obj->setCollisionFlags(obj->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
    obj->setActivationState(DISABLE_DEACTIVATION);
    impl_->vehicles.push_back(std::move(obj));
  }
  impl_->present.assign(vehicle_slots, false);
}

CollisionWorld::~CollisionWorld() {
  RemoveAllVehicles();
  for (auto& s : impl_->statics) impl_->world.removeCollisionObject(s.get());
}

void CollisionWorld::AddStaticBox(BodyKind kind, Vec2 center, double heading, double length,
                                  double width, double height) {
  auto shape = std::make_unique<btBoxShape>(btVector3(length / 2, width / 2, height / 2));
  shape->setMargin(0.0);
  auto obj = std::make_unique<btCollisionObject>();
  obj->setCollisionShape(shape.get());
  obj->setWorldTransform(Pose(center, heading, height / 2));
  obj->setUserIndex(static_cast<int>(kind));
  obj->setUserIndex2(static_cast<int>(impl_->statics.size()));
  obj->setCollisionFlags(obj->getCollisionFlags() | btCollisionObject::CF_STATIC_OBJECT);
  // Asleep, so that updateAabbs skips it: it never moves (callgrind showed the statics'
  // bounds recomputed every substep as half of the step's cost).
  obj->setActivationState(ISLAND_SLEEPING);
  // Statics only ever meet vehicles.
  impl_->world.addCollisionObject(obj.get(), kGroupStatic, kGroupVehicle);
  impl_->static_shapes.push_back(std::move(shape));
  impl_->statics.push_back(std::move(obj));
}

int CollisionWorld::num_static() const { return static_cast<int>(impl_->statics.size()); }

void CollisionWorld::PlaceVehicle(int slot, Vec2 pos, double heading) {
  btCollisionObject* obj = impl_->vehicles[slot].get();
  obj->setWorldTransform(Pose(pos, heading, impl_->vehicle_half_height));
  if (!impl_->present[slot]) {
    impl_->world.addCollisionObject(obj, kGroupVehicle, kGroupVehicle | kGroupStatic);
    impl_->present[slot] = true;
  }
  // Bounds are refreshed by the next Detect (kinematic objects stay active).
}

void CollisionWorld::RemoveVehicle(int slot) {
  if (!impl_->present[slot]) return;
  impl_->world.removeCollisionObject(impl_->vehicles[slot].get());
  impl_->present[slot] = false;
}

void CollisionWorld::RemoveAllVehicles() {
  for (int i = 0; i < static_cast<int>(impl_->vehicles.size()); ++i) RemoveVehicle(i);
}

void CollisionWorld::Detect(std::vector<Contact>* out) {
  out->clear();
  impl_->world.performDiscreteCollisionDetection();
  btDispatcher* d = impl_->world.getDispatcher();
  const int n = d->getNumManifolds();
  for (int i = 0; i < n; ++i) {
    const btPersistentManifold* m = d->getManifoldByIndexInternal(i);
    bool touching = false;
    for (int c = 0; c < m->getNumContacts() && !touching; ++c)
      touching = m->getContactPoint(c).getDistance() <= 0;
    if (!touching) continue;
    const auto* a = static_cast<const btCollisionObject*>(m->getBody0());
    const auto* b = static_cast<const btCollisionObject*>(m->getBody1());
    auto kind_a = static_cast<BodyKind>(a->getUserIndex());
    auto kind_b = static_cast<BodyKind>(b->getUserIndex());
    if (kind_a != BodyKind::kVehicle) {
      std::swap(a, b);
      std::swap(kind_a, kind_b);
    }
    if (kind_a != BodyKind::kVehicle) continue;
    int va = a->getUserIndex2(), vb = b->getUserIndex2();
    if (kind_b == BodyKind::kVehicle && vb < va) std::swap(va, vb);
    out->push_back({va, kind_b, vb});
  }
}

}  // namespace copo::sim

namespace copo::sim {

double MeasureBulletRayTestNs(int boxes, double range, int rays) {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  btCollisionWorld world(&dispatcher, &broadphase, &config);
  btBoxShape shape(btVector3(4.515 / 2, 1.852 / 2, 1.19 / 2));
  std::vector<std::unique_ptr<btCollisionObject>> objects;
  uint64_t x = 12345;
  auto next = [&x]() {  // a tiny LCG: the layout only needs to be fixed, not good
    x = x * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(x >> 11) * 0x1.0p-53;
  };
  for (int i = 0; i < boxes; ++i) {
    auto obj = std::make_unique<btCollisionObject>();
    obj->setCollisionShape(&shape);
    obj->setWorldTransform(Pose({next() * 100 - 50, next() * 100 - 50}, next() * 6.28, 1.2));
    world.addCollisionObject(obj.get());
    objects.push_back(std::move(obj));
  }
  world.updateAabbs();
  int hits = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < rays; ++i) {
    const Vec2 o{next() * 100 - 50, next() * 100 - 50};
    const Vec2 e = o + Heading(next() * 6.28) * range;
    btVector3 from(o.x, o.y, 1.2), to(e.x, e.y, 1.2);
    btCollisionWorld::ClosestRayResultCallback cb(from, to);
    world.rayTest(from, to, cb);
    hits += cb.hasHit();
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (auto& o : objects) world.removeCollisionObject(o.get());
  return hits >= 0 ? s * 1e9 / rays : 0.0;
}

}  // namespace copo::sim
