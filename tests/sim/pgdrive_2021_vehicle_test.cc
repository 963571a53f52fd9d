// The vehicle of PGDrive's multi-agent envs of mid 2021 (env.pgdrive_2021_vehicle), which the
// CoPO authors' published populations learned with, against figures computed by hand from
// its parameters (sim/raycast_vehicle.h Pgdrive2021Vehicle: a 4 x 1.5 x 1 m box 0.6 m above
// an 800 kg body, 0.25 m tyres, 40 cm / 30 suspension, 4 x 1000 N, friction 0.8).
#include <gtest/gtest.h>

#include <cmath>

#include "sim/raycast_vehicle.h"
#include "tests/sim/test_util.h"

namespace copo::sim {
namespace {

using testing::LaneOf;
using testing::RoadByName;

void EnvStep(RaycastFleet& f, double steer, double throttle) {
  f.SetControls(0, steer, throttle, false);
  for (int k = 0; k < 5; ++k) f.Step(0.02);
}

TEST(Pgdrive2021Vehicle, SettlesLowerAfterItsDropFromOneMetre) {
  RaycastFleet f(1, Pgdrive2021Vehicle());
  f.Spawn(0, {0, 0}, 0, 0, /*drop=*/true);
  EXPECT_NEAR(f.Height(0), 1.0, 1e-6);  // pgdrive placed the chassis at z = 1
  for (int t = 0; t < 30; ++t) EnvStep(f, 0, 0);
  // Hard points 0.30 m above the origin (tyre radius + 0.05), ray 0.4 + 0.25 m, sag
  // g / (4 x stiffness 30) = 0.082 m.
  EXPECT_NEAR(f.Height(0), 0.4 + 0.25 - 0.30 - 9.81 / 120, 0.01);
  EXPECT_EQ(f.WheelsOnGround(0), 4);
}

TEST(Pgdrive2021Vehicle, ReachesEightyInFourAndAHalfSeconds) {
  RaycastFleet f(1, Pgdrive2021Vehicle());
  f.Spawn(0, {0, 0}, 0, 0, /*drop=*/false);
  int steps = 0;
  while (f.State(0).speed * 3.6 < 80 && steps < 300) {
    EnvStep(f, 0, 1);
    ++steps;
  }
  // 4000 N on 800 kg: 5.0 m/s^2 (the wheels' grip, 0.8 x 1962 N, exceeds 1000 N each), so
  // 80 km/h in 4.4 s; MetaDrive 0.2.5's car takes 7.6 s.
  EXPECT_NEAR(steps * 0.1, 22.22 / 5.0, 0.3);
}

TEST(Pgdrive2021Vehicle, SmallerBoxForCrashesAndLidar) {
  for (const bool old_vehicle : {false, true}) {
    auto env = testing::MakeEnv("roundabout", 2, /*respawn=*/false, proto::EnvConfig::KINEMATIC,
                                old_vehicle);
    ASSERT_TRUE(env);
    const int dest = RoadByName(*env, "arm2_out");
    // Side by side, each 0.85 m off its lane centre towards the other (d grows to the left
    // here, lane 1 is on the right): centres 1.8 m apart.
    const PlacedVehicle placed[] = {{LaneOf(*env, "arm0_in", 0), 20, -0.85, 0, 0, dest},
                                    {LaneOf(*env, "arm0_in", 1), 20, 0.85, 0, 0, dest}};
    ASSERT_TRUE(env->ResetWith(1, placed).ok());
    EXPECT_DOUBLE_EQ(env->vehicle_params().width, old_vehicle ? 1.5 : 1.852);
    EXPECT_DOUBLE_EQ(env->vehicle_params().length, old_vehicle ? 4.0 : 4.51);
    EXPECT_DOUBLE_EQ(env->vehicle_params().mass, old_vehicle ? 800 : 1100);
    EXPECT_DOUBLE_EQ(env->vehicle_params().engine_force_per_wheel, old_vehicle ? 1000 : 800);
    // Beam 18 (right) of the first car meets the second car's left side: 1.8 m less half
    // a width, over the 40 m range.
    const double half_width = old_vehicle ? 0.75 : 0.926;
    EXPECT_NEAR(env->observations()[env->lidar_offset() + 18], (1.8 - half_width) / 40, 1e-5);
    const float still[4] = {0, 0, 0, 0};
    const StepBatch& b = env->Step(still);
    // 1.852 m wide cars overlap by 5 cm and crash; 1.5 m wide ones keep 30 cm apart.
    EXPECT_EQ(b.info[0].event, old_vehicle ? Event::kNone : Event::kCrashVehicle);
    EXPECT_EQ(b.info[1].event, old_vehicle ? Event::kNone : Event::kCrashVehicle);
  }
}

}  // namespace
}  // namespace copo::sim
