// The LCF meta-gradient's coefficients (docs/spec.md 2.3) against a direct computation with
// one backward pass per sample.
#include "learner/meta_gradient.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "common/nn/gaussian.h"
#include "common/rng.h"

namespace copo::learner {
namespace {

using nn::MatrixF;
using nn::VectorF;

nn::Mlp RandomPolicy(uint64_t seed) {
  nn::Mlp net({5, 8, 6, 4});
  Rng rng(seed);
  for (float& p : net.params()) p = static_cast<float>(rng.Normal(0.0, 0.4));
  return net;
}

MatrixF Random(int rows, int cols, Rng& rng) {
  MatrixF m(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) m(i, j) = static_cast<float>(rng.Normal());
  return m;
}

// grad_theta log pi(a_j | s_j) of one sample, by a backward pass of its own.
std::vector<double> LogProbGradient(const nn::Mlp& net, const MatrixF& x, const MatrixF& a, int j) {
  nn::Workspace ws;
  const MatrixF head = net.Forward(x.col(j), &ws);
  std::vector<float> grad(net.num_params(), 0.0f);
  net.Backward(&ws, nn::GaussianLogProbGrad(head, a.col(j)), grad);
  return std::vector<double>(grad.begin(), grad.end());
}

struct Case {
  nn::Mlp updated = RandomPolicy(1), before = RandomPolicy(2);
  MatrixF x, a;
  std::vector<float> behaviour_logp, a_global;
  static constexpr float kEps = 0.2f;
  static constexpr int kN = 24, kMb = 8;

  Case() {
    Rng rng(3);
    x = Random(5, kN, rng);
    a = Random(2, kN, rng);
    nn::Workspace ws;
    const VectorF logp = nn::GaussianLogProb(updated.Forward(x, &ws), a);
    // Ratios from about 0.5 to 2, and advantages of both signs: every branch of the clip.
    for (int j = 0; j < kN; ++j) {
      behaviour_logp.push_back(logp[j] - static_cast<float>(rng.Uniform(-0.7, 0.7)));
      a_global.push_back(static_cast<float>(rng.Normal()));
    }
  }
};

TEST(MetaGradient, CoefficientsEqualPerSampleGradientProducts) {
  Case k;
  ThreadPair one(false);
  MetaGradient meta(k.updated, k.before, k.x, k.a, k.behaviour_logp, k.a_global, Case::kEps,
                    Case::kMb, one);
  const std::vector<int> idx = {17, 3, 9, 0, 22, 5, 12, 8};
  VectorF c;
  meta.Coefficients(idx, &c);
  ASSERT_EQ(c.size(), Case::kMb);

  // g = sum_j w_j grad log pi_new(a_j | s_j), w_j on the unclipped branch only.
  nn::Workspace ws;
  const VectorF logp_new = nn::GaussianLogProb(k.updated.Forward(k.x, &ws), k.a);
  std::vector<double> g(k.updated.num_params(), 0.0);
  int clipped = 0;
  for (int j : idx) {
    const double ratio = std::exp(double(logp_new[j]) - k.behaviour_logp[j]);
    const double adv = k.a_global[j];
    const double lo =
        std::min(ratio * adv, std::clamp(ratio, 1.0 - Case::kEps, 1.0 + Case::kEps) * adv);
    const bool on_unclipped = lo == ratio * adv;
    clipped += on_unclipped ? 0 : 1;
    EXPECT_NEAR(meta.weights()[j], on_unclipped ? ratio * adv / Case::kMb : 0.0, 1e-6) << j;
    if (!on_unclipped) continue;
    const std::vector<double> grad = LogProbGradient(k.updated, k.x, k.a, j);
    for (size_t i = 0; i < g.size(); ++i) g[i] += ratio * adv / Case::kMb * grad[i];
  }
  // The case exercises both branches.
  EXPECT_GT(clipped, 0);
  EXPECT_LT(clipped, Case::kMb);
  for (int t = 0; t < Case::kMb; ++t) {
    const std::vector<double> grad = LogProbGradient(k.before, k.x, k.a, idx[t]);
    double want = 0;
    for (size_t i = 0; i < g.size(); ++i) want += g[i] * grad[i];
    EXPECT_NEAR(c[t], want, 1e-4 * (1 + std::fabs(want))) << "sample " << idx[t];
  }
}

TEST(MetaGradient, SameBitsOnOneThreadOrTwo) {
  Case k;
  ThreadPair one(false), two(true);
  MetaGradient a(k.updated, k.before, k.x, k.a, k.behaviour_logp, k.a_global, Case::kEps, Case::kMb,
                 one);
  MetaGradient b(k.updated, k.before, k.x, k.a, k.behaviour_logp, k.a_global, Case::kEps, Case::kMb,
                 two);
  for (const std::vector<int>& idx :
       {std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7}, std::vector<int>{23, 11, 4, 19, 7, 2, 15, 10}}) {
    VectorF ca, cb;
    a.Coefficients(idx, &ca);
    b.Coefficients(idx, &cb);
    EXPECT_EQ(std::memcmp(ca.data(), cb.data(), sizeof(float) * ca.size()), 0);
  }
  EXPECT_GT(a.flops(), 0);
  EXPECT_EQ(a.flops(), b.flops());
}

}  // namespace
}  // namespace copo::learner
