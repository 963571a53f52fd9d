#include "rollout_worker/sampler.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "common/nn/gaussian.h"
#include "learner/batch_assembler.h"
#include "rollout_worker/episode_runner.h"

namespace copo::worker {

SamplerConfig SamplerConfigOf(const proto::TrialConfig& trial, int stream) {
  return {trial.env().neighbour_radius_m(),
          learner::StreamSeed(trial.algorithm().seed(), stream, 0, 1)};
}

Sampler::Sampler(std::unique_ptr<sim::MultiAgentEnv> env, const learner::Algorithm* policy,
                 SamplerConfig config)
    : env_(std::move(env)), policy_(policy), config_(config), rng_(config.seed) {
  const auto& ac = policy_->config();
  if (policy_->traits().mean_field_critic) {
    mfpo_mode_ = ac.mfpo_critic();
    mfpo_k_ = ac.mfpo_neighbours();
    mfpo_radius_ = ac.mfpo_radius_m();
    extra_dim_ = policy_->extra_dim();
  }
  // Ablation (c) only (docs/spec.md 2.5): the other algorithms keep r_N as it is.
  if (policy_->traits().neighbour_ablation && ac.neighbour_ablation_reference()) {
    ablation_reference_ = true;
    ablation_radius_m_ = ac.neighbour_ablation_radius_m() > 0 ? ac.neighbour_ablation_radius_m()
                                                              : config_.neighbour_radius_m;
  }
  episode_seed_ = config_.seed * 1000003ULL;
  StartEpisode();
}

void Sampler::Restart(uint64_t seed) {
  rng_.Seed(seed);
  episode_seed_ = seed * 1000003ULL;
  StartEpisode();
}

void Sampler::StartEpisode() {
  if (agents_override_ > 0 && agents_override_ != env_->num_agents()) {
    // CL changes the population between episodes (docs/spec.md 2.4): a new env, same scenario.
    proto::EnvConfig c = env_->config();
    c.set_num_agents(agents_override_);
    auto made = sim::MultiAgentEnv::Create(c);
    if (made.ok()) env_ = std::move(made.value());
  }
  env_->Reset(episode_seed_++);
  ++episode_count_;
  lcf_of_.clear();
  ablation_phi_of_.clear();
  episode_ = EpisodeResult();
  episode_reward_ = 0;
}

void Sampler::ComputeExtras(std::span<const sim::AgentId> ids, std::span<const float> obs,
                            std::span<const float> actions, std::span<const sim::Vec2> pos,
                            std::vector<float>* extras) const {
  // MFPO's critic input beyond the agent's own observation (docs/spec.md 2.4).
  const int n = static_cast<int>(ids.size()), d = env_->obs_dim();
  extras->assign(static_cast<size_t>(n) * extra_dim_, 0.0f);
  std::vector<std::pair<double, int>> near;
  for (int i = 0; i < n; ++i) {
    near.clear();
    for (int j = 0; j < n; ++j) {
      if (j == i) continue;
      const double dist = (pos[j] - pos[i]).Norm();
      if (dist <= mfpo_radius_) near.push_back({dist, j});
    }
    float* out = extras->data() + static_cast<size_t>(i) * extra_dim_;
    if (mfpo_mode_ == proto::AlgorithmConfig::CONCAT) {
      std::sort(near.begin(), near.end());
      for (int k = 0; k < std::min<int>(mfpo_k_, near.size()); ++k) {
        const int j = near[k].second;
        std::copy_n(obs.data() + static_cast<size_t>(j) * d, d, out + k * (d + 2));
        out[k * (d + 2) + d] = actions[2 * j];
        out[k * (d + 2) + d + 1] = actions[2 * j + 1];
      }
      continue;
    }
    if (near.empty()) continue;
    const float w = 1.0f / near.size();
    for (const auto& [dist, j] : near) {
      for (int k = 0; k < d; ++k) out[k] += w * obs[static_cast<size_t>(j) * d + k];
      if (mfpo_mode_ == proto::AlgorithmConfig::MEAN_FIELD_ACTIONS) {
        out[d] += w * actions[2 * j];
        out[d + 1] += w * actions[2 * j + 1];
      }
    }
  }
}

std::vector<float> NeighbourRewards(std::span<const sim::Vec2> positions,
                                    std::span<const float> rewards, double radius) {
  const size_t n = positions.size();
  std::vector<float> out(n, 0.0f);
  for (size_t i = 0; i < n; ++i) {
    double sum = 0;
    int count = 0;
    for (size_t j = 0; j < n; ++j) {
      if (j == i || (positions[j] - positions[i]).Norm() > radius) continue;
      sum += rewards[j];
      ++count;
    }
    out[i] = count ? static_cast<float>(sum / count) : 0.0f;
  }
  return out;
}

namespace {

// For each agent that acted, the sum and number of the rewards of its neighbours, under the
// paper's bookkeeping (every other agent that acted, within radius inclusive) or the
// reference's (NeighbourRewardsAfterStep).
void NeighbourSums(std::span<const sim::Vec2> positions, std::span<const float> rewards,
                   std::span<const uint8_t> ended, std::span<const sim::Vec2> spawned,
                   double radius, bool after_step, std::vector<double>* sum,
                   std::vector<int>* count) {
  const size_t n = positions.size();
  sum->assign(n, 0.0);
  count->assign(n, 0);
  for (size_t i = 0; i < n; ++i) {
    if (after_step && ended[i]) continue;  // dropped before the neighbourhood is formed
    for (size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const double dist = (positions[j] - positions[i]).Norm();
      if (after_step ? (ended[j] || !(dist < radius)) : dist > radius) continue;
      (*sum)[i] += rewards[j];
      ++(*count)[i];
    }
    if (!after_step) continue;
    for (const sim::Vec2& p : spawned)  // respawned in the step: reward 0
      if ((p - positions[i]).Norm() < radius) ++(*count)[i];
  }
}

}  // namespace

std::vector<float> NeighbourRewardsAfterStep(std::span<const sim::Vec2> positions,
                                             std::span<const float> rewards,
                                             std::span<const uint8_t> ended,
                                             std::span<const sim::Vec2> spawned, double radius) {
  std::vector<double> sum;
  std::vector<int> count;
  NeighbourSums(positions, rewards, ended, spawned, radius, true, &sum, &count);
  std::vector<float> out(positions.size(), 0.0f);
  for (size_t i = 0; i < out.size(); ++i)
    out[i] = count[i] ? static_cast<float>(sum[i] / count[i]) : 0.0f;
  return out;
}

double GlobalRewardAfterStep(std::span<const float> rewards, int spawned) {
  double sum = 0;
  for (float r : rewards) sum += r;
  const size_t n = rewards.size() + static_cast<size_t>(std::max(spawned, 0));
  return n ? sum / static_cast<double>(n) : 0.0;
}

std::vector<float> NeighbourAblationRewards(std::span<const sim::Vec2> positions,
                                            std::span<const float> rewards,
                                            std::span<const uint8_t> ended,
                                            std::span<const sim::Vec2> spawned,
                                            std::span<const float> phi, double radius,
                                            bool after_step) {
  std::vector<double> sum;
  std::vector<int> count;
  NeighbourSums(positions, rewards, ended, spawned, radius, after_step, &sum, &count);
  std::vector<float> out(positions.size());
  for (size_t i = 0; i < out.size(); ++i) {
    // include_ego_reward (svo_env.py:131-132): the agent's own reward is in the mean.
    const double local = (rewards[i] + sum[i]) / (count[i] + 1);
    const double psi = phi[i] * M_PI / 2;  // svo_env.py:150-151
    out[i] = static_cast<float>(std::cos(psi) * rewards[i] + std::sin(psi) * local);
  }
  return out;
}

SampleResult Sampler::Sample(int env_steps) {
  SampleResult result;
  const int d = env_->obs_dim();
  // Step-major rows, regrouped agent-major at the end.
  // Agent ids restart with each episode: a row's agent is (episode, id).
  auto key_of = [this](sim::AgentId id) { return episode_count_ * (int64_t{1} << 32) + id; };
  struct Row {
    int64_t id;
    int obs_at, extra_at, step;
    float action[2], logp, dist[4], reward, reward_n, reward_g, lcf;
    bool terminated, truncated;
  };
  std::vector<Row> rows;
  std::vector<float> obs_store, extra_store;
  std::unordered_map<int64_t, std::vector<float>> final_obs;  // agents that ended
  std::vector<float> extras, clipped;
  std::vector<sim::Vec2> pos;
  EpisodeResult ended;  // agents that end in this span, whichever episode
  for (int t = 0; t < env_steps; ++t) {
    if (env_->done()) StartEpisode();
    const auto ids = env_->agent_ids();
    const int n = static_cast<int>(ids.size());
    const std::vector<float> obs(env_->observations().begin(), env_->observations().end());
    std::vector<float> lcf(n), phi;
    pos.resize(n);
    for (int i = 0; i < n; ++i) {
      auto [it, fresh] = lcf_of_.try_emplace(ids[i], 0.0f);
      // Drawn at spawn (docs/spec.md 2.3).
      if (fresh) it->second = static_cast<float>(policy_->DrawLcf(rng_));
      lcf[i] = it->second;
      pos[i] = env_->FindVehicle(ids[i])->state.pos;
    }
    if (ablation_reference_) {
      // force_svo = 1 with svo_dist "normal", svo_normal_std 0.3 and no clip: phi ~ N(1, 0.3^2),
      // kept from the agent's first appearance (svo_env.py:62, 116-118, 162-164).
      phi.resize(n);
      for (int i = 0; i < n; ++i) {
        auto [it, fresh] = ablation_phi_of_.try_emplace(ids[i], 0.0f);
        if (fresh) it->second = static_cast<float>(rng_.Normal(1.0, 0.3));
        phi[i] = it->second;
      }
    }
    nn::MatrixF heads, actions;
    nn::VectorF logp;
    if (n > 0) {
      policy_->PolicyHeads(obs, lcf, n, &heads);
      actions = nn::GaussianSample(heads, rng_);
      logp = nn::GaussianLogProb(heads, actions);
    }
    std::span<const float> act_flat(actions.data(), static_cast<size_t>(actions.size()));
    if (extra_dim_) ComputeExtras(ids, obs, act_flat, pos, &extras);
    // The env gets the sampled action clipped to [-1, 1] (docs/spec.md 2.1).
    clipped.assign(act_flat.begin(), act_flat.end());
    for (float& a : clipped) a = std::clamp(a, -1.0f, 1.0f);
    const std::vector<sim::AgentId> acted(ids.begin(), ids.end());
    const sim::StepBatch& b = env_->Step(clipped);
    ++total_steps_;
    ++result.env_steps;

    // Neighbourhood and global rewards at this step (docs/spec.md 2.3, 2.5).
    double global = 0;
    for (float r : b.reward) global += r;
    global = n ? global / n : 0.0;
    pos.resize(n);
    for (int i = 0; i < n; ++i) pos[i] = b.info[i].pos;
    const bool after_step = env_->config().neighbours_after_step();
    std::vector<float> neighbour;
    if (after_step || ablation_reference_) {
      std::vector<uint8_t> ended(n);
      for (int i = 0; i < n; ++i) ended[i] = b.info[i].event != sim::Event::kNone;
      // Respawned in this step: listed now, not among those that acted.
      std::vector<sim::Vec2> spawned;
      if (after_step)
        for (sim::AgentId id : env_->agent_ids())
          if (std::find(acted.begin(), acted.end(), id) == acted.end())
            spawned.push_back(env_->FindVehicle(id)->state.pos);
      if (after_step) {
        global = GlobalRewardAfterStep(b.reward, static_cast<int>(spawned.size()));
        neighbour =
            NeighbourRewardsAfterStep(pos, b.reward, ended, spawned, config_.neighbour_radius_m);
      }
      if (ablation_reference_)
        neighbour = NeighbourAblationRewards(pos, b.reward, ended, spawned, phi, ablation_radius_m_,
                                             after_step);
    } else {
      neighbour = NeighbourRewards(pos, b.reward, config_.neighbour_radius_m);
    }
    for (int i = 0; i < n; ++i) {
      Row row;
      row.id = key_of(acted[i]);
      row.step = t;
      row.obs_at = static_cast<int>(obs_store.size());
      obs_store.insert(obs_store.end(), obs.begin() + static_cast<size_t>(i) * d,
                       obs.begin() + static_cast<size_t>(i + 1) * d);
      row.extra_at = static_cast<int>(extra_store.size());
      if (extra_dim_)
        extra_store.insert(extra_store.end(), extras.begin() + static_cast<size_t>(i) * extra_dim_,
                           extras.begin() + static_cast<size_t>(i + 1) * extra_dim_);
      row.action[0] = actions(0, i);
      row.action[1] = actions(1, i);
      row.logp = logp[i];
      for (int k = 0; k < 4; ++k) row.dist[k] = heads(k, i);
      row.reward = b.reward[i];
      row.reward_n = neighbour[i];
      row.reward_g = static_cast<float>(global);
      row.lcf = lcf[i];
      row.terminated = b.terminated[i];
      row.truncated = b.truncated[i];
      rows.push_back(row);
      episode_reward_ += b.reward[i];
      if (b.info[i].event != sim::Event::kNone) {
        final_obs[key_of(acted[i])].assign(b.obs.begin() + static_cast<size_t>(i) * d,
                                           b.obs.begin() + static_cast<size_t>(i + 1) * d);
        lcf_of_.erase(acted[i]);
        ablation_phi_of_.erase(acted[i]);
        CountEvent(b.info[i].event, &episode_);
        CountEvent(b.info[i].event, &ended);
        ++ended.agents;
      }
    }
    if (env_->done()) {
      proto::EpisodeMetrics e;
      e.set_steps(env_->episode_step());
      e.set_agents(static_cast<int>(env_->agents_spawned()));
      e.set_successes(episode_.successes);
      e.set_crash_vehicle(episode_.crash_vehicle);
      e.set_crash_object(episode_.crash_object);
      e.set_out_of_road(episode_.out_of_road);
      e.set_horizon(episode_.horizon);
      e.set_reward_sum(episode_reward_);
      result.episodes.push_back(e);
    }
  }

  result.agents_ended.set_agents(ended.agents);
  result.agents_ended.set_successes(ended.successes);
  result.agents_ended.set_crash_vehicle(ended.crash_vehicle);
  result.agents_ended.set_crash_object(ended.crash_object);
  result.agents_ended.set_out_of_road(ended.out_of_road);
  result.agents_ended.set_horizon(ended.horizon);

  // Agents still driving at the span's end bootstrap from their current observation.
  const auto live = env_->agent_ids();
  const auto live_obs = env_->observations();
  for (size_t i = 0; i < live.size(); ++i)
    if (!final_obs.count(key_of(live[i])))
      final_obs[key_of(live[i])].assign(live_obs.begin() + i * d, live_obs.begin() + (i + 1) * d);

  // Agent-major: one fragment per agent, in order of first appearance.
  std::unordered_map<int64_t, std::vector<int>> by_agent;
  std::vector<int64_t> order;
  for (int r = 0; r < static_cast<int>(rows.size()); ++r) {
    auto [it, fresh] = by_agent.try_emplace(rows[r].id);
    if (fresh) order.push_back(rows[r].id);
    it->second.push_back(r);
  }
  learner::TrainBatch& out = result.batch;
  out.obs_dim = d;
  out.extra_dim = extra_dim_;
  out.fragment_begin.push_back(0);
  for (int64_t id : order) {
    for (int r : by_agent[id]) {
      const Row& row = rows[r];
      out.obs.insert(out.obs.end(), obs_store.begin() + row.obs_at,
                     obs_store.begin() + row.obs_at + d);
      if (extra_dim_)
        out.critic_extra.insert(out.critic_extra.end(), extra_store.begin() + row.extra_at,
                                extra_store.begin() + row.extra_at + extra_dim_);
      out.actions.insert(out.actions.end(), row.action, row.action + 2);
      out.behaviour_logp.push_back(row.logp);
      out.behaviour_dist.insert(out.behaviour_dist.end(), row.dist, row.dist + 4);
      out.reward.push_back(row.reward);
      out.reward_neighbour.push_back(row.reward_n);
      out.reward_global.push_back(row.reward_g);
      out.terminated.push_back(row.terminated);
      out.truncated.push_back(row.truncated);
      out.lcf.push_back(row.lcf);
      out.step.push_back(row.step);
    }
    out.fragment_begin.push_back(out.size());
    const std::vector<float>& next = final_obs[id];
    out.bootstrap_obs.insert(out.bootstrap_obs.end(), next.begin(), next.end());
    if (extra_dim_) {
      // The neighbours at the next step are not known here: the last step's features.
      const Row& last = rows[by_agent[id].back()];
      out.bootstrap_extra.insert(out.bootstrap_extra.end(), extra_store.begin() + last.extra_at,
                                 extra_store.begin() + last.extra_at + extra_dim_);
    }
  }
  return result;
}

}  // namespace copo::worker
