#include "sim/raycast_vehicle.h"

#include <BulletDynamics/ConstraintSolver/btContactConstraint.h>
#include <BulletDynamics/Vehicle/btRaycastVehicle.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace copo::sim {
namespace {

// Wheel rays against the road plane z = 0, without a broadphase query. Bullet's vehicle
// only needs a non-null object to know the wheel touches the fixed ground.
class GroundRaycaster : public btVehicleRaycaster {
 public:
  void* castRay(const btVector3& from, const btVector3& to,
                btVehicleRaycasterResult& result) override {
    if (!(from.z() >= 0 && to.z() < 0)) return nullptr;
    const btScalar t = from.z() / (from.z() - to.z());
    result.m_hitPointInWorld = from + (to - from) * t;
    result.m_hitNormalInWorld = btVector3(0, 0, 1);
    result.m_distFraction = t;
    return this;
  }
};

// btRaycastVehicle with, as an option, Bullet 2.83.7's tyre friction (Panda3D's Bullet,
// thirdparty pin 2fb92bc = tag 2.83.7). The vehicle code of 2.83.7 and 3.24 differs in one
// term only: 3.x divides the rolling-friction impulse that would bring a wheel's contact to
// rest by the number of wheels on the ground (bullet3 src/BulletDynamics/Vehicle/
// btRaycastVehicle.cpp, calcRollingFriction; 2.83.7 does not). updateFriction is the same
// steps as Bullet's: side impulses from the bilateral constraint, forward impulses from the
// engine or the rolling friction capped by the brake, both scaled down on a sliding wheel,
// then applied (with ROLLING_INFLUENCE_FIX, on in both versions). Kept in the same order of
// operations, so that it reproduces Bullet's own bits wherever the two rules agree.
class FrictionRuleVehicle : public btRaycastVehicle {
 public:
  FrictionRuleVehicle(const btVehicleTuning& tuning, btRigidBody* chassis,
                      btVehicleRaycaster* raycaster, bool bullet_2_83)
      : btRaycastVehicle(tuning, chassis, raycaster), bullet_2_83_(bullet_2_83) {}

  void updateFriction(btScalar dt) override {
    if (!bullet_2_83_) {
      btRaycastVehicle::updateFriction(dt);
      return;
    }
    const int n = getNumWheels();
    if (n == 0) return;
    forward_.resize(n);
    axle_.resize(n);
    forward_impulse_.assign(n, 0);
    side_impulse_.assign(n, 0);
    btRigidBody& chassis = *getRigidBody();
    for (int i = 0; i < n; ++i) {
      btWheelInfo& w = m_wheelInfo[i];
      auto* ground = static_cast<btRigidBody*>(w.m_raycastInfo.m_groundObject);
      if (!ground) continue;
      // The axle in the contact plane, and forward across it. 3.x keeps the right axis
      // negated in the wheel's basis and negates it back here; 2.83.7 did neither: the same
      // axle.
      const btMatrix3x3& basis = getWheelTransformWS(i).getBasis();
      const int r = getRightAxis();
      btVector3 axle = -btVector3(basis[0][r], basis[1][r], basis[2][r]);
      const btVector3& normal = w.m_raycastInfo.m_contactNormalWS;
      axle -= normal * axle.dot(normal);
      axle_[i] = axle.normalize();
      forward_[i] = normal.cross(axle_[i]);
      forward_[i].normalize();
      resolveSingleBilateral(chassis, w.m_raycastInfo.m_contactPointWS, *ground,
                             w.m_raycastInfo.m_contactPointWS, btScalar(0), axle_[i],
                             side_impulse_[i], dt);
    }
    bool sliding = false;
    for (int i = 0; i < n; ++i) {
      btWheelInfo& w = m_wheelInfo[i];
      w.m_skidInfo = 1;
      auto* ground = static_cast<btRigidBody*>(w.m_raycastInfo.m_groundObject);
      if (!ground) continue;
      forward_impulse_[i] = w.m_engineForce != 0 ? w.m_engineForce * dt
                                                 : RollingImpulse(chassis, *ground, w, forward_[i]);
      // The friction circle, the forward impulse at half weight.
      const btScalar limit = w.m_wheelsSuspensionForce * dt * w.m_frictionSlip;
      const btScalar x = forward_impulse_[i] * btScalar(0.5), y = side_impulse_[i];
      const btScalar squared = x * x + y * y;
      if (squared > limit * limit) {
        sliding = true;
        w.m_skidInfo *= limit / btSqrt(squared);
      }
    }
    if (sliding) {
      for (int i = 0; i < n; ++i) {
        if (side_impulse_[i] != 0 && m_wheelInfo[i].m_skidInfo < 1) {
          forward_impulse_[i] *= m_wheelInfo[i].m_skidInfo;
          side_impulse_[i] *= m_wheelInfo[i].m_skidInfo;
        }
      }
    }
    for (int i = 0; i < n; ++i) {
      btWheelInfo& w = m_wheelInfo[i];
      btVector3 rel = w.m_raycastInfo.m_contactPointWS - chassis.getCenterOfMassPosition();
      if (forward_impulse_[i] != 0) chassis.applyImpulse(forward_[i] * forward_impulse_[i], rel);
      if (side_impulse_[i] == 0) continue;
      auto* ground = static_cast<btRigidBody*>(w.m_raycastInfo.m_groundObject);
      const btVector3 rel_ground =
          w.m_raycastInfo.m_contactPointWS - ground->getCenterOfMassPosition();
      const btVector3 impulse = axle_[i] * side_impulse_[i];
      // Roll influence: the side impulse acts nearer the centre of mass's height.
      const btVector3 up = chassis.getCenterOfMassTransform().getBasis().getColumn(getUpAxis());
      rel -= up * (up.dot(rel) * (1.f - w.m_rollInfluence));
      chassis.applyImpulse(impulse, rel);
      ground->applyImpulse(-impulse, rel_ground);
    }
  }

