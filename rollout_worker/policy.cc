#include "rollout_worker/policy.h"

#include <algorithm>

#include "common/nn/gaussian.h"
#include "learner/lcf.h"
#include "learner/npz_policy.h"

namespace copo::worker {

void RandomPolicy::Act(const sim::MultiAgentEnv& env, std::span<float> actions) {
  for (float& a : actions) a = static_cast<float>(rng_.Uniform(-1.0, 1.0));
}

StatusOr<std::unique_ptr<LearnedPolicy>> LearnedPolicy::FromCheckpoint(
    const proto::Checkpoint& ckpt, const sim::MultiAgentEnv& env) {
  if (ckpt.obs_dim() != env.obs_dim())
    return Status::Invalid("checkpoint from scenario '" + ckpt.scenario() +
                           "' has observation size " + std::to_string(ckpt.obs_dim()) +
                           ", the env '" + env.config().scenario() + "' has " +
                           std::to_string(env.obs_dim()));
  auto algo = learner::Algorithm::Create(ckpt.algorithm(), ckpt.obs_dim(), ckpt.extra_dim());
  if (!algo.ok()) return algo.status();
  if (Status s = algo.value()->Load(ckpt); !s.ok()) return s;
  std::unique_ptr<LearnedPolicy> p(new LearnedPolicy());
  p->algo_ = std::move(algo.value());
  return p;
}

StatusOr<std::unique_ptr<LearnedPolicy>> LearnedPolicy::FromNpz(const std::string& path,
                                                                const sim::MultiAgentEnv& env,
                                                                std::optional<double> lcf_mean,
                                                                std::optional<double> lcf_std) {
  auto npz = learner::ReadPolicyNpz(path);
  if (!npz.ok()) return npz.status();
  auto algo = learner::AlgorithmFromNpz(npz.value(), env.obs_dim(), path);
  if (!algo.ok()) return algo.status();
  const bool copo = algo.value()->traits().lcf_in_obs;
  if (!copo && (lcf_mean || lcf_std))
    return Status::Invalid(path +
                           ": --lcf-mean / --lcf-std apply to CoPO populations only (this "
                           "policy takes no LCF input)");
  if (lcf_mean && !(*lcf_mean >= -1 && *lcf_mean <= 1))
    return Status::Invalid("--lcf-mean must be in [-1, 1] (phi units, 1 = 90 deg)");
  if (lcf_std && !(*lcf_std > 0 && *lcf_std <= 1))
    return Status::Invalid("--lcf-std must be in (0, 1]");
  std::unique_ptr<LearnedPolicy> p(new LearnedPolicy());
  if (copo) {
    const double mean = lcf_mean.value_or(npz->lcf_mean.value_or(0.0));
    if (lcf_std)
      algo.value()->set_lcf(
          learner::LcfDistribution::FromMuSigma(std::clamp(mean, -0.999999, 0.999999), *lcf_std));
    else
      p->fixed_lcf_ = mean;
  }
  p->algo_ = std::move(algo.value());
  return p;
}

void LearnedPolicy::Reset(uint64_t seed) {
  rng_.Seed(seed ^ 0x1ea2edULL);
  lcf_.clear();
}

void LearnedPolicy::Act(const sim::MultiAgentEnv& env, std::span<float> actions) {
  const auto ids = env.agent_ids();
  const int n = static_cast<int>(ids.size());
  if (n == 0) return;
  std::vector<float> lcf(n);
  for (int i = 0; i < n; ++i) {
    auto [it, fresh] = lcf_.try_emplace(ids[i], 0.0f);
    if (fresh) it->second = static_cast<float>(fixed_lcf_ ? *fixed_lcf_ : algo_->DrawLcf(rng_));
    lcf[i] = it->second;
  }
  nn::MatrixF heads;
  algo_->PolicyHeads(env.observations(), lcf, n, &heads);
  const nn::MatrixF a = nn::GaussianSample(heads, rng_);
  for (int i = 0; i < 2 * n; ++i) actions[i] = std::clamp(a.data()[i], -1.0f, 1.0f);
}

void MixedPolicy::Act(const sim::MultiAgentEnv& env, std::span<float> actions) {
  learned_->Act(env, actions);
  const auto ids = env.agent_ids();
  mask_.assign(ids.size(), 0);
  for (size_t i = 0; i < ids.size(); ++i) mask_[i] = IsHeuristic(ids[i], fraction_);
  heuristic_.Act(env, mask_, actions);
}

std::vector<std::string> BuiltinPolicyNames() { return {"heuristic", "random"}; }

std::unique_ptr<Policy> MakeBuiltinPolicy(const std::string& name, const sim::MultiAgentEnv& env) {
  if (name == "heuristic") return std::make_unique<HeuristicPolicy>(env);
  if (name == "random") return std::make_unique<RandomPolicy>();
  return nullptr;
}

}  // namespace copo::worker
