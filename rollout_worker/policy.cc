#include "rollout_worker/policy.h"

#include <algorithm>

#include "common/nn/gaussian.h"
#include "learner/lcf.h"
#include "learner/npz_policy.h"
#include "learner/published_lcf.h"

namespace copo::worker {

void RandomPolicy::Act(const sim::MultiAgentEnv& env, std::span<float> actions) {
  for (float& a : actions) a = static_cast<float>(rng_.Uniform(-1.0, 1.0));
}

StatusOr<std::unique_ptr<LearnedPolicy>> LearnedPolicy::FromCheckpoint(
    const proto::Checkpoint& ckpt) {
  auto algo = learner::Algorithm::Create(ckpt.algorithm(), ckpt.obs_dim(), ckpt.extra_dim());
  if (!algo.ok()) return algo.status();
  if (Status s = algo.value()->Load(ckpt); !s.ok()) return s;
  std::unique_ptr<LearnedPolicy> p(new LearnedPolicy());
  p->algo_ = std::move(algo.value());
  p->scenario_ = ckpt.scenario();
  // The centre of the distribution training drew from (learner::ExportedLcf).
  p->lcf_mean_ = p->takes_lcf() ? learner::ExportedLcf(*p->algo_).first : 0.0;
  return p;
}

StatusOr<std::unique_ptr<LearnedPolicy>> LearnedPolicy::FromCheckpoint(
    const proto::Checkpoint& ckpt, const sim::MultiAgentEnv& env) {
  if (ckpt.obs_dim() != env.obs_dim())
    return Status::Invalid("checkpoint from scenario '" + ckpt.scenario() +
                           "' has observation size " + std::to_string(ckpt.obs_dim()) +
                           ", the env '" + env.config().scenario() + "' has " +
                           std::to_string(env.obs_dim()));
  return FromCheckpoint(ckpt);
}

StatusOr<std::unique_ptr<LearnedPolicy>> LearnedPolicy::FromNpz(const std::string& path,
                                                                int obs_dim,
                                                                std::optional<double> lcf_mean,
                                                                std::optional<double> lcf_std) {
  auto npz = learner::ReadPolicyNpz(path);
  if (!npz.ok()) return npz.status();
  auto algo = learner::AlgorithmFromNpz(npz.value(), obs_dim, path);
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
    const auto published = learner::PublishedLcfOf(path);
    const double mean =
        lcf_mean.value_or(npz->lcf_mean.value_or(published ? published->mean : 0.0));
    const double sigma = lcf_std.value_or(npz->lcf_std.value_or(published ? published->std : 0.1));
    // The distribution DrawLcf draws from; Act draws from it only with lcf_std.
    algo.value()->set_lcf(
        learner::LcfDistribution::FromMuSigma(std::clamp(mean, -0.999999, 0.999999), sigma));
    if (!lcf_std) p->fixed_lcf_ = mean;
    p->lcf_mean_ = mean;
  }
  p->algo_ = std::move(algo.value());
  return p;
}

void LearnedPolicy::Reset(uint64_t seed) {
  rng_.Seed(seed ^ 0x1ea2edULL);
  lcf_.clear();
}

void LearnedPolicy::ActRows(std::span<const float> obs, std::span<const float> lcf, int n,
                            bool stochastic, bool clip, std::span<float> actions) {
  if (n == 0) return;
  nn::MatrixF heads;  // (mean steer, mean throttle, log-std, log-std) x n
  algo_->PolicyHeads(obs, lcf, n, &heads);
  if (stochastic) {
    const nn::MatrixF a = nn::GaussianSample(heads, rng_);
    for (int i = 0; i < 2 * n; ++i) actions[i] = a.data()[i];
  } else {
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < 2; ++j) actions[2 * i + j] = heads(j, i);
  }
  if (clip)
    for (int i = 0; i < 2 * n; ++i) actions[i] = std::clamp(actions[i], -1.0f, 1.0f);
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
  ActRows(env.observations(), lcf, n, /*stochastic=*/true, /*clip=*/true, actions);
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
