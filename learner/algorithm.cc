#include "learner/algorithm.h"

#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

#include "common/config/setting_ranges.h"
#include "common/nn/gaussian.h"
#include "common/nn/serialize.h"
#include "common/strings.h"
#include "learner/gae.h"
#include "learner/losses.h"
#include "learner/meta_gradient.h"
#include "learner/thread_pair.h"

namespace copo::learner {
namespace {

using nn::MatrixF;
using nn::VectorF;

constexpr double kHalfPi = M_PI / 2;

constexpr auto kChange = proto::AlgorithmConfig::CLIPPED_CHANGE;
constexpr auto kClamped = proto::AlgorithmConfig::CLAMPED_SQUARE;

const std::vector<AlgorithmTraits>& AllTraits() {
  static const auto* all = new std::vector<AlgorithmTraits>{
      // name, objective, lcf, lcf_in_obs, neighbour critic, global critic, mean field,
      // curriculum, neighbour ablation, the value loss under BY_ALGORITHM (the clipped change
      // for the two CoPO trainers, RLlib 1.11's clamped square for the rest: not a reference
      // loss, kept for the trials of 2026-12-24 that trained with it), the individual critic's
      // bootstrap at a cut from its own last value (CoPO's trainer and CCPPO)
      {"ipo", Objective::kIndividual, LcfMode::kNone, false, false, false, false, false, false,
       kClamped, false},
      {"copo", Objective::kCoordinated, LcfMode::kLearned, true, true, true, false, false, false,
       kChange, true},
      {"mfpo", Objective::kIndividual, LcfMode::kNone, false, false, false, true, false, false,
       kClamped, true},
      {"cl", Objective::kIndividual, LcfMode::kNone, false, false, false, false, true, false,
       kClamped, false},
      {"copo_fixed_lcf", Objective::kCoordinated, LcfMode::kFixed, true, true, false, false, false,
       false, kChange, true},
      {"ipo_global", Objective::kGlobal, LcfMode::kNone, false, false, false, false, false, false,
       kClamped, false},
      {"ipo_neighbour", Objective::kNeighbour, LcfMode::kNone, false, false, false, false, false,
       true, kClamped, false},
      {"ipo_lcf_sweep", Objective::kCoordinated, LcfMode::kUniform, true, true, false, false, false,
       false, kClamped, false},
  };
  return *all;
}

void Standardize(std::vector<float>* v, double* mean_out = nullptr, double* std_out = nullptr) {
  double mean = 0, var = 0;
  for (float x : *v) mean += x;
  mean /= std::max<size_t>(1, v->size());
  for (float x : *v) var += (x - mean) * (x - mean);
  const double sd = std::sqrt(var / std::max<size_t>(1, v->size())) + 1e-8;
  for (float& x : *v) x = static_cast<float>((x - mean) / sd);
  if (mean_out) *mean_out = mean;
  if (std_out) *std_out = sd;
}

}  // namespace

int CriticExtraDim(const proto::AlgorithmConfig& config, int obs_dim) {
  auto traits = TraitsOf(config.name());
  if (!traits.ok() || !traits->mean_field_critic) return 0;
  switch (config.mfpo_critic()) {
    case proto::AlgorithmConfig::MEAN_FIELD_ACTIONS:
      return obs_dim + 2;
    case proto::AlgorithmConfig::MEAN_FIELD:
      return obs_dim;
    case proto::AlgorithmConfig::CONCAT:
      return config.mfpo_neighbours() * (obs_dim + 2);
  }
  return -1;
}

std::vector<std::string> AlgorithmNames() {
  std::vector<std::string> names;
  for (const auto& t : AllTraits()) names.push_back(t.name);
  return names;
}

proto::AlgorithmConfig::ValueLossClip ValueLossOf(const proto::AlgorithmConfig& config,
                                                  const AlgorithmTraits& traits) {
  return config.value_loss_clip() == proto::AlgorithmConfig::BY_ALGORITHM
             ? traits.value_loss_by_algorithm
             : config.value_loss_clip();
}

bool CutBootstrapsFromOwnValue(const proto::AlgorithmConfig& config,
                               const AlgorithmTraits& traits) {
  return config.cut_bootstrap_reference() && traits.cut_bootstrap_from_own_value;
}

proto::AlgorithmConfig ResolvedSettings(proto::AlgorithmConfig config,
                                        const AlgorithmTraits& traits) {
  config.set_value_loss_clip(ValueLossOf(config, traits));
  if (!traits.cut_bootstrap_from_own_value) config.clear_cut_bootstrap_reference();
  return config;
}

StatusOr<AlgorithmTraits> TraitsOf(const std::string& name) {
  for (const auto& t : AllTraits())
    if (t.name == name) return t;
  return Status::Invalid(UnknownName("algorithm", name, AlgorithmNames()));
}

StatusOr<std::unique_ptr<Algorithm>> Algorithm::Create(const proto::AlgorithmConfig& config,
                                                       int obs_dim, int extra_dim) {
  auto traits = TraitsOf(config.name());
  if (!traits.ok()) return traits.status();
  auto bad = [](const std::string& what) { return Status::Invalid(what); };
  if (obs_dim <= 0) return bad("obs_dim must be positive");
  // The schema's ranges (proto/algorithm_config.proto), as copo train checks them.
  if (Status s = config::CheckRanges(config, "algorithm."); !s.ok()) return s;

  std::unique_ptr<Algorithm> a(new Algorithm());
  a->config_ = config;
  a->traits_ = traits.value();
  a->obs_dim_ = obs_dim;
  if (a->traits_.mean_field_critic) {
    const std::string mf = proto::AlgorithmConfig::MfpoCritic_Name(config.mfpo_critic());
    const int need = CriticExtraDim(config, obs_dim);
    if (need < 0) return bad("unknown mfpo_critic " + std::to_string(config.mfpo_critic()));
    if (extra_dim != need)
      return bad("mfpo_critic " + mf + " needs " + std::to_string(need) +
                 " critic extras per transition, the batch has " + std::to_string(extra_dim));
    a->extra_dim_ = extra_dim;
  } else {
    a->extra_dim_ = 0;
  }
  // Separate streams, so that algorithms with more networks still shuffle alike.
  a->rng_.Seed(config.seed());
  a->shuffle_rng_.Seed(config.seed() ^ 0x5b0ff1eULL);
  a->lcf_rng_.Seed(config.seed() ^ 0x1cf1cfULL);
  if (a->traits_.lcf != LcfMode::kNone && !config.lcf_in_observation())
    a->traits_.lcf_in_obs = false;
  if (a->traits_.lcf == LcfMode::kLearned && !config.lcf_meta_update()) a->meta_update_ = false;
  const int lcf_in = a->traits_.lcf_in_obs ? 1 : 0;
  std::vector<int> hidden(config.hidden_layers(), config.hidden_units());
  auto sizes = [&](int in, int out) {
    std::vector<int> s = {in};
    s.insert(s.end(), hidden.begin(), hidden.end());
    s.push_back(out);
    return s;
  };
  nn::AdamConfig adam;
  adam.lr = config.learning_rate();
  a->policy_ = nn::Mlp(sizes(obs_dim + lcf_in, 2 * a->act_dim_));
  a->policy_.Init(a->rng_);
  a->policy_opt_ = nn::Adam(a->policy_.num_params(), adam);
  // The individual critic only where its advantage is used: IPO on the neighbourhood or
  // the global reward trains that reward's critic alone.
  a->has_critic_[0] = a->traits_.objective == Objective::kIndividual ||
                      a->traits_.objective == Objective::kCoordinated;
  a->has_critic_[1] = a->traits_.neighbour_critic || a->traits_.objective == Objective::kNeighbour;
  a->has_critic_[2] = a->traits_.global_critic || a->traits_.objective == Objective::kGlobal;
  for (int k = 0; k < 3; ++k) {
    if (!a->has_critic_[k]) {
      // The individual critic's draws are made even when it is left out, so that every
      // other network starts as it does in the algorithms that have one.
      if (k == 0) nn::Mlp(sizes(obs_dim + lcf_in + a->extra_dim_, 1)).Init(a->rng_);
      continue;
    }
    a->critics_[k] = nn::Mlp(sizes(obs_dim + lcf_in + a->extra_dim_, 1));
    a->critics_[k].Init(a->rng_);
    a->critic_opt_[k] = nn::Adam(a->critics_[k].num_params(), adam);
  }
  a->lcf_ = LcfDistribution::FromMuSigma(config.lcf_mu_initial(), config.lcf_sigma_initial());
  nn::AdamConfig lcf_adam;
  lcf_adam.lr = config.lcf_learning_rate();
  a->lcf_opt_ = nn::Adam(2, lcf_adam);
  a->kl_coeff_ = config.kl_coeff_initial();
  return a;
}

double Algorithm::DrawLcf(Rng& rng) const {
  switch (traits_.lcf) {
    case LcfMode::kNone:
      return 0.0;
    case LcfMode::kLearned:
      return lcf_.Draw(rng);
    case LcfMode::kFixed:
      return LcfDistribution::FromMuSigma(kFixedLcfMu, kFixedLcfSigma).Draw(rng);
    case LcfMode::kUniform:
      return rng.Uniform();
  }
  return 0.0;
}

void Algorithm::BuildInputs(const TrainBatch& b, MatrixF* policy_in, MatrixF* critic_in,
                            MatrixF* bootstrap_in) const {
  const int n = b.size(), frags = b.num_fragments();
  const int lcf_in = traits_.lcf_in_obs ? 1 : 0;
  policy_in->resize(obs_dim_ + lcf_in, n);
  policy_in->topRows(obs_dim_) = nn::ConstMapF(b.obs.data(), obs_dim_, n);
  if (lcf_in)
    // docs/spec.md 1.6: the LCF as (phi + 1) / 2.
    for (int i = 0; i < n; ++i) (*policy_in)(obs_dim_, i) = (b.lcf[i] + 1.0f) / 2;
  critic_in->resize(obs_dim_ + lcf_in + extra_dim_, n);
  critic_in->topRows(obs_dim_ + lcf_in) = *policy_in;
  if (extra_dim_)
    critic_in->bottomRows(extra_dim_) = nn::ConstMapF(b.critic_extra.data(), extra_dim_, n);
  bootstrap_in->resize(critic_in->rows(), frags);
  bootstrap_in->topRows(obs_dim_) = nn::ConstMapF(b.bootstrap_obs.data(), obs_dim_, frags);
  for (int f = 0; f < frags; ++f) {
    if (lcf_in) (*bootstrap_in)(obs_dim_, f) = (b.lcf[b.fragment_begin[f + 1] - 1] + 1.0f) / 2;
  }
  if (extra_dim_)
    bootstrap_in->bottomRows(extra_dim_) =
        nn::ConstMapF(b.bootstrap_extra.data(), extra_dim_, frags);
}

void Algorithm::PolicyHeads(std::span<const float> obs, std::span<const float> lcf, int n,
                            MatrixF* heads) const {
  const int lcf_in = traits_.lcf_in_obs ? 1 : 0;
  MatrixF in(obs_dim_ + lcf_in, n);
  in.topRows(obs_dim_) = nn::ConstMapF(obs.data(), obs_dim_, n);
  if (lcf_in)
    for (int i = 0; i < n; ++i) in(obs_dim_, i) = (lcf[i] + 1.0f) / 2;
  nn::Workspace ws;
  *heads = policy_.Forward(in, &ws);
}

StatusOr<UpdateStats> Algorithm::Update(const TrainBatch& batch) {
  const auto t0 = std::chrono::steady_clock::now();
  if (Status s = batch.Validate(); !s.ok()) {
    ++rejected_;
    return s;
  }
  if (batch.obs_dim != obs_dim_ || batch.act_dim != act_dim_ || batch.extra_dim != extra_dim_) {
    ++rejected_;
    return Status::Invalid("batch shape (obs " + std::to_string(batch.obs_dim) + ", extras " +
                           std::to_string(batch.extra_dim) +
                           ") does not match the algorithm (obs " + std::to_string(obs_dim_) +
                           ", extras " + std::to_string(extra_dim_) + ")");
  }
  const int n = batch.size();
  UpdateStats stats;
  stats.samples = n;
  MatrixF policy_in, critic_in, bootstrap_in;
  BuildInputs(batch, &policy_in, &critic_in, &bootstrap_in);

  // Values and GAE per critic, each with its own reward and gamma (docs/spec.md 2.2, 2.3).
  const std::vector<float>* rewards[3] = {&batch.reward, &batch.reward_neighbour,
                                          &batch.reward_global};
  const float gammas[3] = {config_.gamma(), config_.gamma(), config_.gamma_global()};
  std::vector<float> values[3], returns[3], adv[3];
  // The values of every critic over the batch; the helper thread takes every other critic.
  // Their batch-sized activations are allocated here, on the calling thread (MetaGradient
  // says why).
  std::vector<int> ks;
  for (int k = 0; k < 3; ++k)
    if (has_critic_[k]) ks.push_back(k);
  std::vector<nn::Workspace> value_ws(ks.size());
  for (size_t i = 0; i < ks.size(); ++i) critics_[ks[i]].SizeWorkspace(n, &value_ws[i]);
  ThreadPair pair(config_.threads() > 1);
  pair.Run([&](int parity) {
    for (size_t i = 0; i < ks.size(); ++i) {
      if (static_cast<int>(i % 2) != parity) continue;
      const MatrixF& v = critics_[ks[i]].Forward(critic_in, &value_ws[i]);
      values[ks[i]].assign(v.data(), v.data() + n);
    }
  });
  value_ws.clear();
  // Where a return stops: at a terminal step, and at the horizon too unless it bootstraps
  // (algorithm.bootstrap_at_horizon; RLlib 1.2 ends there, MetaDrive calling it done).
  std::vector<uint8_t> ends(batch.terminated.begin(), batch.terminated.end());
  if (!config_.bootstrap_at_horizon())
    for (int i = 0; i < n; ++i) ends[i] = ends[i] || batch.truncated[i];
  for (int k : ks) {
    nn::Workspace ws;
    const MatrixF& vb = critics_[k].Forward(bootstrap_in, &ws);
    std::vector<float> bootstrap(vb.data(), vb.data() + vb.size());
    // CoPO's trainer and CCPPO bootstrap the individual value at a cut from the cut step's
    // own value, VF_PREDS[-1] (docs/spec.md 2.2).
    if (k == 0 && CutBootstrapsFromOwnValue(config_, traits_))
      for (size_t f = 0; f + 1 < batch.fragment_begin.size(); ++f)
        bootstrap[f] = values[0][batch.fragment_begin[f + 1] - 1];
    // The global value of CoPO is discounted with gamma 1; as the single critic of the
    // IPO-on-global ablation it keeps IPO's gamma.
    const float gamma =
        (k == 2 && traits_.objective == Objective::kGlobal) ? config_.gamma() : gammas[k];
    GaeResult g = ComputeGae(*rewards[k], values[k], ends, batch.fragment_begin, bootstrap, gamma,
                             config_.gae_lambda());
    adv[k] = std::move(g.advantages);
    returns[k] = std::move(g.returns);
  }

  // The advantage PPO maximises.
  std::vector<float> a_policy;
  switch (traits_.objective) {
    case Objective::kIndividual:
      a_policy = adv[0];
      break;
    case Objective::kNeighbour:
      a_policy = adv[1];
      break;
    case Objective::kGlobal:
      a_policy = adv[2];
      break;
    case Objective::kCoordinated:
      // A_C = cos(phi pi/2) A_I + sin(phi pi/2) A_N, each agent its own phi (docs/spec.md 2.3).
      a_policy.resize(n);
      for (int i = 0; i < n; ++i) {
        const double angle = batch.lcf[i] * kHalfPi;
        a_policy[i] = static_cast<float>(std::cos(angle) * adv[0][i] + std::sin(angle) * adv[1][i]);
      }
      break;
  }
  Standardize(&a_policy);

  const std::vector<float> theta_old(policy_.params().begin(), policy_.params().end());
  const nn::ConstMapF actions(batch.actions.data(), act_dim_, n);
  const nn::ConstMapF behaviour(batch.behaviour_dist.data(), 2 * act_dim_, n);
  const float eps = config_.clip_epsilon(), vclip = config_.value_clip();
  const int mb = std::min(config_.minibatch_size(), n);
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  double kl_sum = 0, policy_loss_sum = 0, entropy_sum = 0, vloss_sum[3] = {0, 0, 0};
  int last_epoch_batches = 0;

  // Each network updates on the minibatch independently of the others, so with two
  // threads they are split in two groups (policy and V_N | V_I and V_G, or policy | V_I):
  // the result is the same bit for bit whatever the thread count. The minibatch's inputs
  // are gathered once for all of them: the policy reads the top rows of the critics'.
  struct NetScratch {
    MatrixF act, beh;
    std::vector<float> a, b;
    std::vector<float> grad;
    nn::Workspace ws;
  };
  NetScratch scratch[4];
  MatrixF minibatch_in;
  auto update_policy = [&](std::span<const int> idx, bool last_epoch) {
    NetScratch& w = scratch[0];
    nn::GatherColumns(actions, idx, &w.act);
    nn::GatherColumns(behaviour, idx, &w.beh);
    w.a.resize(idx.size());
    w.b.resize(idx.size());
    for (size_t j = 0; j < idx.size(); ++j) {
      w.a[j] = batch.behaviour_logp[idx[j]];
      w.b[j] = a_policy[idx[j]];
    }
    // Clipped surrogate plus the adaptive KL penalty (docs/spec.md 2.2).
    const MatrixF& head = policy_.Forward(minibatch_in.topRows(policy_in.rows()), &w.ws);
    const PolicyLoss pl = ClippedSurrogateLoss(head, w.act, w.beh, w.a, w.b, eps, kl_coeff_);
    if (last_epoch) {
      kl_sum += pl.kl;
      policy_loss_sum += pl.loss;
      entropy_sum += nn::GaussianEntropy(head).mean();
      ++last_epoch_batches;
    }
    w.grad.assign(policy_.num_params(), 0.0f);
    policy_.Backward(&w.ws, pl.d_head, w.grad);
    policy_opt_.Step(policy_.params(), w.grad);
  };
  auto update_critic = [&](int k, std::span<const int> idx, bool last_epoch) {
    // Each critic on its own GAE targets with value clipping (docs/spec.md 2.2, 2.3).
    NetScratch& w = scratch[1 + k];
    w.a.resize(idx.size());
    w.b.resize(idx.size());
    for (size_t j = 0; j < idx.size(); ++j) {
      w.a[j] = values[k][idx[j]];
      w.b[j] = returns[k][idx[j]];
    }
    const MatrixF& v = critics_[k].Forward(minibatch_in, &w.ws);
    ValueLoss vl = ValueLossOf(config_, traits_) == proto::AlgorithmConfig::CLAMPED_SQUARE
                       ? ClampedSquareValueLoss(v, w.b, vclip)
                       : ClippedValueLoss(v, w.a, w.b, vclip);
    vl.d_v *= config_.value_loss_weight();
    w.grad.assign(critics_[k].num_params(), 0.0f);
    critics_[k].Backward(&w.ws, vl.d_v, w.grad);
    critic_opt_[k].Step(critics_[k].params(), w.grad);
    if (last_epoch) vloss_sum[k] += vl.loss;
  };
  // Task t: 0 the policy, 1 + k critic k. The helper thread takes every other task.
  std::vector<int> tasks = {0};
  for (int k = 0; k < 3; ++k)
    if (has_critic_[k]) tasks.push_back(1 + k);

  for (int epoch = 0; epoch < config_.sgd_epochs(); ++epoch) {
    // Reshuffled each epoch (docs/spec.md 2.2), reproducible from the seed.
    for (int i = n - 1; i > 0; --i) std::swap(order[i], order[shuffle_rng_.Below(i + 1)]);
    const bool last_epoch = epoch == config_.sgd_epochs() - 1;
    for (int start = 0; start + mb <= n; start += mb) {
      const std::span<const int> idx(order.data() + start, mb);
      nn::GatherColumns(critic_in, idx, &minibatch_in);
      pair.Run([&](int parity) {
        for (size_t t = 0; t < tasks.size(); ++t) {
          if (static_cast<int>(t % 2) != parity) continue;
          if (tasks[t] == 0)
            update_policy(idx, last_epoch);
          else
            update_critic(tasks[t] - 1, idx, last_epoch);
        }
      });
    }
  }
  const int batches = std::max(1, last_epoch_batches);
  stats.kl = kl_sum / batches;
  stats.policy_loss = policy_loss_sum / batches;
  stats.entropy = entropy_sum / batches;
  for (int k = 0; k < 3; ++k) stats.value_loss[k] = vloss_sum[k] / batches;
  // Adaptive KL coefficient (docs/spec.md 2.2).
  if (stats.kl > 2 * config_.kl_target())
    kl_coeff_ *= 1.5;
  else if (stats.kl < config_.kl_target() / 2)
    kl_coeff_ *= 0.5;
  stats.kl_coeff = kl_coeff_;
  {
    // Multiply-adds: the values, then per PPO minibatch every network's forward pass and
    // its backward pass (weight gradients of every layer, signals through all but the first).
    double values_per_sample = 0, ppo_per_sample = 0;
    auto add = [&](const nn::Mlp& net, bool is_critic) {
      const double f = net.FlopsPerSample(), first = double(net.in_dim()) * net.sizes()[1];
      if (is_critic) values_per_sample += f;
      ppo_per_sample += 3 * f - first;
    };
    add(policy_, false);
    for (int k = 0; k < 3; ++k)
      if (has_critic_[k]) add(critics_[k], true);
    stats.flops = 2 * (double(n) * values_per_sample +
                       ppo_per_sample * config_.sgd_epochs() * static_cast<double>(n / mb * mb));
  }

  if (traits_.lcf == LcfMode::kLearned && meta_update_)
    MetaUpdate(batch, policy_in, theta_old, adv[0], adv[1], adv[2], pair, &stats);
  stats.lcf_mu = lcf_.mu();
  stats.lcf_sigma = lcf_.sigma();
  ++iterations_;
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return stats;
}

void Algorithm::MetaUpdate(const TrainBatch& batch, const MatrixF& policy_in,
                           const std::vector<float>& theta_old, const std::vector<float>& adv_i,
                           const std::vector<float>& adv_n, const std::vector<float>& adv_g,
                           ThreadPair& pair, UpdateStats* stats) {
  // docs/spec.md 2.3 / paper Eq. 8-11: J_LCF = mean_i c_i A_Phi(i), with
  //   g   = grad_theta_new of the clipped surrogate on the standardised A_G,
  //   c_i = g . grad_theta_old log pi_old(a_i | s_i),
  //   A_Phi(i) = (cos psi_i A_I + sin psi_i A_N - m) / s,  psi_i = mu pi/2 + sigma eps_i
  //   (sigma eps_i pi/2 with algorithm.lcf_sigma_scaled).
  const int n = batch.size();
  std::vector<float> a_global = adv_g;
  Standardize(&a_global);
  // m and s: of the coordinated advantage over the whole batch, with each agent's phi.
  double m = 0, s2 = 0;
  for (int i = 0; i < n; ++i) {
    const double angle = batch.lcf[i] * kHalfPi;
    m += std::cos(angle) * adv_i[i] + std::sin(angle) * adv_n[i];
  }
  m /= n;
  for (int i = 0; i < n; ++i) {
    const double angle = batch.lcf[i] * kHalfPi;
    const double c = std::cos(angle) * adv_i[i] + std::sin(angle) * adv_n[i] - m;
    s2 += c * c;
  }
  const double s = std::sqrt(s2 / n) + 1e-8;

  nn::Mlp old_policy = policy_;
  std::copy(theta_old.begin(), theta_old.end(), old_policy.params().begin());
  const nn::ConstMapF actions(batch.actions.data(), act_dim_, n);
  const float eps = config_.clip_epsilon();
  const int mb = std::min(config_.lcf_minibatch_size(), n);
  const LcfForm lcf_form{config_.lcf_per_sample(), config_.lcf_sigma_scaled()};
  MetaGradient meta(policy_, old_policy, policy_in, actions, batch.behaviour_logp, a_global, eps,
                    mb, pair);
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::vector<double> noise(mb);
  std::vector<float> c_mb(mb), ai_mb(mb), an_mb(mb);
  VectorF c;
  double objective_sum = 0, means_sum = 0, covariance_sum = 0;
  int steps = 0;
  for (int epoch = 0; epoch < config_.lcf_epochs(); ++epoch) {
    for (int i = n - 1; i > 0; --i) std::swap(order[i], order[lcf_rng_.Below(i + 1)]);
    for (int start = 0; start + mb <= n; start += mb) {
      const std::span<const int> idx(order.data() + start, mb);
      meta.Coefficients(idx, &c);

      // Fresh reparameterised angles, then J and its gradient w.r.t. (p, q).
      for (int j = 0; j < mb; ++j) {
        noise[j] = lcf_rng_.Normal();
        c_mb[j] = c[j];
        ai_mb[j] = adv_i[idx[j]];
        an_mb[j] = adv_n[idx[j]];
      }
      const LcfObjective lo =
          LcfObjectiveAndGrad(c_mb, ai_mb, an_mb, noise, m, s, lcf_.p, lcf_.q, lcf_form);
      const double objective = lo.objective;
      // Ascent: Adam descends the negated objective.
      const float lcf_grad[2] = {static_cast<float>(-lo.d_p), static_cast<float>(-lo.d_q)};
      float pq[2] = {static_cast<float>(lcf_.p), static_cast<float>(lcf_.q)};
      lcf_opt_.Step(pq, lcf_grad);
      lcf_.p = pq[0];
      lcf_.q = pq[1];
      lcf_.ClipQ();
      objective_sum += objective;
      means_sum += lo.d_mu_means;
      covariance_sum += lo.d_mu_covariance;
      ++steps;
    }
  }
  stats->lcf_objective = steps ? objective_sum / steps : 0.0;
  stats->lcf_grad_means = steps ? means_sum / steps : 0.0;
  stats->lcf_grad_covariance = steps ? covariance_sum / steps : 0.0;
  stats->flops += meta.flops();
}

namespace {

void SaveAdam(const nn::Adam& adam, proto::OptimizerState* out) {
  out->mutable_m()->Assign(adam.m().begin(), adam.m().end());
  out->mutable_v()->Assign(adam.v().begin(), adam.v().end());
  out->set_steps(adam.steps());
}

Status LoadAdam(const proto::OptimizerState& in, size_t size, const char* what, nn::Adam* adam) {
  if (static_cast<size_t>(in.m_size()) != size || static_cast<size_t>(in.v_size()) != size)
    return Status::Invalid(std::string("checkpoint: optimizer state of the ") + what + " has " +
                           std::to_string(in.m_size()) + " values, expected " +
                           std::to_string(size));
  adam->m().assign(in.m().begin(), in.m().end());
  adam->v().assign(in.v().begin(), in.v().end());
  adam->set_steps(in.steps());
  return Status::Ok();
}

void SaveRng(const Rng& rng, proto::Checkpoint* out) {
  for (uint64_t w : rng.State()) out->add_rng_state(w);
}

}  // namespace

void Algorithm::Save(proto::Checkpoint* out) const {
  out->set_schema_version(proto::Schema::CURRENT);
  *out->mutable_algorithm() = config_;
  out->set_obs_dim(obs_dim_);
  out->set_extra_dim(extra_dim_);
  nn::ToProto(policy_, out->mutable_policy());
  SaveAdam(policy_opt_, out->mutable_policy_optimizer());
  out->clear_critics();
  out->clear_critic_optimizers();
  for (int k = 0; k < 3; ++k) {
    proto::MlpParams* c = out->add_critics();
    proto::OptimizerState* o = out->add_critic_optimizers();
    if (!has_critic_[k]) continue;
    nn::ToProto(critics_[k], c);
    SaveAdam(critic_opt_[k], o);
  }
  out->set_lcf_p(lcf_.p);
  out->set_lcf_q(lcf_.q);
  SaveAdam(lcf_opt_, out->mutable_lcf_optimizer());
  out->set_kl_coeff(kl_coeff_);
  out->clear_rng_state();
  SaveRng(rng_, out);
  SaveRng(shuffle_rng_, out);
  SaveRng(lcf_rng_, out);
  out->set_iteration(iterations_);
}

Status Algorithm::Load(const proto::Checkpoint& in) {
  if (in.schema_version() != proto::Schema::CURRENT)
    return Status::Invalid("checkpoint schema version " + std::to_string(in.schema_version()) +
                           ", expected " + std::to_string(proto::Schema::CURRENT));
  if (in.algorithm().name() != config_.name())
    return Status::Invalid("checkpoint is of algorithm '" + in.algorithm().name() + "', not '" +
                           config_.name() + "'");
  if (in.obs_dim() != obs_dim_ || in.extra_dim() != extra_dim_)
    return Status::Invalid("checkpoint has observation size " + std::to_string(in.obs_dim()) +
                           " and critic extras " + std::to_string(in.extra_dim()) + ", expected " +
                           std::to_string(obs_dim_) + " and " + std::to_string(extra_dim_));
  if (in.critics_size() != 3 || in.critic_optimizers_size() != 3 || in.rng_state_size() != 18)
    return Status::Invalid("checkpoint is incomplete (critics or random state missing)");
  // Into a copy first, so that a bad checkpoint changes nothing.
  Algorithm next = *this;
  if (Status s = nn::FromProto(in.policy(), &next.policy_); !s.ok()) return s;
  if (Status s =
          LoadAdam(in.policy_optimizer(), next.policy_.num_params(), "policy", &next.policy_opt_);
      !s.ok())
    return s;
  for (int k = 0; k < 3; ++k) {
    if (!has_critic_[k]) continue;
    if (Status s = nn::FromProto(in.critics(k), &next.critics_[k]); !s.ok()) return s;
    if (Status s = LoadAdam(in.critic_optimizers(k), next.critics_[k].num_params(), "critic",
                            &next.critic_opt_[k]);
        !s.ok())
      return s;
  }
  if (Status s = LoadAdam(in.lcf_optimizer(), 2, "LCF", &next.lcf_opt_); !s.ok()) return s;
  next.lcf_.p = in.lcf_p();
  next.lcf_.q = in.lcf_q();
  next.kl_coeff_ = in.kl_coeff();
  Rng* streams[3] = {&next.rng_, &next.shuffle_rng_, &next.lcf_rng_};
  for (int r = 0; r < 3; ++r) {
    std::array<uint64_t, 6> st;
    for (int w = 0; w < 6; ++w) st[w] = in.rng_state(r * 6 + w);
    streams[r]->SetState(st);
  }
  next.iterations_ = in.iteration();
  *this = std::move(next);
  return Status::Ok();
}

void Algorithm::SaveWeights(int64_t version, proto::Weights* out) const {
  out->set_policy_version(version);
  out->set_algorithm(config_.name());
  nn::ToProto(policy_, out->mutable_policy());
  out->set_lcf_p(lcf_.p);
  out->set_lcf_q(lcf_.q);
}

Status Algorithm::LoadWeights(const proto::Weights& in) {
  if (in.algorithm() != config_.name())
    return Status::Invalid("weights are of algorithm '" + in.algorithm() + "', not '" +
                           config_.name() + "'");
  if (Status s = nn::FromProto(in.policy(), &policy_); !s.ok()) return s;
  lcf_.p = in.lcf_p();
  lcf_.q = in.lcf_q();
  return Status::Ok();
}

void KeepUpdateMemory() {
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
}

int CurriculumAgents(int num_agents, int64_t done, int64_t total) {
  // docs/spec.md 2.4: 4 equal phases of 25, 50, 75 and 100 % of the agents, rounded down as
  // the CoPO repository's ippo_cl.py does (int(target_num_agents / 4 * k)): 10 agents give
  // 2, 5, 7, 10.
  const int64_t phase = total > 0 ? std::min<int64_t>(3, done * 4 / total) : 3;
  return std::max(1, static_cast<int>(num_agents * (phase + 1) / 4));
}

bool CountsForMeasures(bool curriculum, int64_t env_steps, int64_t total_env_steps) {
  return !curriculum || env_steps * 4 > total_env_steps * 3;
}

}  // namespace copo::learner
