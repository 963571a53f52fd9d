// The raycast vehicle against figures computed from MetaDrive 0.2.5's vehicle parameters
// (StaticDefaultVehicle: 1100 kg, 4 x 800 N engine force, brake 150 per wheel, wheel
// friction 0.9, 40 deg steering, 80 km/h; see sim/raycast_vehicle.h).
#include <gtest/gtest.h>

#include <cmath>

#include "sim/raycast_vehicle.h"
#include "tests/sim/test_util.h"

namespace copo::sim {
namespace {

constexpr double kDt = 0.02;

// One env step: the action held for 5 physics substeps.
void EnvStep(RaycastFleet& f, double steer, double throttle, bool reverse = false) {
  f.SetControls(0, steer, throttle, reverse);
  for (int k = 0; k < 5; ++k) f.Step(kDt);
}

TEST(RaycastVehicle, SettlesOnItsSuspensionAfterTheSpawnDrop) {
  RaycastFleet f(1);
  f.Spawn(0, {0, 0}, 0, 0, /*drop=*/true);
  EXPECT_NEAR(f.Height(0), 1.595, 1e-6);  // MetaDrive spawns HEIGHT / 2 + 1 m up
  for (int t = 0; t < 30; ++t) EnvStep(f, 0, 0);
  // Rest height: hard point 0.113 m above the chassis origin, ray 0.4 + 0.313 m, sag
  // g / (4 x stiffness 40) = 0.061 m.
  EXPECT_NEAR(f.Height(0), 0.4 + 0.313 - 0.113 - 9.81 / 160, 0.01);
  EXPECT_EQ(f.WheelsOnGround(0), 4);
  EXPECT_LT(f.State(0).pos.Norm(), 0.05);
}

TEST(RaycastVehicle, ZeroToEightyAndTopSpeed) {
  RaycastFleet f(1);
  f.Spawn(0, {0, 0}, 0, 0, /*drop=*/false);
  int steps = 0;
  while (f.State(0).speed * 3.6 < 80 && steps < 300) {
    EnvStep(f, 0, 1);
    ++steps;
  }
  // 3200 N on 1100 kg: 2.91 m/s^2, 80 km/h in 7.6 s (tyres never slip at 800 N a wheel).
  EXPECT_NEAR(steps * 0.1, 7.6, 0.3);
  // The engine is cut while faster than 80 km/h, judged once per env step.
  double top = 0;
  for (int t = 0; t < 50; ++t) {
    EnvStep(f, 0, 1);
    top = std::max(top, f.State(0).speed * 3.6);
  }
  EXPECT_GT(top, 80.0);
  EXPECT_LT(top, 81.5);
}

TEST(RaycastVehicle, FullBrakeFromEighty) {
  RaycastFleet f(1);
  f.Spawn(0, {0, 0}, 0, 80 / 3.6, /*drop=*/false);
  for (int t = 0; t < 10; ++t) EnvStep(f, 0, 0);  // settle at speed (coasting brake only)
  const Vec2 start = f.State(0).pos;
  const double v0 = f.State(0).speed;
  int steps = 0;
  while (f.State(0).speed > 0.05 && steps < 100) {
    EnvStep(f, 0, -1);
    ++steps;
  }
  const double distance = (f.State(0).pos - start).Norm();
  // Front wheels brake-limited (150 N s per 0.02 s step), unloaded rear wheels friction
  // limited: about 15 m/s^2, between the all-friction-limited 2 mu g = 17.7 m/s^2 and the
  // all-brake-limited 27 m/s^2; from 80 km/h about 16.7 m.
  const double decel = v0 * v0 / (2 * distance);
  EXPECT_GT(decel, 12.0);
  EXPECT_LT(decel, 17.7);
  EXPECT_NEAR(distance * (80 / 3.6) * (80 / 3.6) / (v0 * v0), 16.7, 1.5);
  // No reverse outside the Parking Lot: it stays stopped.
  for (int t = 0; t < 10; ++t) EnvStep(f, 0, -1);
  EXPECT_LT(std::fabs(f.State(0).speed), 0.05);
}

TEST(RaycastVehicle, LateralGripAtSixtyIsFrictionLimited) {
  // Increase the steering at 60 km/h until the car no longer follows: the largest steady
  // lateral acceleration is close to mu g = 0.9 x 9.81 = 8.8 m/s^2, far from the 15 g a
  // kinematic model would allow.
  double best = 0;
  for (double steer = 0.02; steer <= 0.4; steer += 0.02) {
    RaycastFleet f(1);
    f.Spawn(0, {0, 0}, 0, 60 / 3.6, /*drop=*/false);
    double lat = 0;
    for (int t = 0; t < 40; ++t) {
      const double v = f.State(0).speed;
      EnvStep(f, steer, v * 3.6 < 60 ? 1.0 : 0.0);
      if (t >= 30) lat = std::fabs(f.YawRate(0)) * f.State(0).speed;
    }
    best = std::max(best, lat);
  }
  EXPECT_GT(best, 7.5);
  EXPECT_LT(best, 9.3);
}

TEST(RaycastVehicle, TurningRadiusAtTenKmh) {
  RaycastFleet f(1);
  f.Spawn(0, {0, 0}, 0, 10 / 3.6, /*drop=*/false);
  double radius = 0;
  int n = 0;
  for (int t = 0; t < 200; ++t) {
    const double v = f.State(0).speed;
    EnvStep(f, 1.0, v * 3.6 < 10 ? 0.3 : 0.0);
    if (t > 100) {
      radius += v / f.YawRate(0);
      ++n;
    }
  }
  radius /= n;
  // Full lock, 40 deg on the front wheels, positive = left (counter-clockwise): the
  // kinematic bicycle gives sqrt((2.469 / tan 40)^2 + 1.417^2) = 3.27 m at the centre;
  // Bullet's tyres slip a little, MetaDrive's vehicle turns on about 3.7 m.
  EXPECT_GT(radius, 3.27);
  EXPECT_LT(radius, 4.2);
}

TEST(RaycastVehicle, SameControlsSameTrajectory) {
  auto run = [] {
    RaycastFleet f(3);
    f.Spawn(0, {0, 0}, 0.3, 0, true);
    f.Spawn(2, {20, 5}, -1.0, 5, false);
    for (int t = 0; t < 50; ++t) {
      for (int s : {0, 2}) f.SetControls(s, std::sin(t * 0.1), 0.5, false);
      for (int k = 0; k < 5; ++k) f.Step(kDt);
    }
    return std::array<double, 4>{f.State(0).pos.x, f.State(0).pos.y, f.State(2).pos.x,
                                 f.State(2).heading};
  };
  EXPECT_EQ(run(), run());
}

// Bullet 2.83.7's rolling friction (Panda3D's) differs from the linked Bullet's only where
// a wheel's impulse to stop the car, divided by the 4 wheels, is under its brake cap: near
// rest. Driving, steering, sliding and braking from speed give Bullet's own bits.
RaycastVehicleParams Bullet283() {
  RaycastVehicleParams p;
  p.bullet_2_83_rolling_friction = true;
  return p;
}

TEST(RaycastVehicle, Bullet283FrictionIsBulletsOwnWhereTheRulesAgree) {
  RaycastFleet own(1), old(1, Bullet283());
  for (RaycastFleet* f : {&own, &old}) f->Spawn(0, {0, 0}, 0.2, 0, /*drop=*/true);
  auto same = [&](int t) {
    const VehicleState a = own.State(0), b = old.State(0);
    EXPECT_EQ(a.pos.x, b.pos.x) << t;
    EXPECT_EQ(a.pos.y, b.pos.y) << t;
    EXPECT_EQ(a.heading, b.heading) << t;
    EXPECT_EQ(a.speed, b.speed) << t;
    EXPECT_EQ(own.YawRate(0), old.YawRate(0)) << t;
  };
  // Off the drop and up to speed with the wheel swinging to full lock (the tyres slide),
  // then full and half brake down to about 1 m/s.
  for (int t = 0; t < 120; ++t) {
    for (RaycastFleet* f : {&own, &old}) EnvStep(*f, std::sin(t * 0.15), t < 20 ? 0.3 : 1.0);
    same(t);
  }
  int braked = 0;
  for (int t = 0; t < 100 && own.State(0).speed > 2.6; ++t, ++braked) {
    for (RaycastFleet* f : {&own, &old}) EnvStep(*f, 0.3, t % 2 ? -1.0 : -0.5);
    same(t);
  }
  EXPECT_GT(braked, 5);
  EXPECT_GT(own.State(0).speed, 0.7);  // still above the speeds where the rules part
}

TEST(RaycastVehicle, Bullet283BrakeNeverHoldsTheCarStill) {
  RaycastFleet own(1), old(1, Bullet283());
  for (RaycastFleet* f : {&own, &old}) f->Spawn(0, {0, 0}, 0, 10 / 3.6, /*drop=*/false);
  for (int t = 0; t < 20; ++t)
    for (RaycastFleet* f : {&own, &old}) EnvStep(*f, 0, -1);  // stopped after about 0.3 s
  const Vec2 stop = old.State(0).pos;
  double fastest = 0, slowest = 1e9;
  for (int t = 0; t < 50; ++t) {
    for (RaycastFleet* f : {&own, &old}) EnvStep(*f, 0, -1);
    EXPECT_LT(std::fabs(own.State(0).speed), 1e-3) << t;  // Bullet 3: at rest
    fastest = std::max(fastest, std::fabs(old.State(0).speed));
    slowest = std::min(slowest, std::fabs(old.State(0).speed));
  }
  // 2.83.7: each wheel applies the impulse that would stop the car at that wheel, up to four
  // times what stops it, so the speed flips sign each substep and grows until the friction
  // circle caps each wheel at twice mu x its load x 0.02 s: 2 x 0.9 x 1100 x 9.81 x 0.02 /
  // 1100 = 0.35 m/s of change a substep in all, which bounds the jitter (1.3 km/h, under
  // the Tollgate's 3).
  EXPECT_GT(slowest, 0.02);
  EXPECT_LT(fastest, 0.36);
  // The jitter is lopsided (measured: 0.11 m/s forward, 0.24 m/s back at full brake), so
  // the car creeps backwards, 0.33 m in these 5 s.
  EXPECT_LT(old.State(0).pos.x, stop.x - 0.1);
  EXPECT_GT(old.State(0).pos.x, stop.x - 0.5);
}

TEST(RaycastVehicle, IsTheDefaultModel) {
  proto::EnvConfig c;
  EXPECT_EQ(c.dynamics(), proto::EnvConfig::RAYCAST);
}

}  // namespace
}  // namespace copo::sim