 private:
  // 2.83.7's rolling friction: the impulse that stops the contact point's motion along
  // `forward` by itself, capped by the brake (no brake: no rolling friction).
  static btScalar RollingImpulse(btRigidBody& chassis, btRigidBody& ground, const btWheelInfo& w,
                                 const btVector3& forward) {
    const btVector3& at = w.m_raycastInfo.m_contactPointWS;
    const btScalar cap = w.m_brake;  // Bullet's "brake, else a default of 0"
    const btScalar inverse_mass = btScalar(1) / (chassis.computeImpulseDenominator(at, forward) +
                                                 ground.computeImpulseDenominator(at, forward));
    const btVector3 v = chassis.getVelocityInLocalPoint(at - chassis.getCenterOfMassPosition()) -
                        ground.getVelocityInLocalPoint(at - ground.getCenterOfMassPosition());
    btScalar j = -forward.dot(v) * inverse_mass;
    btSetMin(j, cap);
    btSetMax(j, -cap);
    return j;
  }

  bool bullet_2_83_;
  std::vector<btVector3> forward_, axle_;
  std::vector<btScalar> forward_impulse_, side_impulse_;
};

// Collision groups of this world. The chassis meet the ground, and with chassis contacts
// each other and the static boxes (booths).
constexpr int kChassisGroup = 1, kGroundGroup = 2, kStaticGroup = 4;
// User indices of the bodies that are not chassis (a chassis carries its slot).
constexpr int kGroundIndex = -1, kStaticIndex = -2;

}  // namespace

