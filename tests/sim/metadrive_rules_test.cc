// MetaDrive 0.2.5's rules that copo built otherwise before (docs/simulator.md "Rules of
// MetaDrive 0.2.5"), on hand-placed cars: each test shows the rule of the default world and
// the earlier one behind its switch (proto/env_config.proto, the fields from 40 on).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tests/sim/test_util.h"

namespace copo::sim {
namespace {

using testing::HoldSpeedThrottle;
using testing::LaneOf;
using testing::RoadByName;

std::unique_ptr<MultiAgentEnv> Env(const std::string& scenario, int agents, bool respawn,
                                   proto::EnvConfig::Dynamics dynamics,
                                   void (*edit)(proto::EnvConfig*) = nullptr) {
  proto::EnvConfig c;
  c.set_scenario(scenario);
  c.set_num_agents(agents);
  c.set_respawn(respawn);
  c.set_dynamics(dynamics);
  if (edit) edit(&c);
  auto env = MultiAgentEnv::Create(c);
  EXPECT_TRUE(env.ok()) << env.status().message();
  return env.ok() ? std::move(env.value()) : nullptr;
}

const Vehicle* Find(const MultiAgentEnv& env, AgentId id) { return env.FindVehicle(id); }

Event EventOf(const StepBatch& b, AgentId id) {
  for (size_t i = 0; i < b.ids.size(); ++i)
    if (b.ids[i] == id) return b.info[i].event;
  return Event::kNone;
}

// A at 10 m/s runs into B, which stands braking 10 m ahead, on MetaDrive's raycast vehicle.
struct RearEnd {
  int crash_step = -1;
  double b_pushed = 0;       // how far B moved in the crash step, m
  double wreck_drift = -1;   // how far either wreck moved in the 10 steps after, m
  double a_after_crash = 0;  // A's position along the lane at the end of the crash step
};
RearEnd RunRearEnd(bool freeze) {
  auto env = Env("roundabout", 3, /*respawn=*/false, proto::EnvConfig::RAYCAST,
                 freeze ? +[](proto::EnvConfig* c) { c->set_freeze_on_contact(true); } : nullptr);
  const int lane = LaneOf(*env, "arm0_in", 0);
  const int dest = RoadByName(*env, "arm2_out");
  // C waits on another arm, so that the episode goes on after the crash.
  const PlacedVehicle placed[] = {{lane, 5, 0, 10, 0, dest},
                                  {lane, 15, 0, 0, 0, dest},
                                  {LaneOf(*env, "arm1_in", 0), 5, 0, 0, 0, dest}};
  EXPECT_TRUE(env->ResetWith(1, placed).ok());
  RearEnd r;
  for (int t = 0; t < 30 && r.crash_step < 0; ++t) {
    const Vec2 b_before = Find(*env, 1)->state.pos;
    const float a[6] = {0, 0.3f, 0, -1, 0, -1};
    const StepBatch& b = env->Step(a);
    if (EventOf(b, 0) == Event::kCrashVehicle) {
      EXPECT_EQ(EventOf(b, 1), Event::kCrashVehicle);
      r.crash_step = env->episode_step();
      r.b_pushed = (Find(*env, 1)->state.pos - b_before).Norm();
      r.a_after_crash = Find(*env, 0)->state.pos.x;
    }
  }
  if (r.crash_step < 0) return r;
  const Vec2 a0 = Find(*env, 0)->state.pos, b0 = Find(*env, 1)->state.pos;
  for (int t = 0; t < 10; ++t) {
    const float a[2] = {0, -1};
    env->Step(a);
  }
  EXPECT_NE(Find(*env, 0), nullptr);
  EXPECT_NE(Find(*env, 1), nullptr);
  if (Find(*env, 0) && Find(*env, 1))
    r.wreck_drift =
        std::max((Find(*env, 0)->state.pos - a0).Norm(), (Find(*env, 1)->state.pos - b0).Norm());
  return r;
}

TEST(MetaDriveContacts, CarsBounceOnThroughTheStepThenLieStatic) {
  const RearEnd contact = RunRearEnd(false), frozen = RunRearEnd(true);
  ASSERT_GT(contact.crash_step, 0);
  ASSERT_GT(frozen.crash_step, 0);
  // MetaDrive: the chassis collide, so the standing car is shoved forward in the rest of
  // the crash step's substeps; copo's earlier rule froze both at the contact.
  // Frozen, B moves only as a braked car creeps with Bullet 2.83.7's friction
  // (env.bullet_2_83_rolling_friction; 2.3 mm in this step, at most 7 mm).
  EXPECT_GT(contact.b_pushed, 0.02);
  EXPECT_LT(frozen.b_pushed, 0.008);
  // A bounced back off B instead of stopping inside it.
  EXPECT_LT(contact.a_after_crash, frozen.a_after_crash + 0.5);
  // From its finish on, a wreck is static: it does not move again.
  EXPECT_GE(contact.wreck_drift, 0.0);
  EXPECT_LT(contact.wreck_drift, 1e-9);
  EXPECT_LT(frozen.wreck_drift, 1e-9);
}

// A car at the end of its destination lane, right against the road's outer line: in its
// first step it arrives and touches the line at once.
struct ArriveOnTheLine {
  Event event = Event::kNone;
  float reward = 0;
  bool stays = false;  // left as a wreck after the step
};
ArriveOnTheLine RunArriveOnTheLine(bool success_first) {
  auto env = Env(
      "roundabout", 1, /*respawn=*/false, proto::EnvConfig::KINEMATIC,
      success_first ? nullptr : +[](proto::EnvConfig* c) { c->set_success_before_failure(false); });
  const int road = RoadByName(*env, "arm2_out");
  const Road& r = env->map().net.road(road);
  const int lane = r.lanes.back();
  const Lane& l = env->map().net.lane(lane);
  // The centre 0.55 m inside the lane edge: still on the lane (|d| <= w / 2), the 0.926 m
  // half-width over the edge line.
  const double d = -(l.width / 2 - 0.55);
  const PlacedVehicle p{lane, l.shape.length() - 4.0, d, 5.0, 0, road};
  EXPECT_TRUE(env->ResetWith(1, {&p, 1}).ok());
  const float a[2] = {0, HoldSpeedThrottle(env->vehicle_params(), 5.0)};
  const StepBatch& b = env->Step(a);
  ArriveOnTheLine out;
  out.event = b.info[0].event;
  out.reward = b.reward[0];
  out.stays = Find(*env, 0) != nullptr;
  return out;
}

TEST(MetaDriveEvents, ArrivingWhileTouchingALineIsASuccess) {
  const ArriveOnTheLine metadrive = RunArriveOnTheLine(true), earlier = RunArriveOnTheLine(false);
  // MetaDrive pays arrive_dest first and removes the car at once (no delay_done).
  EXPECT_EQ(metadrive.event, Event::kSuccess);
  EXPECT_FLOAT_EQ(metadrive.reward, 10.0f);
  EXPECT_FALSE(metadrive.stays);
  // copo's earlier order: the line wins.
  EXPECT_EQ(earlier.event, Event::kOutOfRoad);
  EXPECT_FLOAT_EQ(earlier.reward, -10.0f);
  EXPECT_TRUE(earlier.stays);
}

// Tollgate: a car through the toll block at 5 m/s leaves it after about 19 steps, under the
// 30 the stay asks for.
struct EarlyExit {
  int exit_step = -1, end_step = -1;
  Event event = Event::kNone;
  float end_reward = 0;
};
EarlyExit RunEarlyExit(bool next_step) {
  auto env = Env(
      "tollgate", 1, /*respawn=*/false, proto::EnvConfig::KINEMATIC,
      next_step ? nullptr : +[](proto::EnvConfig* c) { c->set_toll_exit_ends_next_step(false); });
  const ScenarioMap& map = env->map();
  const int toll = map.rules.toll_roads[0];
  const PlacedVehicle p{map.net.road(toll).lanes[0],       0.5, 0, 5.0, 0,
                        map.spawn_roads[0].destinations[0]};
  EXPECT_TRUE(env->ResetWith(1, {&p, 1}).ok());
  const float hold = HoldSpeedThrottle(env->vehicle_params(), 5.0);
  EarlyExit out;
  for (int t = 0; t < 60 && !env->agent_ids().empty(); ++t) {
    const float a[2] = {0, hold};
    const StepBatch& b = env->Step(a);
    const Vehicle* v = Find(*env, 0);
    if (out.exit_step < 0 && v && v->route[v->route_index] != toll)
      out.exit_step = env->episode_step();
    if (b.info[0].event != Event::kNone) {
      out.event = b.info[0].event;
      out.end_step = env->episode_step();
      out.end_reward = b.reward[0];
      break;
    }
  }
  return out;
}

TEST(MetaDriveEvents, AnEarlyTollExitEndsTheAgentOneStepLater) {
  const EarlyExit metadrive = RunEarlyExit(true), earlier = RunEarlyExit(false);
  ASSERT_GT(metadrive.exit_step, 0);
  EXPECT_EQ(metadrive.exit_step, earlier.exit_step);
  EXPECT_EQ(metadrive.event, Event::kOutOfRoad);
  EXPECT_EQ(earlier.event, Event::kOutOfRoad);
  EXPECT_EQ(earlier.end_step, earlier.exit_step);
  EXPECT_EQ(metadrive.end_step, metadrive.exit_step + 1);
  // No penalty either way (the reward never sees the stay-time rule): the step reward,
  // outside the toll block progress plus nothing for speed (the Tollgate's is 0).
  EXPECT_NEAR(metadrive.end_reward, 0.5, 1e-4);
}

// A and B crash on one arm while C waits on another; with respawn on and num_agents 3 a new
// car may come once the wrecks are gone.
struct Dying {
  int crash_step = -1;
  int present_after = -1;  // steps after the crash that the wrecks were still there at the end
  int respawn_after = -1;  // steps after the crash at which a new agent came
};
Dying RunDying(bool before_step) {
  auto env = Env(
      "roundabout", 3, /*respawn=*/true, proto::EnvConfig::KINEMATIC,
      before_step ? nullptr : +[](proto::EnvConfig* c) { c->set_dying_leaves_before_step(false); });
  const int lane = LaneOf(*env, "arm0_in", 0);
  const int dest = RoadByName(*env, "arm2_out");
  const PlacedVehicle placed[] = {{lane, 5, 0, 10, 0, dest},
                                  {lane, 15, 0, 0, 0, dest},
                                  {LaneOf(*env, "arm1_in", 0), 5, 0, 0, 0, dest}};
  EXPECT_TRUE(env->ResetWith(1, placed).ok());
  const float hold = HoldSpeedThrottle(env->vehicle_params(), 10);
  Dying out;
  for (int t = 0; t < 60 && out.respawn_after < 0; ++t) {
    std::vector<float> a;
    for (AgentId id : env->agent_ids()) {
      a.push_back(0);
      a.push_back(id == 0 ? hold : -1);
    }
    const StepBatch& b = env->Step(a);
    if (out.crash_step < 0 && EventOf(b, 0) == Event::kCrashVehicle)
      out.crash_step = env->episode_step();
    if (out.crash_step < 0) continue;
    const int since = env->episode_step() - out.crash_step;
    if (Find(*env, 0) || Find(*env, 1)) out.present_after = since;
    for (AgentId id : env->agent_ids())
      if (id > 2) out.respawn_after = since;
  }
  return out;
}

TEST(MetaDriveDying, AWreckLeavesBeforeTheNextStepSoItBlocksOneRespawnLonger) {
  const Dying metadrive = RunDying(true), earlier = RunDying(false);
  ASSERT_GT(metadrive.crash_step, 0);
  // dead_vehicle_time_s 2.5: 25 env steps, the wreck in the physics of the 24 after the
  // crash in both rules. copo's earlier rule removed it at the end of the 24th, MetaDrive
  // at the start of the 25th, so it is there at the 24th step's end and its respawn.
  EXPECT_EQ(earlier.present_after, 23);
  EXPECT_EQ(metadrive.present_after, 24);
  EXPECT_EQ(earlier.respawn_after, 24);
  EXPECT_EQ(metadrive.respawn_after, 25);
}

// crash_done false: A at 10 m/s runs into B, which stands 10 m ahead; neither ends, both
// are paid the crash's -10, and A, still driving, goes on along the lane after the crash.
TEST(MetaDriveCrashDone, WithoutCrashDoneACrashedCarDrivesOn) {
  auto env = Env(
      "roundabout", 2, /*respawn=*/false, proto::EnvConfig::RAYCAST,
      +[](proto::EnvConfig* c) { c->set_crash_done(false); });
  ASSERT_NE(env, nullptr);
  const int lane = LaneOf(*env, "arm0_in", 0);
  const int dest = RoadByName(*env, "arm2_out");
  const PlacedVehicle placed[] = {{lane, 5, 0, 10, 0, dest}, {lane, 15, 0, 0, 0, dest}};
  ASSERT_TRUE(env->ResetWith(1, placed).ok());
  int crash_step = -1;
  for (int t = 0; t < 30 && crash_step < 0; ++t) {
    const float a[4] = {0, 0.3f, 0, -1};
    const StepBatch& b = env->Step(a);
    EXPECT_EQ(EventOf(b, 0), Event::kNone);
    EXPECT_EQ(EventOf(b, 1), Event::kNone);
    if (Find(*env, 0)->hit_vehicle) {
      crash_step = env->episode_step();
      EXPECT_FLOAT_EQ(b.reward[0], -10.0f);
      EXPECT_FLOAT_EQ(b.reward[1], -10.0f);
    }
  }
  ASSERT_GT(crash_step, 0);
  ASSERT_EQ(env->agent_ids().size(), 2u);
  // A steers out beside B and drives on: a wreck would lie static.
  const Vec2 a0 = Find(*env, 0)->state.pos;
  for (int t = 0; t < 10; ++t) {
    const float a[4] = {0.2f, 0.5f, 0, -1};
    env->Step(a);
  }
  ASSERT_NE(Find(*env, 0), nullptr);
  EXPECT_FALSE(Find(*env, 0)->dead);
  EXPECT_GT((Find(*env, 0)->state.pos - a0).Norm(), 1.0);
  EXPECT_EQ(env->agent_ids().size(), 2u);
}

TEST(MetaDriveCrashDone, RefusedWhereACrashedCarFreezes) {
  for (const bool kinematic : {true, false}) {
    proto::EnvConfig c;
    c.set_scenario("intersection");
    c.set_crash_done(false);
    c.set_dynamics(kinematic ? proto::EnvConfig::KINEMATIC : proto::EnvConfig::RAYCAST);
    c.set_freeze_on_contact(!kinematic);
    auto env = MultiAgentEnv::Create(c);
    ASSERT_FALSE(env.ok());
    EXPECT_NE(env.status().message().find("crash_done"), std::string::npos);
    EXPECT_NE(env.status().message().find(kinematic ? "KINEMATIC" : "freeze_on_contact"),
              std::string::npos)
        << env.status().message();
  }
}

}  // namespace
}  // namespace copo::sim
