#include "rollout_worker/episode_runner.h"

#include "common/hash.h"

namespace copo::worker {

void CountEvent(sim::Event e, EpisodeResult* r) {
  switch (e) {
    case sim::Event::kSuccess:
      ++r->successes;
      break;
    case sim::Event::kCrashVehicle:
      ++r->crash_vehicle;
      break;
    case sim::Event::kCrashObject:
      ++r->crash_object;
      break;
    case sim::Event::kOutOfRoad:
      ++r->out_of_road;
      break;
    case sim::Event::kHorizon:
      ++r->horizon;
      break;
    case sim::Event::kNone:
      break;
  }
}

EpisodeResult RunEpisode(sim::MultiAgentEnv& env, Policy& policy, uint64_t seed,
                         const EpisodeHooks& hooks) {
  EpisodeResult r;
  r.seed = seed;
  env.Reset(seed);
  policy.Reset(seed);
  if (hooks.after_reset) hooks.after_reset(env);
  Fnv1a seed_hash;
  seed_hash.Add(seed);
  r.hash = seed_hash.digest();
  std::vector<float> actions;
  while (!env.done()) {
    actions.assign(env.agent_ids().size() * 2, 0.0f);
    policy.Act(env, actions);
    const sim::StepBatch& batch = env.Step(actions);
    r.hash = sim::HashStep(r.hash, batch);
    for (const sim::AgentInfo& info : batch.info) CountEvent(info.event, &r);
    if (hooks.after_step) hooks.after_step(env);
  }
  r.steps = env.episode_step();
  r.agents = static_cast<int>(env.agents_spawned());
  return r;
}

}  // namespace copo::worker
