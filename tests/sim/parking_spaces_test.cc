// The Parking Lot's space bookkeeping on hand-placed cars: MetaDrive 0.2.5's
// (envs/marl_envs/marl_parking_lot.py ParkingLotSpawnManager and _respawn_single_vehicle,
// the default), copo's old rule (env.parking_space_reserve_on_spawn) and pgdrive's of 2021
// (env.pgdrive_2021_rules).
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "common/rng.h"
#include "sim/scenario.h"
#include "tests/sim/test_util.h"

namespace copo::sim {
namespace {

using testing::LaneOf;
using testing::RoadByName;

enum class Spaces { kMetaDrive, kCopoReserve, kPgdrive2021 };

std::unique_ptr<MultiAgentEnv> ParkingLot(Spaces rule, int agents) {
  proto::EnvConfig c;
  c.set_scenario("parkinglot");
  c.set_num_agents(agents);
  c.set_dynamics(proto::EnvConfig::KINEMATIC);  // placed cars stand still
  c.set_parking_space_reserve_on_spawn(rule == Spaces::kCopoReserve);
  c.set_pgdrive_2021_rules(rule == Spaces::kPgdrive2021);
  auto env = MultiAgentEnv::Create(c);
  EXPECT_TRUE(env.ok()) << env.status().message();
  return env.ok() ? std::move(env.value()) : nullptr;
}

// The hash of a random-action episode (raycast vehicles) with `reserve` as the switch.
uint64_t RandomEpisodeHash(const std::string& scenario, bool reserve) {
  proto::EnvConfig c;
  c.set_scenario(scenario);
  c.set_parking_space_reserve_on_spawn(reserve);
  auto env = MultiAgentEnv::Create(c);
  EXPECT_TRUE(env.ok());
  env.value()->Reset(4);
  Rng rng(9);
  uint64_t hash = 0;
  for (int t = 0; t < 150; ++t) {
    std::vector<float> actions(2 * env.value()->agent_ids().size());
    for (float& a : actions) a = static_cast<float>(rng.Uniform(-0.3, 1.0));
    hash = HashStep(hash, env.value()->Step(actions));
  }
  return hash;
}

std::string Space(int k) { return "space" + std::to_string(k + 1); }

// One step with every agent standing still.
void StandStill(MultiAgentEnv& env) {
  std::vector<float> actions(2 * env.agent_ids().size(), 0.0f);
  env.Step(actions);
}

TEST(ParkingSpaces, ACarMayRespawnIntoASpaceAnotherCarDrivesTo) {
  // The entry's car is bound for space 3; cars stand in the other two road ends' slots and in
  // the other seven spaces, so the one respawn place left is space 3's.
  for (Spaces rule : {Spaces::kMetaDrive, Spaces::kCopoReserve}) {
    auto env = ParkingLot(rule, 11);
    const int exit = RoadByName(*env, "entry_out");
    std::vector<PlacedVehicle> placed = {
        {LaneOf(*env, "entry_in", 0), 4, 0, 0, 0, RoadByName(*env, "space3_in")},
        {LaneOf(*env, "t_south_in", 0), 4, 0, 0, 0, RoadByName(*env, "t_north_out")},
        {LaneOf(*env, "t_north_in", 0), 4, 0, 0, 0, RoadByName(*env, "t_south_out")}};
    for (int k = 0; k < 8; ++k)
      if (k != 2) placed.push_back({LaneOf(*env, Space(k) + "_out", 0), 4, 0, 0, 0, exit});
    ASSERT_TRUE(env->ResetWith(1, placed).ok());
    ASSERT_EQ(env->vehicles()[0].space, 2);
    StandStill(*env);
    if (rule == Spaces::kMetaDrive) {
      // marl_parking_lot.py:195 draws from every clear place: into space 3, bound for an exit.
      ASSERT_EQ(env->vehicles().size(), 11u);
      const Vehicle& v = env->vehicles().back();
      EXPECT_EQ(v.spawn_space, 2);
      EXPECT_EQ(v.space, -1);
      EXPECT_EQ(env->vehicles()[0].space, 2);  // still the entry car's destination
    } else {
      EXPECT_EQ(env->vehicles().size(), 10u);  // copo's rule: a destination is no respawn place
    }
  }
}

TEST(ParkingSpaces, WhileEverySpaceIsADestinationNoRoadEndRespawns) {
  // Eight cars stand 1 m into the eight spaces, each bound for the one it stands in (and
  // blocking its respawn place); the road ends are clear.
  for (Spaces rule : {Spaces::kMetaDrive, Spaces::kCopoReserve, Spaces::kPgdrive2021}) {
    SCOPED_TRACE(static_cast<int>(rule));
    auto env = ParkingLot(rule, 9);
    std::vector<PlacedVehicle> placed;
    for (int k = 0; k < 8; ++k)
      placed.push_back(
          {LaneOf(*env, Space(k) + "_in", 0), 1, 0, 0, 0, RoadByName(*env, Space(k) + "_in")});
    ASSERT_TRUE(env->ResetWith(1, placed).ok());
    StandStill(*env);
    StandStill(*env);
    for (const Vehicle& v : env->vehicles()) EXPECT_EQ(v.event, Event::kNone);
    if (rule == Spaces::kCopoReserve) {
      // copo's rule sends the road-end car to another exit.
      ASSERT_EQ(env->vehicles().size(), 9u);
      const Vehicle& v = env->vehicles().back();
      EXPECT_EQ(v.space, -1);
      EXPECT_EQ(env->map().net.road(v.destination()).name.find("space"), std::string::npos);
      EXPECT_EQ(env->respawns_without_space(), 0);
    } else {
      // MetaDrive 0.2.5 would draw a road end and raise (np_random.choice of no space); here
      // the road ends leave the draw, and each such step is counted. pgdrive's filter of
      // 2021 left them out, as its rule.
      EXPECT_EQ(env->vehicles().size(), 8u);
      EXPECT_EQ(env->respawns_without_space(), rule == Spaces::kMetaDrive ? 2 : 0);
    }
  }
}

TEST(ParkingSpaces, PgdriveRulesGoBeforeTheCopoRuleAndOtherScenariosIgnoreIt) {
  // With pgdrive's rules of 2021 the switch changes nothing: the episode is pgdrive's.
  auto hash = [](bool reserve) {
    proto::EnvConfig c;
    c.set_scenario("parkinglot");
    c.set_parking_space_reserve_on_spawn(reserve);
    c.set_pgdrive_2021_rules(true);
    auto env = MultiAgentEnv::Create(c);
    EXPECT_TRUE(env.ok()) << env.status().message();
    if (!env.ok()) return uint64_t{0};
    (*env)->Reset(3);
    Rng rng(7);
    uint64_t h = 0;
    for (int t = 0; t < 300 && !(*env)->done(); ++t) {
      std::vector<float> a((*env)->agent_ids().size() * 2);
      for (float& x : a) x = static_cast<float>(rng.Uniform(-1, 1));
      h = HashStep(h, (*env)->Step(a));
    }
    return h;
  };
  EXPECT_EQ(hash(true), hash(false));
  // Without spaces the switch is accepted and changes nothing.
  proto::EnvConfig c;
  c.set_parking_space_reserve_on_spawn(true);
  for (const char* scenario : {"roundabout", "tollgate"}) {
    c.set_scenario(scenario);
    ASSERT_TRUE(MultiAgentEnv::Create(c).ok()) << scenario;
    EXPECT_EQ(RandomEpisodeHash(scenario, true), RandomEpisodeHash(scenario, false));
  }
}

}  // namespace
}  // namespace copo::sim
