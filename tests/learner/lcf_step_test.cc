// One whole CoPO update through Algorithm::Update, its LCF step recomputed here from the
// spec (docs/spec.md 2.3) with explicit per-sample gradients in double precision: the
// logged parts of the LCF gradient (progress.csv lcf_grad_means, lcf_grad_covariance) and
// the LCF distribution it ends with must agree, for both estimators and both forms of the
// angle. The policy really moves in the PPO epochs and some samples are clipped, so that a
// swap of the updated and behaviour policies, a missing standardisation of A_G, a sign slip
// in either LCF parameter or the estimators swapped at the call site all show.
//
// The critics are zeroed and GAE's lambda is 0, so that every advantage is its reward
// (A = r + gamma V(s') - V(s) with V = 0) and the recomputation needs no critic. The LCF
// step's minibatch order and noise come from the algorithm's LCF stream, seeded with
// seed ^ 0x1cf1cf (learner/algorithm.cc), which this test replays.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "common/nn/adam.h"
#include "common/nn/gaussian.h"
#include "learner/algorithm.h"
#include "learner/synthetic_batch.h"

namespace copo::learner {
namespace {

constexpr int kObs = 5;
constexpr uint64_t kSeed = 7;

proto::AlgorithmConfig StepConfig(bool per_sample, bool sigma_scaled) {
  proto::AlgorithmConfig c;
  c.set_name("copo");
  c.set_seed(kSeed);
  c.set_hidden_units(16);
  c.set_minibatch_size(64);
  c.set_learning_rate(1e-2f);  // large, so that the updated policy is far from the old one
  c.set_gae_lambda(0.0f);
  c.set_lcf_epochs(2);
  c.set_lcf_minibatch_size(64);
  c.set_lcf_learning_rate(1e-2f);  // large, so that the LCF moves visibly
  c.set_lcf_per_sample(per_sample);
  c.set_lcf_sigma_scaled(sigma_scaled);
  return c;
}

// d log pi(a_i | s_i) / d theta for one sample, in double.
std::vector<double> LogProbGradient(const nn::Mlp& net, const nn::MatrixF& x,
                                    const nn::MatrixF& a) {
  nn::Workspace ws;
  const nn::MatrixF head = net.Forward(x, &ws);
  std::vector<float> grad(net.num_params(), 0.0f);
  net.Backward(&ws, nn::GaussianLogProbGrad(head, a), grad);
  return {grad.begin(), grad.end()};
}

double Dot(const std::vector<double>& u, const std::vector<double>& v) {
  return std::inner_product(u.begin(), u.end(), v.begin(), 0.0);
}

std::vector<double> Standardised(const std::vector<float>& v) {
  double mean = 0, var = 0;
  for (float x : v) mean += x / static_cast<double>(v.size());
  for (float x : v) var += (x - mean) * (x - mean) / static_cast<double>(v.size());
  std::vector<double> out;
  for (float x : v) out.push_back((x - mean) / (std::sqrt(var) + 1e-8));
  return out;
}

struct Recomputed {
  double means = 0, covariance = 0;  // the logged parts, means over the steps
  double p = 0, q = 0;               // the LCF parameters after the step
  int clipped = 0;
};

Recomputed RecomputeLcfStep(const proto::AlgorithmConfig& config, const TrainBatch& b,
                            const nn::Mlp& before, const nn::Mlp& after, LcfDistribution lcf) {
  const int n = b.size(), mb = config.lcf_minibatch_size();
  const double eps = config.clip_epsilon();
  std::vector<std::vector<double>> grad_new(n), grad_old(n);
  std::vector<double> ratio(n);
  for (int i = 0; i < n; ++i) {
    nn::MatrixF x(kObs + 1, 1), a(2, 1);
    for (int k = 0; k < kObs; ++k) x(k, 0) = b.obs[static_cast<size_t>(i) * kObs + k];
    x(kObs, 0) = (b.lcf[i] + 1.0f) / 2;  // docs/spec.md 1.6
    a << b.actions[2 * i], b.actions[2 * i + 1];
    grad_new[i] = LogProbGradient(after, x, a);
    grad_old[i] = LogProbGradient(before, x, a);
    nn::Workspace ws;
    ratio[i] = std::exp(nn::GaussianLogProb(after.Forward(x, &ws), a)[0] - b.behaviour_logp[i]);
  }
  // A_I, A_N and A_G are the rewards (see the top of the file); A_G standardised.
  const std::vector<double> a_global = Standardised(b.reward_global);
  double m = 0, s2 = 0;
  std::vector<double> a_c(n);
  for (int i = 0; i < n; ++i) {
    const double angle = b.lcf[i] * M_PI / 2;
    a_c[i] = std::cos(angle) * b.reward[i] + std::sin(angle) * b.reward_neighbour[i];
    m += a_c[i] / n;
  }
  for (int i = 0; i < n; ++i) s2 += (a_c[i] - m) * (a_c[i] - m) / n;
  const double s = std::sqrt(s2) + 1e-8;
  // The surrogate min(r A, clip(r) A) passes a gradient only where its unclipped branch is
  // the smaller one.
  std::vector<double> weight(n);
  Recomputed out;
  for (int i = 0; i < n; ++i) {
    const double r = ratio[i], clipped_r = std::clamp(r, 1 - eps, 1 + eps);
    const bool unclipped = r * a_global[i] <= clipped_r * a_global[i];
    weight[i] = unclipped ? r * a_global[i] / mb : 0.0;
    out.clipped += unclipped ? 0 : 1;
  }

  Rng rng(config.seed() ^ 0x1cf1cfULL);
  nn::AdamConfig adam_config;
  adam_config.lr = config.lcf_learning_rate();
  nn::Adam adam(2, adam_config);
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  int steps = 0;
  for (int epoch = 0; epoch < config.lcf_epochs(); ++epoch) {
    for (int i = n - 1; i > 0; --i) std::swap(order[i], order[rng.Below(i + 1)]);
    for (int start = 0; start + mb <= n; start += mb) {
      std::vector<double> g(grad_new[0].size(), 0.0);
      for (int k = start; k < start + mb; ++k)
        for (size_t t = 0; t < g.size(); ++t) g[t] += weight[order[k]] * grad_new[order[k]][t];
      const double mu = lcf.mu(), sigma = lcf.sigma();
      std::vector<double> c(mb), dpsi(mb), noise(mb);
      double c_mean = 0;
      for (int j = 0; j < mb; ++j) {
        const int i = order[start + j];
        noise[j] = rng.Normal();
        c[j] = Dot(g, grad_old[i]);
        c_mean += c[j] / mb;
        const double psi = config.lcf_sigma_scaled() ? (mu + sigma * noise[j]) * M_PI / 2
                                                     : mu * M_PI / 2 + sigma * noise[j];
        dpsi[j] = (-std::sin(psi) * b.reward[i] + std::cos(psi) * b.reward_neighbour[i]) / s;
      }
      // dJ/dmu and dJ/dsigma of J = mean_j c_j A_Phi(j), or mean(c) mean(A_Phi).
      const double sigma_scale = config.lcf_sigma_scaled() ? M_PI / 2 : 1.0;
      double d_mu = 0, d_sigma = 0, d_mean = 0, cd_mean = 0;
      for (int j = 0; j < mb; ++j) {
        const double w = config.lcf_per_sample() ? c[j] : c_mean;
        d_mu += w * dpsi[j] * (M_PI / 2) / mb;
        d_sigma += w * dpsi[j] * sigma_scale * noise[j] / mb;
        d_mean += dpsi[j] * (M_PI / 2) / mb;
        cd_mean += c[j] * dpsi[j] * (M_PI / 2) / mb;
      }
      out.means += c_mean * d_mean;
      out.covariance += cd_mean - c_mean * d_mean;
      // Ascent in p and q (mu = tanh p, sigma = exp q): Adam descends the negated gradient.
      const float grad[2] = {static_cast<float>(-d_mu * (1 - mu * mu)),
                             static_cast<float>(-d_sigma * sigma)};
      float pq[2] = {static_cast<float>(lcf.p), static_cast<float>(lcf.q)};
      adam.Step(pq, grad);
      lcf.p = pq[0];
      lcf.q = pq[1];
      lcf.ClipQ();
      ++steps;
    }
  }
  out.means /= steps;
  out.covariance /= steps;
  out.p = lcf.p;
  out.q = lcf.q;
  return out;
}

class LcfStep : public testing::TestWithParam<std::tuple<bool, bool>> {};

TEST_P(LcfStep, LoggedGradientAndNewLcfMatchARecomputationFromPerSampleGradients) {
  const auto [per_sample, sigma_scaled] = GetParam();
  const proto::AlgorithmConfig config = StepConfig(per_sample, sigma_scaled);
  auto created = Algorithm::Create(config, kObs);
  ASSERT_TRUE(created.ok()) << created.status().message();
  Algorithm& algo = *created.value();
  for (int k = 0; k < 3; ++k) {
    nn::Mlp* critic = algo.mutable_critic(k);
    ASSERT_NE(critic, nullptr);
    std::fill(critic->params().begin(), critic->params().end(), 0.0f);
  }
  SyntheticBatchSpec spec;
  spec.fragments = 16;
  spec.length = 16;
  spec.lcf = std::nanf("");  // each agent its own phi
  // A global reward far from standard, so that a missing standardisation shows, and
  // neighbours' rewards that go with the own ones, so that the estimators differ.
  spec.rewards = [](Rng& rng, float* ri, float* rn, float* rg) {
    *ri = static_cast<float>(rng.Normal());
    *rn = static_cast<float>(0.5 * *ri + rng.Normal());
    *rg = static_cast<float>(3.0 + 5.0 * rng.Normal());
  };
  // An LCF away from 0, so that both parts of the angle matter.
  algo.set_lcf(LcfDistribution::FromMuSigma(0.3, 0.2));
  const TrainBatch batch = MakeSyntheticBatch(algo, spec, 21);
  const nn::Mlp before = algo.policy();
  const LcfDistribution lcf_before = algo.lcf();

  auto stats = algo.Update(batch);
  ASSERT_TRUE(stats.ok()) << stats.status().message();
  const Recomputed want = RecomputeLcfStep(config, batch, before, algo.policy(), lcf_before);

  // The update was a real one: the policy moved and some samples are clipped.
  double moved = 0;
  for (int t = 0; t < before.num_params(); ++t)
    moved = std::max(moved, double(std::fabs(before.params()[t] - algo.policy().params()[t])));
  EXPECT_GT(moved, 0.01);
  EXPECT_GT(want.clipped, 0);
  EXPECT_LT(want.clipped, batch.size());

  auto near = [](double got, double expect) {
    return std::fabs(got - expect) <= 2e-3 * std::fabs(expect) + 1e-7;
  };
  EXPECT_PRED2(near, stats->lcf_grad_means, want.means);
  EXPECT_PRED2(near, stats->lcf_grad_covariance, want.covariance);
  EXPECT_NEAR(algo.lcf().p, want.p, 1e-4);
  EXPECT_NEAR(algo.lcf().q, want.q, 1e-4);
  // Both parameters moved, by more than the tolerance.
  EXPECT_GT(std::fabs(want.p - lcf_before.p), 0.01);
  EXPECT_GT(std::fabs(want.q - lcf_before.q), 0.01);
  EXPECT_GT(std::fabs(want.covariance), 1e-3);
}

INSTANTIATE_TEST_SUITE_P(BothEstimatorsBothAngles, LcfStep,
                         testing::Combine(testing::Bool(), testing::Bool()), [](const auto& info) {
                           return std::string(std::get<0>(info.param) ? "PerSample" : "Means") +
                                  (std::get<1>(info.param) ? "SigmaScaled" : "SigmaRadians");
                         });

}  // namespace
}  // namespace copo::learner
