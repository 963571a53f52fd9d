// One conformance test over every registered scenario (STYLE: OpenSpiel's habit), and
// determinism as a trajectory hash.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>
#include <vector>

#include "common/config/trial_file.h"
#include "common/rng.h"
#include "sim/env.h"

namespace copo::sim {
namespace {

uint64_t RunRandom(const std::string& scenario, uint64_t seed, int steps, int horizon = 1000,
                   bool check = false, bool stored_rules = false) {
  proto::EnvConfig c;
  c.set_scenario(scenario);
  c.set_horizon(horizon);
  // The rules a trial stored before today's settings existed runs with (their
  // stored_default, proto/options.proto), as ReadStoredTrial fills them in.
  if (stored_rules) config::FillStoredDefaults(&c);
  auto created = MultiAgentEnv::Create(c);
  EXPECT_TRUE(created.ok()) << created.status().message();
  MultiAgentEnv& env = *created.value();
  env.Reset(seed);
  Rng rng(seed + 100);
  uint64_t hash = 0;
  std::set<AgentId> ended;
  auto check_obs = [&](std::span<const float> obs) {
    for (float x : obs) {
      ASSERT_FALSE(std::isnan(x));
      ASSERT_GE(x, 0.0f);
      ASSERT_LE(x, 1.0f);
    }
  };
  if (check) check_obs(env.observations());
  for (int t = 0; t < steps && !env.done(); ++t) {
    std::vector<float> actions(env.agent_ids().size() * 2);
    for (size_t i = 0; i < actions.size(); i += 2) {
      actions[i] = static_cast<float>(rng.Uniform(-0.3, 0.3));
      actions[i + 1] = static_cast<float>(rng.Uniform(-0.2, 1.0));
    }
    const StepBatch& b = env.Step(actions);
    hash = HashStep(hash, b);
    if (!check) continue;
    EXPECT_EQ(b.obs.size(), b.ids.size() * env.obs_dim());
    check_obs(b.obs);
    check_obs(env.observations());
    std::set<AgentId> ids(b.ids.begin(), b.ids.end());
    EXPECT_EQ(ids.size(), b.ids.size()) << "duplicate ids in a step";
    std::set<AgentId> next(env.agent_ids().begin(), env.agent_ids().end());
    EXPECT_EQ(next.size(), env.agent_ids().size());
    for (size_t i = 0; i < b.ids.size(); ++i) {
      EXPECT_FALSE(ended.count(b.ids[i]));
      EXPECT_FALSE(std::isnan(b.reward[i]));
      EXPECT_LE(b.info[i].steps, horizon) << "agent lived past its horizon";
      if (b.info[i].steps == horizon) {
        EXPECT_TRUE(b.terminated[i] || b.truncated[i]);
      }
      if (b.info[i].event != Event::kNone) ended.insert(b.ids[i]);
      EXPECT_EQ(b.terminated[i] != 0,
                b.info[i].event != Event::kNone && b.info[i].event != Event::kHorizon);
    }
    for (AgentId id : env.agent_ids()) EXPECT_FALSE(ended.count(id));
    EXPECT_LE(static_cast<int>(env.vehicles().size()), env.num_agents());
  }
  return hash;
}

class EveryScenario : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryScenario, RandomActionsKeepTheContract) {
  RunRandom(GetParam(), 11, 400, /*horizon=*/60, /*check=*/true);
}

TEST_P(EveryScenario, EnvsOfAProcessShareOneImmutableMap) {
  proto::EnvConfig c;
  c.set_scenario(GetParam());
  auto a = MultiAgentEnv::Create(c), b = MultiAgentEnv::Create(c);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(&a.value()->map(), &b.value()->map());
}

TEST_P(EveryScenario, SameSeedSameTrajectoryOtherSeedAnother) {
  const uint64_t a = RunRandom(GetParam(), 3, 200);
  const uint64_t b = RunRandom(GetParam(), 3, 200);
  const uint64_t c = RunRandom(GetParam(), 4, 200);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

// A behaviour change of the simulator shows here as a deliberate update of these values
// (print them with --gtest_also_run_disabled_tests: PrintGoldenHashes).
struct Golden {
  const char* scenario;
  uint64_t hash;
};
constexpr Golden kGolden[] = {
    {"bottleneck", 0xb2d8d30f4279dae3ULL}, {"intersection", 0x648faeafc42bd458ULL},
    {"parkinglot", 0xd139eb144e1b42e2ULL}, {"roundabout", 0x5cb62c3353f65fb4ULL},
    {"tollgate", 0xc99de13ec59e4893ULL},
};
// The same episodes with every rule at its stored_default: the goldens of before those
// rules were added (commit 572a467), so that a trial stored then resumes in the world it
// learned in, bit for bit.
constexpr Golden kStoredGolden[] = {
    {"bottleneck", 0x0e8bdb703028f819ULL}, {"intersection", 0xfb22f8696c495506ULL},
    {"parkinglot", 0xbc7c6377e76fe503ULL}, {"roundabout", 0xb796844d1a6b4753ULL},
    {"tollgate", 0xb5535a1a2d24817dULL},
};

TEST(Golden, TrajectoryHashPerScenario) {
  for (const Golden& g : kGolden)
    EXPECT_EQ(RunRandom(g.scenario, 5, 300), g.hash)
        << g.scenario << ": the trajectory changed; if on purpose, update kGolden";
}

TEST(Golden, StoredTrialsKeepTheirWorld) {
  for (const Golden& g : kStoredGolden)
    EXPECT_EQ(RunRandom(g.scenario, 5, 300, 1000, false, /*stored_rules=*/true), g.hash)
        << g.scenario << ": a stored trial's world changed (a new rule without its "
        << "stored_default, or an old one moved)";
}

TEST(Golden, DISABLED_PrintGoldenHashes) {
  for (const Golden& g : kGolden)
    std::printf("    {\"%s\", 0x%016llxULL},\n", g.scenario,
                static_cast<unsigned long long>(RunRandom(g.scenario, 5, 300)));
}

INSTANTIATE_TEST_SUITE_P(Sim, EveryScenario, ::testing::ValuesIn(ScenarioNames()),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace copo::sim