struct RaycastFleet::Impl {
  RaycastVehicleParams p;
  btDefaultCollisionConfiguration collision_config;
  btCollisionDispatcher dispatcher{&collision_config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  std::unique_ptr<btDiscreteDynamicsWorld> world;
  GroundRaycaster raycaster;
  btBoxShape box;
  btCompoundShape chassis_shape;
  btVector3 inertia;
  btRaycastVehicle::btVehicleTuning tuning;
  // The terrain (engine/core/terrain.py): a static plane, friction 0.9. A dropped chassis
  // lands on it when the suspension alone cannot stop the fall.
  btStaticPlaneShape ground_shape{btVector3(0, 0, 1), 0};
  std::unique_ptr<btRigidBody> ground;

  bool chassis_contacts = false;
  int chassis_mask = kGroundGroup;  // what a chassis collides with

  struct Car {
    std::unique_ptr<btRigidBody> body;
    std::unique_ptr<FrictionRuleVehicle> vehicle;
    double steer = 0;
    bool in_world = false;
    bool fixed = false;  // made static: in the world without its vehicle action
  };
  std::vector<Car> cars;
  struct StaticBox {
    std::unique_ptr<btBoxShape> shape;
    std::unique_ptr<btRigidBody> body;
  };
  std::vector<StaticBox> statics;

  Impl(const RaycastVehicleParams& params, bool contacts)
      : p(params),
        box(btVector3(params.half_width, params.half_length, params.half_height)),
        chassis_contacts(contacts),
        chassis_mask(contacts ? kGroundGroup | kChassisGroup | kStaticGroup : kGroundGroup) {
    world = std::make_unique<btDiscreteDynamicsWorld>(&dispatcher, &broadphase, &solver,
                                                      &collision_config);
    world->setGravity(btVector3(0, 0, -9.81f));
    // Panda3D's BulletWorld: 10 solver iterations, split impulse off.
    world->getSolverInfo().m_numIterations = 10;
    world->getSolverInfo().m_splitImpulse = false;
    // Panda3D wraps a shape added with an offset in a compound: the box centre sits box_z
    // above the body origin, the centre of mass (MetaDrive 0.2.5: half the height, so the
    // origin is the bottom centre of the box).
    btTransform offset;
    offset.setIdentity();
    offset.setOrigin(btVector3(0, 0, static_cast<btScalar>(params.box_z)));
    chassis_shape.addChildShape(offset, &box);
    chassis_shape.calculateLocalInertia(params.mass, inertia);
    ground = std::make_unique<btRigidBody>(
        btRigidBody::btRigidBodyConstructionInfo(0, nullptr, &ground_shape));
    ground->setFriction(0.9f);
    ground->setUserIndex(kGroundIndex);
    world->addRigidBody(ground.get(), kGroundGroup, kChassisGroup);
  }
  ~Impl() {
    for (Car& c : cars) Detach(c);
    for (StaticBox& b : statics) world->removeRigidBody(b.body.get());
    world->removeRigidBody(ground.get());
  }

  void Detach(Car& c) {
    if (!c.in_world) return;
    if (!c.fixed) world->removeAction(c.vehicle.get());
    world->removeRigidBody(c.body.get());
    c.in_world = false;
    c.fixed = false;
    c.body->setCollisionFlags(c.body->getCollisionFlags() & ~btCollisionObject::CF_STATIC_OBJECT);
  }

  double PlanarSpeed(const Car& c) const {
    const btVector3 v = c.body->getLinearVelocity();
    return std::sqrt(v.x() * v.x() + v.y() * v.y());
  }
};

RaycastVehicleParams Pgdrive2021Vehicle() {
  RaycastVehicleParams p;
  p.half_width = 0.75;  // vehicle_width 1.5, vehicle_length 4 (pgdrive_env.py)
  p.half_length = 2.0;
  p.half_height = 0.5;  // vehicle_height 1
  p.box_z = 0.6;        // chassis_height 0.3 x 2
  p.mass = 800;
  p.wheel_x = 0.8;  // tire_lateral
  p.front_y = 1.05;
  p.rear_y = 1.17;
  p.wheel_radius = 0.25;
  p.wheel_to_axis = -0.05;  // connection height tire_radius + 0.05
  p.max_travel_cm = 40;
  p.stiffness = 30;
  p.friction_slip = 0.8;
  p.roll_influence = 1.5;
  p.max_engine_force = 1000;
  p.max_brake = 100;
  p.spawn_height = 1.0;  // the chassis placed at z = 1 (BaseVehicle.reset)
  return p;
}

RaycastFleet::RaycastFleet(int slots, const RaycastVehicleParams& params, bool chassis_contacts)
    : impl_(std::make_unique<Impl>(params, chassis_contacts)) {
  impl_->cars.resize(slots);
  for (int i = 0; i < slots; ++i) {
    auto& c = impl_->cars[i];
    btRigidBody::btRigidBodyConstructionInfo info(params.mass, nullptr, &impl_->chassis_shape,
                                                  impl_->inertia);
    c.body = std::make_unique<btRigidBody>(info);
    c.body->setActivationState(DISABLE_DEACTIVATION);
    c.body->setUserIndex(i);
  }
}

RaycastFleet::~RaycastFleet() = default;

void RaycastFleet::Spawn(int slot, Vec2 pos, double heading, double speed, bool drop) {
  Impl& m = *impl_;
  const RaycastVehicleParams& p = m.p;
  Impl::Car& c = m.cars[slot];
  m.Detach(c);
  // The chassis faces its +y axis (Panda3D models): yaw by heading - 90 deg about z.
  const double rest_height = p.rest_length + p.wheel_radius - (p.wheel_radius - p.wheel_to_axis) -
                             9.81 / (4 * p.stiffness);
  btTransform t;
  t.setIdentity();
  t.setOrigin(btVector3(pos.x, pos.y, drop ? p.spawn_height : rest_height));
  t.setRotation(btQuaternion(btVector3(0, 0, 1), heading - M_PI / 2));
  c.body->setWorldTransform(t);
  c.body->setInterpolationWorldTransform(t);
  c.body->setLinearVelocity(btVector3(std::cos(heading), std::sin(heading), 0) * speed);
  c.body->setAngularVelocity(btVector3(0, 0, 0));
  c.body->clearForces();

  c.vehicle = std::make_unique<FrictionRuleVehicle>(m.tuning, c.body.get(), &m.raycaster,
                                                    p.bullet_2_83_rolling_friction);
  c.vehicle->setCoordinateSystem(0, 2, 1);  // right x, up z, forward y
  const double z = p.wheel_radius - p.wheel_to_axis;
  const btVector3 points[4] = {{static_cast<btScalar>(p.wheel_x), static_cast<btScalar>(p.front_y),
                                static_cast<btScalar>(z)},
                               {static_cast<btScalar>(-p.wheel_x), static_cast<btScalar>(p.front_y),
                                static_cast<btScalar>(z)},
                               {static_cast<btScalar>(p.wheel_x), static_cast<btScalar>(-p.rear_y),
                                static_cast<btScalar>(z)},
                               {static_cast<btScalar>(-p.wheel_x), static_cast<btScalar>(-p.rear_y),
                                static_cast<btScalar>(z)}};
  for (int i = 0; i < 4; ++i) {
    btWheelInfo& w = c.vehicle->addWheel(points[i], btVector3(0, 0, -1), btVector3(1, 0, 0),
                                         p.rest_length, p.wheel_radius, m.tuning, i < 2);
    w.m_maxSuspensionTravelCm = p.max_travel_cm;
    w.m_suspensionStiffness = p.stiffness;
    w.m_wheelsDampingRelaxation = p.damping_relaxation;
    w.m_wheelsDampingCompression = p.damping_compression;
    w.m_frictionSlip = p.friction_slip;
    w.m_rollInfluence = p.roll_influence;
    w.m_maxSuspensionForce = p.max_suspension_force;
  }
  c.vehicle->resetSuspension();
  for (int i = 0; i < 4; ++i) c.vehicle->updateWheelTransform(i, true);
  c.steer = 0;
  m.world->addRigidBody(c.body.get(), kChassisGroup, m.chassis_mask);
  m.world->addAction(c.vehicle.get());
  c.in_world = true;
}

void RaycastFleet::Remove(int slot) { impl_->Detach(impl_->cars[slot]); }

void RaycastFleet::MakeStatic(int slot) {
  Impl& m = *impl_;
  Impl::Car& c = m.cars[slot];
  if (!c.in_world || c.fixed) return;
  // Out and back in, so that the world files the body among its static ones.
  m.world->removeAction(c.vehicle.get());
  m.world->removeRigidBody(c.body.get());
  c.body->setLinearVelocity(btVector3(0, 0, 0));
  c.body->setAngularVelocity(btVector3(0, 0, 0));
  c.body->clearForces();
  c.body->setCollisionFlags(c.body->getCollisionFlags() | btCollisionObject::CF_STATIC_OBJECT);
  m.world->addRigidBody(c.body.get(), kChassisGroup, m.chassis_mask);
  c.fixed = true;
}

void RaycastFleet::AddStaticBox(Vec2 center, double heading, double length, double width,
                                double half_height) {
  Impl& m = *impl_;
  Impl::StaticBox b;
  b.shape = std::make_unique<btBoxShape>(btVector3(static_cast<btScalar>(length / 2),
                                                   static_cast<btScalar>(width / 2),
                                                   static_cast<btScalar>(half_height)));
  b.body = std::make_unique<btRigidBody>(
      btRigidBody::btRigidBodyConstructionInfo(0, nullptr, b.shape.get()));
  btTransform t;
  t.setIdentity();
  t.setOrigin(btVector3(center.x, center.y, 0));
  t.setRotation(btQuaternion(btVector3(0, 0, 1), heading));
  b.body->setWorldTransform(t);
  b.body->setUserIndex(kStaticIndex);
  m.world->addRigidBody(b.body.get(), kStaticGroup, m.chassis_contacts ? kChassisGroup : 0);
  m.statics.push_back(std::move(b));
}

void RaycastFleet::RemoveAll() {
  for (auto& c : impl_->cars) impl_->Detach(c);
}

bool RaycastFleet::active(int slot) const { return impl_->cars[slot].in_world; }

void RaycastFleet::SetControls(int slot, double steer, double throttle, bool allow_reverse) {
  const RaycastVehicleParams& p = impl_->p;
  Impl::Car& c = impl_->cars[slot];
  if (!c.in_world) return;
  steer = std::clamp(steer, -1.0, 1.0);
  throttle = std::clamp(throttle, -1.0, 1.0);
  c.steer = steer;
  const btScalar angle = static_cast<btScalar>(steer * p.max_steering_deg * M_PI / 180);
  c.vehicle->setSteeringValue(angle, 0);
  c.vehicle->setSteeringValue(angle, 1);
  const bool over_speed = impl_->PlanarSpeed(c) * 3.6 > p.max_speed_kmh;
  for (int i = 0; i < 4; ++i) {
    if (throttle >= 0) {
      c.vehicle->setBrake(static_cast<btScalar>(p.coast_brake), i);
      c.vehicle->applyEngineForce(
          over_speed ? 0 : static_cast<btScalar>(p.max_engine_force * throttle), i);
    } else if (allow_reverse) {
      c.vehicle->applyEngineForce(static_cast<btScalar>(p.max_engine_force * throttle), i);
      c.vehicle->setBrake(0, i);
    } else {
      c.vehicle->applyEngineForce(0, i);
      c.vehicle->setBrake(static_cast<btScalar>(-throttle * p.max_brake), i);
    }
  }
}

void RaycastFleet::Step(double dt) {
  impl_->world->stepSimulation(static_cast<btScalar>(dt), 1, static_cast<btScalar>(dt));
}

void RaycastFleet::Contacts(std::vector<FleetContact>* out) const {
  out->clear();
  if (!impl_->chassis_contacts) return;
  btDispatcher* d = impl_->world->getDispatcher();
  for (int i = 0; i < d->getNumManifolds(); ++i) {
    const btPersistentManifold* mf = d->getManifoldByIndexInternal(i);
    if (mf->getNumContacts() == 0) continue;
    const int a = mf->getBody0()->getUserIndex(), b = mf->getBody1()->getUserIndex();
    if (a == kGroundIndex || b == kGroundIndex) continue;
    if (a >= 0)
      out->push_back({a, b});
    else if (b >= 0)
      out->push_back({b, a});
  }
}

VehicleState RaycastFleet::State(int slot) const {
  const Impl::Car& c = impl_->cars[slot];
  const btTransform& t = c.body->getWorldTransform();
  const btVector3 forward = t.getBasis() * btVector3(0, 1, 0);
  const btVector3 v = c.body->getLinearVelocity();
  VehicleState s;
  s.pos = {t.getOrigin().x(), t.getOrigin().y()};
  s.heading = std::atan2(forward.y(), forward.x());
  const double planar = std::sqrt(v.x() * v.x() + v.y() * v.y());
  s.speed = v.x() * forward.x() + v.y() * forward.y() < 0 ? -planar : planar;
  s.steer = c.steer;
  return s;
}

double RaycastFleet::Height(int slot) const {
  return impl_->cars[slot].body->getWorldTransform().getOrigin().z();
}

double RaycastFleet::YawRate(int slot) const {
  return impl_->cars[slot].body->getAngularVelocity().z();
}

int RaycastFleet::WheelsOnGround(int slot) const {
  const Impl::Car& c = impl_->cars[slot];
  if (!c.vehicle) return 0;
  int n = 0;
  for (int i = 0; i < c.vehicle->getNumWheels(); ++i)
    n += c.vehicle->getWheelInfo(i).m_raycastInfo.m_isInContact ? 1 : 0;
  return n;
}

}  // namespace copo::sim
