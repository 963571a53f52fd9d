// The observation is MetaDrive 0.2.5's, number for number (obs/state_obs.py, the
// navigation module and the lidar): hand-placed vehicles against values computed by
// MetaDrive's own code (its block, lane and navigation classes run on the MARL maps), and
// against hand-computed ones.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "tests/sim/test_util.h"

namespace copo::sim {
namespace {

using testing::LaneOf;
using testing::MakeEnv;
using testing::RoadByName;

constexpr int kNav = 9;     // first navigation number
constexpr int kLidar = 19;  // first lidar beam

std::vector<float> ObservationOf(MultiAgentEnv& env, const PlacedVehicle& p) {
  EXPECT_TRUE(env.ResetWith(1, {&p, 1}).ok());
  const auto o = env.observations();
  return {o.begin(), o.begin() + env.obs_dim()};
}

struct NavCase {
  const char* scenario;
  const char* road;
  int lane;
  double s;
  const char* destination;
  std::array<double, 10> metadrive;  // MetaDrive 0.2.5's navi_info for the same placement
};

TEST(Observation, NavigationEqualsMetaDrive) {
  // MetaDrive's roads (ours): >>->>> (arm2_in), -1X1_1_->-1X1_0_ (arm0_in), the ring
  // 1O0_0_->1O0_1_ (arm2_ring) and 1O0_1_->1O1_0_ (arm2_ring_link); destinations 1X0_1_
  // (arm3_out, a right turn), 1X2_1_ (arm1_out, left), ->> (arm2_out, U-turn), 1O1_3_.
  const NavCase cases[] = {
      {"intersection",
       "arm2_in",
       0,
       4,
       "arm3_out",
       {0.96000, 0.51750, 0, 0.5, 0.5, 0.98687, 0.61381, 0.20149, 1.0, 0.83333}},
      {"intersection",
       "arm2_in",
       1,
       4,
       "arm1_out",
       {0.96000, 0.48250, 0, 0.5, 0.5, 0.97668, 0.34908, 0.25373, 0.0, 0.83333}},
      {"intersection",
       "arm2_in",
       0,
       4,
       "arm2_out",
       {0.96000, 0.51750, 0, 0.5, 0.5, 0.96000, 0.44750, 0.02612, 0.0, 1.0}},
      {"intersection",
       "arm2_in",
       0,
       4,
       "arm0_out",
       {0.96000, 0.51750, 0, 0.5, 0.5, 0.99987, 0.51143, 0, 0.5, 0.5}},
      {"intersection",
       "arm0_in",
       0,
       4,
       "arm1_out",
       {0.99976, 0.51562, 0, 0.5, 0.5, 0.99036, 0.59771, 0.20149, 1.0, 0.83333}},
      {"roundabout",
       "arm2_in",
       0,
       4,
       "arm0_out",
       {0.96000, 0.51750, 0, 0.5, 0.5, 0.99323, 0.58198, 0.20149, 1.0, 0.75926}},
      {"roundabout",
       "arm2_ring",
       0,
       10,
       "arm0_out",
       {0.71956, 0.44929, 0.55224, 0.0, 0.68519, 0.84996, 0.26639, 0.46400, 0.0, 0.64815}},
      {"roundabout",
       "arm2_ring_link",
       1,
       10,
       "arm0_out",
       {0.63060, 0.45541, 0.46400, 0.0, 0.64815, 0.84790, 0.21036, 0.55224, 0.0, 0.68519}},
  };
  for (const NavCase& c : cases) {
    auto env = MakeEnv(c.scenario, 1, false);
    const PlacedVehicle p{LaneOf(*env, c.road, c.lane),   c.s, 0, 0, 0,
                          RoadByName(*env, c.destination)};
    const auto o = ObservationOf(*env, p);
    for (int i = 0; i < 10; ++i)
      EXPECT_NEAR(o[kNav + i], c.metadrive[i], 2e-5)
          << c.scenario << " " << c.road << " lane " << c.lane << " to " << c.destination
          << ": navigation number " << i;
  }
}

TEST(Observation, EgoStateOnAStraightLane) {
  auto env = MakeEnv("intersection", 1, false);
  // Lane 1 of the first block's arm, 0.5 m right of its centre, turned 10 deg to the right.
  const PlacedVehicle p{LaneOf(*env, "arm2_in", 1),  20, -0.5, 0, Deg(-10),
                        RoadByName(*env, "arm0_out")};
  const auto o = ObservationOf(*env, p);
  // Distances to the road's left edge (3.5 + 1.75 + 0.5) and right edge (1.75 - 0.5), / 18.
  EXPECT_NEAR(o[0], 5.75 / 18, 1e-6);
  EXPECT_NEAR(o[1], 1.25 / 18, 1e-6);
  // heading_diff: cos(heading, the lane's right-pointing lateral) / 2 + 0.5.
  EXPECT_NEAR(o[2], 0.5 + 0.5 * std::sin(Deg(10)), 1e-6);
  EXPECT_NEAR(o[3], 1.0 / 81, 1e-6);  // at rest: (0 + 1) / (80 + 1)
  EXPECT_NEAR(o[4], 0.5, 1e-6);
  EXPECT_NEAR(o[7], 0.0, 1e-6);
  // Lateral offset on its lane, positive to the right: (0.5 x 2 / 4.5 + 1) / 2.
  EXPECT_NEAR(o[8], (0.5 * 2 / 4.5 + 1) / 2, 1e-6);
  // A straight road reads 0.5 for bend direction and angle, 0 for the radius.
  EXPECT_EQ(o[kNav + 2], 0.0f);
  EXPECT_EQ(o[kNav + 3], 0.5f);
  EXPECT_EQ(o[kNav + 4], 0.5f);
}

TEST(Observation, Pgdrive2021StateEncoding) {
  // The same car as above with env.pgdrive_2021_state_encoding: PGDrive's 2021 normalisers,
  // (2 lanes + 1) x 3.5 m for the edge distances and the lane width for the lateral offset.
  proto::EnvConfig c;
  c.set_scenario("intersection");
  c.set_num_agents(1);
  c.set_respawn(false);
  c.set_dynamics(proto::EnvConfig::KINEMATIC);
  c.set_pgdrive_2021_state_encoding(true);
  auto created = MultiAgentEnv::Create(c);
  ASSERT_TRUE(created.ok()) << created.status().message();
  MultiAgentEnv& env = *created.value();
  const PlacedVehicle p{LaneOf(env, "arm2_in", 1),  20, -0.5, 0, Deg(-10),
                        RoadByName(env, "arm0_out")};
  const auto o = ObservationOf(env, p);
  EXPECT_NEAR(o[0], 5.75 / 10.5, 1e-6);
  EXPECT_NEAR(o[1], 1.25 / 10.5, 1e-6);
  EXPECT_NEAR(o[2], 0.5 + 0.5 * std::sin(Deg(10)), 1e-6);
  EXPECT_NEAR(o[4], 0.5, 1e-6);
  EXPECT_NEAR(o[8], (0.5 * 2 / 3.5 + 1) / 2, 1e-6);
}

TEST(Observation, Pgdrive2021SteeringDivisor) {
  // As in ActionsSteeringYawRateAndSpeed, with the steering action divided by the
  // vehicle's max_steering, 40, instead of MetaDrive's 60.
  proto::EnvConfig c;
  c.set_scenario("intersection");
  c.set_num_agents(1);
  c.set_respawn(false);
  c.set_pgdrive_2021_state_encoding(true);
  auto created = MultiAgentEnv::Create(c);
  ASSERT_TRUE(created.ok()) << created.status().message();
  MultiAgentEnv& env = *created.value();
  const PlacedVehicle p{LaneOf(env, "arm2_in", 0), 5, 0, 8, 0, RoadByName(env, "arm0_out")};
  ASSERT_TRUE(env.ResetWith(1, {&p, 1}).ok());
  const float first[2] = {0.6f, 0.2f}, second[2] = {-0.4f, -0.8f};
  env.Step(first);
  EXPECT_NEAR(env.Step(second).obs[4], (-0.4 / 40 + 1) / 2, 1e-6);
}

TEST(Observation, ActionsSteeringYawRateAndSpeed) {
  auto env = MakeEnv("intersection", 1, false);
  const PlacedVehicle p{LaneOf(*env, "arm2_in", 0), 5, 0, 8, 0, RoadByName(*env, "arm0_out")};
  ASSERT_TRUE(env->ResetWith(1, {&p, 1}).ok());
  const float first[2] = {0.6f, 0.2f}, second[2] = {-0.4f, -0.8f};
  env->Step(first);
  const StepBatch& b = env->Step(second);
  const float* o = b.obs.data();
  // MetaDrive reports last_current_action[0]: the action before the one just taken.
  EXPECT_NEAR(o[5], (0.6 + 1) / 2, 1e-6);
  EXPECT_NEAR(o[6], (0.2 + 1) / 2, 1e-6);
  // Steering: the action divided by MAX_STEERING = 60, not the 40 deg wheel limit.
  EXPECT_NEAR(o[4], (-0.4 / 60 + 1) / 2, 1e-6);
  // Yaw rate: |heading change| / 0.1 s, unsigned, whichever way the car turned.
  const Vehicle& v = env->vehicles()[0];
  EXPECT_NEAR(o[7], std::min(1.0, std::fabs(WrapAngle(v.state.heading - v.prev_heading)) / 0.1),
              1e-5);
  EXPECT_GT(o[7], 0.0f);
  EXPECT_NEAR(o[3], (std::fabs(v.state.speed) * 3.6 + 1) / 81, 1e-6);
}

TEST(Observation, ReversingCarsSpeedIsUnsigned) {
  auto env = MakeEnv("parkinglot", 1, false);
  const PlacedVehicle p{LaneOf(*env, "entry_in", 0), 8, 0, -2.0, 0, env->map().spaces[0].road};
  ASSERT_TRUE(env->ResetWith(1, {&p, 1}).ok());
  const float back[2] = {0, -1};
  const StepBatch& b = env->Step(back);
  const double v = env->vehicles()[0].state.speed;
  ASSERT_LT(v, -1.0);
  EXPECT_NEAR(b.obs[3], (-v * 3.6 + 1) / 81, 1e-6);
}

TEST(Observation, LidarBeam18SeesACarOnTheRight) {
  auto env = MakeEnv("intersection", 2, false);
  const int dest = RoadByName(*env, "arm0_out");
  // Side by side on the first block's arm: the second car is in lane 1, 3.5 m to the
  // right of the first (MetaDrive's lateral grows to the right).
  const PlacedVehicle placed[] = {{LaneOf(*env, "arm2_in", 0), 20, 0, 0, 0, dest},
                                  {LaneOf(*env, "arm2_in", 1), 20, 0, 0, 0, dest}};
  ASSERT_TRUE(env->ResetWith(1, placed).ok());
  const auto o = env->observations();
  const double half_width = env->vehicle_params().width / 2;
  EXPECT_NEAR(o[kLidar + 18], (3.5 - half_width) / 40, 1e-5);
  EXPECT_EQ(o[kLidar + 54], 1.0f);
  // And the second car sees the first on its left (beam 54).
  const float* o2 = o.data() + env->obs_dim();
  EXPECT_NEAR(o2[kLidar + 54], (3.5 - half_width) / 40, 1e-5);
  EXPECT_EQ(o2[kLidar + 18], 1.0f);
}

TEST(Observation, VehiclesFallingAfterTheirSpawnAreUnseenByTheLidar) {
  // MetaDrive spawns 1.595 m up; its lidar rays run at 1.2 m, under a body still falling.
  // pgdrive of 2021 (env.pgdrive_2021_vehicle) placed the chassis 1 m up, its box 0.1 m
  // above the origin, and cast the rays at 0.5 m: unseen until the origin is below 0.4 m.
  for (const bool pgdrive_2021 : {false, true}) {
    auto env =
        MakeEnv("roundabout", 40, /*respawn=*/false, proto::EnvConfig::RAYCAST, pgdrive_2021);
    env->Reset(3);
    const int lidar = env->lidar_offset();
    auto min_beam = [&](std::span<const float> obs) {
      float m = 1;
      for (size_t a = 0; a < env->agent_ids().size(); ++a)
        for (int k = 0; k < 72; ++k) m = std::min(m, obs[a * env->obs_dim() + lidar + k]);
      return m;
    };
    EXPECT_EQ(min_beam(env->observations()), 1.0f) << pgdrive_2021;
    for (int t = 0; t < 10; ++t) env->Step(std::vector<float>(env->agent_ids().size() * 2, 0.0f));
    EXPECT_LT(min_beam(env->observations()), 0.5f) << pgdrive_2021;  // landed: 40 cars see others
  }
}

}  // namespace
}  // namespace copo::sim
