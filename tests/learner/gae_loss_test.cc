// GAE by hand, and every loss gradient against finite differences.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/nn/gaussian.h"
#include "common/rng.h"
#include "learner/gae.h"
#include "learner/losses.h"

namespace copo::learner {
namespace {

using nn::MatrixF;

TEST(Gae, HandComputedTerminationTruncationAndBootstrap) {
  // Fragment 0: 3 steps ending in termination. Fragment 1: 2 steps cut (truncated), bootstrap 5.
  const std::vector<float> r = {1, 0, 2, 1, 1};
  const std::vector<float> v = {0.5, 1, 1.5, 2, 3};
  const std::vector<uint8_t> term = {0, 0, 1, 0, 0};
  const std::vector<int> frag = {0, 3, 5};
  const std::vector<float> boot = {100, 5};  // fragment 0's bootstrap must be ignored
  const float g = 0.9f, l = 0.5f;
  const GaeResult out = ComputeGae(r, v, term, frag, boot, g, l);
  // Fragment 0, backwards: d2 = 2 - 1.5 = 0.5; d1 = 0 + 0.9*1.5 - 1 = 0.35;
  // d0 = 1 + 0.9*1 - 0.5 = 1.4.  A2 = 0.5, A1 = 0.35 + 0.45*0.5 = 0.575,
  // A0 = 1.4 + 0.45*0.575 = 1.65875.
  EXPECT_NEAR(out.advantages[2], 0.5, 1e-6);
  EXPECT_NEAR(out.advantages[1], 0.575, 1e-6);
  EXPECT_NEAR(out.advantages[0], 1.65875, 1e-6);
  // Fragment 1: d4 = 1 + 0.9*5 - 3 = 2.5; d3 = 1 + 0.9*3 - 2 = 1.7; A3 = 1.7 + 0.45*2.5 = 2.825.
  EXPECT_NEAR(out.advantages[4], 2.5, 1e-6);
  EXPECT_NEAR(out.advantages[3], 2.825, 1e-6);
  for (int t = 0; t < 5; ++t) EXPECT_NEAR(out.returns[t], out.advantages[t] + v[t], 1e-6);
}

TEST(Gae, GammaOneLambdaOneIsTheUndiscountedReturn) {
  const std::vector<float> r = {1, 2, 3};
  const std::vector<float> v = {7, -2, 4};
  const std::vector<uint8_t> term = {0, 0, 1};
  const std::vector<int> frag = {0, 3};
  const std::vector<float> boot = {0};
  const GaeResult out = ComputeGae(r, v, term, frag, boot, 1.0f, 1.0f);
  EXPECT_NEAR(out.returns[0], 6, 1e-6);
  EXPECT_NEAR(out.returns[1], 5, 1e-6);
  EXPECT_NEAR(out.returns[2], 3, 1e-6);
}

MatrixF RandomMatrix(int rows, int cols, Rng& rng, double scale) {
  MatrixF m(rows, cols);
  for (int i = 0; i < m.size(); ++i) m.data()[i] = static_cast<float>(rng.Normal() * scale);
  return m;
}

TEST(Losses, ClippedSurrogateWithKlMatchesFiniteDifferences) {
  Rng rng(3);
  const int n = 16;
  const MatrixF behaviour = RandomMatrix(4, n, rng, 0.3);
  MatrixF head = behaviour + RandomMatrix(4, n, rng, 0.2);  // some ratios outside the clip
  const MatrixF actions = nn::GaussianSample(behaviour, rng);
  const nn::VectorF blogp = nn::GaussianLogProb(behaviour, actions);
  std::vector<float> logp(blogp.data(), blogp.data() + n), adv(n);
  for (float& a : adv) a = static_cast<float>(rng.Normal());
  const PolicyLoss pl = ClippedSurrogateLoss(head, actions, behaviour, logp, adv, 0.3f, 0.7);
  const double h = 1e-3;
  for (int r = 0; r < 4; ++r)
    for (int j = 0; j < n; ++j) {
      MatrixF up = head, down = head;
      up(r, j) += h;
      down(r, j) -= h;
      const double fd =
          (ClippedSurrogateLoss(up, actions, behaviour, logp, adv, 0.3f, 0.7).loss -
           ClippedSurrogateLoss(down, actions, behaviour, logp, adv, 0.3f, 0.7).loss) /
          (2 * h);
      EXPECT_NEAR(pl.d_head(r, j), fd, 2e-3 + 2e-2 * std::fabs(fd)) << r << "," << j;
    }
  // With the current policy equal to the behaviour one, the ratio is 1 and KL 0.
  const PolicyLoss same = ClippedSurrogateLoss(behaviour, actions, behaviour, logp, adv, 0.3f, 0.7);
  EXPECT_NEAR(same.kl, 0, 1e-6);
  double mean_adv = 0;
  for (float a : adv) mean_adv += a / n;
  EXPECT_NEAR(same.surrogate, mean_adv, 1e-4);
}

TEST(Losses, ClippedValueLossMatchesFiniteDifferences) {
  Rng rng(5);
  const int n = 20;
  MatrixF v = RandomMatrix(1, n, rng, 5);
  std::vector<float> old(n), target(n);
  for (int j = 0; j < n; ++j) {
    old[j] = static_cast<float>(v(0, j) + rng.Normal() * 6);  // some beyond the clip of 4
    target[j] = static_cast<float>(rng.Normal() * 5);
  }
  const ValueLoss vl = ClippedValueLoss(v, old, target, 4.0f);
  const double h = 1e-3;
  for (int j = 0; j < n; ++j) {
    MatrixF up = v, down = v;
    up(0, j) += h;
    down(0, j) -= h;
    const double fd = (ClippedValueLoss(up, old, target, 4.0f).loss -
                       ClippedValueLoss(down, old, target, 4.0f).loss) /
                      (2 * h);
    EXPECT_NEAR(vl.d_v(0, j), fd, 1e-3 + 1e-2 * std::fabs(fd)) << j;
  }
}

// The finite-difference tests above check each gradient against its own loss, so a wrong
// loss (max for min, cos for sin, no pi/2) would pass them; these pin the values by hand.

TEST(Gae, ThreeFragmentsBootstrappedFirstThenOneStepTerminal) {
  // Fragment 0 (2 steps, cut: bootstraps from 4), fragment 1 (1 step, terminated: its
  // bootstrap 50 ignored), fragment 2 (2 steps, terminated). gamma 0.5, lambda 0.8.
  const std::vector<float> r = {1, 2, 3, -1, 1};
  const std::vector<float> v = {2, 1, 10, 0, 2};
  const std::vector<uint8_t> term = {0, 0, 1, 0, 1};
  const std::vector<int> frag = {0, 2, 3, 5};
  const std::vector<float> boot = {4, 50, 60};
  const GaeResult out = ComputeGae(r, v, term, frag, boot, 0.5f, 0.8f);
  // F0: d1 = 2 + 0.5*4 - 1 = 3; d0 = 1 + 0.5*1 - 2 = -0.5; A1 = 3, A0 = -0.5 + 0.4*3 = 0.7.
  EXPECT_NEAR(out.advantages[1], 3.0, 1e-6);
  EXPECT_NEAR(out.advantages[0], 0.7, 1e-6);
  // F1: A2 = 3 - 10 = -7 (nothing after a terminal step, nothing carried from F0).
  EXPECT_NEAR(out.advantages[2], -7.0, 1e-6);
  // F2: d4 = 1 - 2 = -1; d3 = -1 + 0.5*2 - 0 = 0; A3 = 0 + 0.4*(-1) = -0.4.
  EXPECT_NEAR(out.advantages[4], -1.0, 1e-6);
  EXPECT_NEAR(out.advantages[3], -0.4, 1e-6);
  EXPECT_NEAR(out.returns[0], 2.7, 1e-6);
  EXPECT_NEAR(out.returns[2], 3.0, 1e-6);
  EXPECT_NEAR(out.returns[3], -0.4, 1e-6);
}

TEST(Losses, ClippedSurrogateValuesByHand) {
  // Four samples with chosen ratios r (behaviour_logp = logp - log r), eps = 0.2:
  //   r 1.5, A +1: min(1.5, 1.2)   =  1.2 (clip binds)
  //   r 0.5, A -1: min(-0.5, -0.8) = -0.8 (clip binds)
  //   r 1.5, A -1: min(-1.5, -1.2) = -1.5 (unclipped)
  //   r 0.5, A +1: min(0.5, 0.8)   =  0.5 (unclipped)
  // surrogate = (1.2 - 0.8 - 1.5 + 0.5) / 4 = -0.15 (max instead of min: +0.15).
  const int n = 4;
  MatrixF head(4, n);
  head << 0.1, -0.2, 0.3, 0.0,  //
      0.2, 0.1, -0.1, 0.4,      //
      -0.5, -0.3, 0.0, -0.1,    // log stds
      -0.2, -0.4, -0.6, 0.1;
  MatrixF actions(2, n);
  actions << 0.3, -0.1, 0.5, -0.6,  //
      0.0, 0.7, -0.2, 0.2;
  const nn::VectorF logp = nn::GaussianLogProb(head, actions);
  const double ratio[n] = {1.5, 0.5, 1.5, 0.5};
  const std::vector<float> adv = {1, -1, -1, 1};
  std::vector<float> blogp(n);
  for (int j = 0; j < n; ++j) blogp[j] = static_cast<float>(logp[j] - std::log(ratio[j]));
  // Behaviour means 0.1 above the current ones in one dimension, same stds:
  // KL_j = 0.1^2 / (2 sigma_j^2) with sigma_j = exp(log std of that dimension).
  MatrixF behaviour = head;
  behaviour.row(0).array() += 0.1f;
  double kl = 0;
  for (int j = 0; j < n; ++j) kl += 0.01 / (2 * std::exp(2.0 * head(2, j))) / n;
  const PolicyLoss pl = ClippedSurrogateLoss(head, actions, behaviour, blogp, adv, 0.2f, 2.0);
  EXPECT_NEAR(pl.surrogate, -0.15, 1e-5);
  EXPECT_NEAR(pl.kl, kl, 1e-6);
  EXPECT_NEAR(pl.loss, 0.15 + 2.0 * kl, 1e-5);
  // Without the KL term: no gradient where the clip binds, -r A / n dlogp elsewhere.
  const PolicyLoss no_kl = ClippedSurrogateLoss(head, actions, head, blogp, adv, 0.2f, 0.0);
  EXPECT_NEAR(no_kl.loss, 0.15, 1e-5);
  const MatrixF dlogp = nn::GaussianLogProbGrad(head, actions);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(no_kl.d_head(k, 0), 0.0f);
    EXPECT_EQ(no_kl.d_head(k, 1), 0.0f);
    EXPECT_NEAR(no_kl.d_head(k, 2), 1.5 / n * dlogp(k, 2), 1e-5);
    EXPECT_NEAR(no_kl.d_head(k, 3), -0.5 / n * dlogp(k, 3), 1e-5);
  }
}

TEST(Losses, ClippedValueLossValuesByHand) {
  // clip 1: (V 1, old 0, R 2): both branches (1 - 2)^2 = 1; (V 5, old 0, R 0): unclipped 25
  // over clipped (1 - 0)^2 = 1; (V 3, old 0, R 4): clipped (1 - 4)^2 = 9 over 1.
  MatrixF v(1, 3);
  v << 1, 5, 3;
  const std::vector<float> old = {0, 0, 0}, target = {2, 0, 4};
  const ValueLoss vl = ClippedValueLoss(v, old, target, 1.0f);
  EXPECT_NEAR(vl.loss, 35.0 / 3, 1e-5);
  EXPECT_NEAR(vl.d_v(0, 1), 2 * 5.0 / 3, 1e-5);
  EXPECT_EQ(vl.d_v(0, 2), 0.0f);  // the clipped branch is flat where the clip binds
}

TEST(Losses, ClampedSquareValueLossValuesByHand) {
  // clip 4 (RLlib 2.2's min((V - R)^2, c)): (V 1, R 2): 1, gradient 2 (1 - 2) / 3;
  // (V 5, R 0): 25 clamped to 4, no gradient; (V 3, R 1): 4, at the clip, still a gradient.
  MatrixF v(1, 3);
  v << 1, 5, 3;
  const std::vector<float> target = {2, 0, 1};
  const ValueLoss vl = ClampedSquareValueLoss(v, target, 4.0f);
  EXPECT_NEAR(vl.loss, 9.0 / 3, 1e-5);
  EXPECT_NEAR(vl.d_v(0, 0), -2.0 / 3, 1e-5);
  EXPECT_EQ(vl.d_v(0, 1), 0.0f);
  EXPECT_NEAR(vl.d_v(0, 2), 4.0 / 3, 1e-5);
}

TEST(Losses, FarFromItsTargetOnlyTheClippedChangeLossStillLearns) {
  // A fresh critic (V = V_old = 0) against returns of 20: the change-clipped loss pulls V
  // up, RLlib 2.2's clamped square gives no gradient at all (20^2 > 10).
  MatrixF v = MatrixF::Zero(1, 4);
  const std::vector<float> old(4, 0.0f), target(4, 20.0f);
  const ValueLoss change = ClippedValueLoss(v, old, target, 10.0f);
  const ValueLoss clamped = ClampedSquareValueLoss(v, target, 10.0f);
  for (int j = 0; j < 4; ++j) {
    EXPECT_LT(change.d_v(0, j), -1.0f) << j;
    EXPECT_EQ(clamped.d_v(0, j), 0.0f) << j;
  }
  EXPECT_NEAR(clamped.loss, 10.0, 1e-6);
}

TEST(Losses, LcfObjectiveValuesByHand) {
  // mu 0.4, sigma 0.2, noise (0, 1): psi = (0.4, 0.6) pi/2 = (0.2 pi, 0.3 pi).
  // A_Phi = (cos psi A_I + sin psi A_N - m) / s with m 0.5, s 2:
  //   (cos(0.2pi) 1 + sin(0.2pi) 2 - 0.5) / 2 =  0.742294
  //   (cos(0.3pi) (-1) + sin(0.3pi) 1 - 0.5) / 2 = -0.139384
  // per sample: (1 * 0.742294 + 2 * (-0.139384)) / 2 = 0.231763; mean(c) mean(A): 0.452182.
  // (cos and sin swapped: 0.065839 / 0.369220; psi without pi/2: -0.080372 / 0.164702.)
  const std::vector<float> c = {1, 2}, ai = {1, -1}, an = {2, 1};
  const std::vector<double> noise = {0, 1};
  const double p = std::atanh(0.4), q = std::log(0.2);
  EXPECT_NEAR(LcfObjectiveAndGrad(c, ai, an, noise, 0.5, 2, p, q, {true, true}).objective, 0.231763,
              1e-5);
  EXPECT_NEAR(LcfObjectiveAndGrad(c, ai, an, noise, 0.5, 2, p, q, {false, true}).objective,
              0.452182, 1e-5);
  // The scripts' angle (grad.py:67-69), sigma as radians: psi_2 = 0.2 pi + 0.2 = 0.828319,
  //   A_Phi(2) = (cos(0.828319) (-1) + sin(0.828319) 1 - 0.5) / 2 = -0.219660;
  // per sample (0.742294 - 2 x 0.219660) / 2 = 0.151487; mean(c) mean(A): 0.391975.
  // dJ/dsigma per sample: c_2 noise_2 dA_Phi(2)/dpsi / 2 = (sin psi_2 + cos psi_2) / 2
  //   = 0.706456, dJ/dq = sigma x that = 0.141291 (pi/2 times more were sigma scaled).
  const LcfObjective scripts = LcfObjectiveAndGrad(c, ai, an, noise, 0.5, 2, p, q, {true, false});
  EXPECT_NEAR(scripts.objective, 0.151487, 1e-5);
  EXPECT_NEAR(scripts.d_q, 0.141291, 1e-5);
  EXPECT_NEAR(LcfObjectiveAndGrad(c, ai, an, noise, 0.5, 2, p, q, {false, false}).objective,
              0.391975, 1e-5);
}

TEST(Losses, LcfObjectiveMatchesFiniteDifferencesInPAndQ) {
  Rng rng(9);
  const int n = 64;
  std::vector<float> c(n), ai(n), an(n);
  std::vector<double> noise(n);
  for (int j = 0; j < n; ++j) {
    c[j] = static_cast<float>(rng.Normal());
    ai[j] = static_cast<float>(rng.Normal());
    an[j] = static_cast<float>(rng.Normal() + 0.5 * c[j]);
    noise[j] = rng.Normal();
  }
  for (bool per_sample : {true, false})
    for (bool sigma_scaled : {true, false}) {
      const LcfForm form{per_sample, sigma_scaled};
      const double p = 0.2, q = std::log(0.3), m = 0.1, s = 1.3;
      const LcfObjective lo = LcfObjectiveAndGrad(c, ai, an, noise, m, s, p, q, form);
      const double h = 1e-5;
      const double fd_p = (LcfObjectiveAndGrad(c, ai, an, noise, m, s, p + h, q, form).objective -
                           LcfObjectiveAndGrad(c, ai, an, noise, m, s, p - h, q, form).objective) /
                          (2 * h);
      const double fd_q = (LcfObjectiveAndGrad(c, ai, an, noise, m, s, p, q + h, form).objective -
                           LcfObjectiveAndGrad(c, ai, an, noise, m, s, p, q - h, form).objective) /
                          (2 * h);
      EXPECT_NEAR(lo.d_p, fd_p, 1e-6 + 1e-4 * std::fabs(fd_p)) << per_sample << sigma_scaled;
      EXPECT_NEAR(lo.d_q, fd_q, 1e-6 + 1e-4 * std::fabs(fd_q)) << per_sample << sigma_scaled;
      EXPECT_NE(lo.d_p, 0.0);
      EXPECT_NE(lo.d_q, 0.0);
    }
}

TEST(Losses, LcfEstimatorsDifferByTheCovarianceOfCAndTheAdvantageSlope) {
  // docs/spec.md 2.3: the paper's dJ/dmu is mean(c d), the reference's mean(c) mean(d), with
  // d_j = dA_Phi(j)/dpsi_j pi/2; their difference is cov(c, d). When c and the neighbours'
  // gain A_N - A_I go together the paper's estimator pushes the LCF up, the reference's not.
  Rng rng(4);
  const int n = 256;
  std::vector<float> c(n), ai(n), an(n);
  std::vector<double> noise(n);
  for (int j = 0; j < n; ++j) {
    c[j] = static_cast<float>(rng.Normal());
    ai[j] = static_cast<float>(rng.Normal() - 0.3 * c[j]);
    an[j] = static_cast<float>(rng.Normal() + 0.8 * c[j]);
    noise[j] = rng.Normal();
  }
  const double p = std::atanh(0.3), q = std::log(0.1), m = 0.2, s = 1.5;
  const double mu = std::tanh(p), sigma = std::exp(q);
  double c_mean = 0, d_mean = 0, cd_mean = 0;
  for (int j = 0; j < n; ++j) {
    const double psi = (mu + sigma * noise[j]) * M_PI / 2;
    const double d = (-std::sin(psi) * ai[j] + std::cos(psi) * an[j]) / s * (M_PI / 2);
    c_mean += c[j] / n;
    d_mean += d / n;
    cd_mean += c[j] * d / n;
  }
  const double cov = cd_mean - c_mean * d_mean;
  const LcfObjective per_sample = LcfObjectiveAndGrad(c, ai, an, noise, m, s, p, q, {true, true});
  const LcfObjective means = LcfObjectiveAndGrad(c, ai, an, noise, m, s, p, q, {false, true});
  const double paper = per_sample.d_p, reference = means.d_p;
  EXPECT_NEAR(paper - reference, cov * (1 - mu * mu), 1e-6);
  EXPECT_NEAR(reference, c_mean * d_mean * (1 - mu * mu), 1e-6);
  // The two parts it reports (progress.csv lcf_grad_means, lcf_grad_covariance), the same
  // whichever estimator runs.
  for (const LcfObjective& lo : {per_sample, means}) {
    EXPECT_NEAR(lo.d_mu_means, c_mean * d_mean, 1e-9);
    EXPECT_NEAR(lo.d_mu_covariance, cov, 1e-9);
  }
  EXPECT_NEAR((per_sample.d_mu_means + per_sample.d_mu_covariance) * (1 - mu * mu), paper, 1e-6);
  EXPECT_GT(paper, 0.3);                 // the covariance pushes mu up ...
  EXPECT_LT(std::fabs(reference), 0.1);  // ... the product of means hardly moves it
}

}  // namespace
}  // namespace copo::learner
