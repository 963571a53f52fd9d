#include "learner/losses.h"

#include <algorithm>
#include <cmath>

#include "common/nn/gaussian.h"

namespace copo::learner {

PolicyLoss ClippedSurrogateLoss(const nn::MatrixF& head, const nn::MatrixF& actions,
                                const nn::MatrixF& behaviour_head,
                                std::span<const float> behaviour_logp,
                                std::span<const float> advantages, float eps, double kl_coeff) {
  const int n = static_cast<int>(head.cols());
  PolicyLoss out;
  const nn::VectorF logp = nn::GaussianLogProb(head, actions);
  const nn::VectorF kl = nn::GaussianKl(behaviour_head, head);
  out.d_head = nn::GaussianLogProbGrad(head, actions);
  const nn::MatrixF d_kl = nn::GaussianKlGrad(behaviour_head, head);
  double surrogate = 0;
  for (int j = 0; j < n; ++j) {
    const double ratio = std::exp(static_cast<double>(logp[j]) - behaviour_logp[j]);
    const double a = advantages[j];
    const double unclipped = ratio * a;
    const double clipped = std::clamp(ratio, 1.0 - eps, 1.0 + eps) * a;
    surrogate += std::min(unclipped, clipped);
    // Only the unclipped branch depends on the policy: d(r A)/d logp = r A.
    const double d_logp = unclipped <= clipped ? -unclipped / n : 0.0;
    out.d_head.col(j) = static_cast<float>(d_logp) * out.d_head.col(j) +
                        static_cast<float>(kl_coeff / n) * d_kl.col(j);
  }
  out.surrogate = surrogate / n;
  out.kl = kl.mean();
  out.loss = -out.surrogate + kl_coeff * out.kl;
  return out;
}

ValueLoss ClippedValueLoss(const nn::MatrixF& v, std::span<const float> v_old,
                           std::span<const float> targets, float clip) {
  const int n = static_cast<int>(v.cols());
  ValueLoss out;
  out.d_v.resize(1, n);
  double loss = 0;
  for (int j = 0; j < n; ++j) {
    const double now = v(0, j), old = v_old[j], target = targets[j];
    const double clipped =
        old + std::clamp(now - old, -static_cast<double>(clip), static_cast<double>(clip));
    const double l1 = (now - target) * (now - target);
    const double l2 = (clipped - target) * (clipped - target);
    loss += std::max(l1, l2);
    // The clipped branch is flat where the clip binds.
    const bool inside = std::fabs(now - old) < clip;
    const double g = l1 >= l2 ? 2 * (now - target) : (inside ? 2 * (clipped - target) : 0.0);
    out.d_v(0, j) = static_cast<float>(g / n);
  }
  out.loss = loss / n;
  return out;
}

ValueLoss ClampedSquareValueLoss(const nn::MatrixF& v, std::span<const float> targets, float clip) {
  const int n = static_cast<int>(v.cols());
  ValueLoss out;
  out.d_v.resize(1, n);
  double loss = 0;
  for (int j = 0; j < n; ++j) {
    const double err = v(0, j) - targets[j];
    const double sq = err * err;
    loss += std::min(sq, static_cast<double>(clip));
    // tf.clip_by_value passes the gradient only inside [0, clip].
    out.d_v(0, j) = sq <= clip ? static_cast<float>(2 * err / n) : 0.0f;
  }
  out.loss = loss / n;
  return out;
}

LcfObjective LcfObjectiveAndGrad(std::span<const float> c, std::span<const float> adv_i,
                                 std::span<const float> adv_n, std::span<const double> noise,
                                 double m, double s, double p, double q, LcfForm form) {
  const int n = static_cast<int>(c.size());
  const bool per_sample = form.per_sample;
  const double mu = std::tanh(p), sigma = std::exp(q);
  // dpsi / dsigma = noise x this (grad.py:67-69 draws the angle with the std as radians).
  const double sigma_scale = form.sigma_scaled ? M_PI / 2 : 1.0;
  LcfObjective out;
  double c_mean = 0, a_mean = 0, d_mu = 0, d_sigma = 0, d_mean = 0, cd_mean = 0;
  for (int j = 0; j < n; ++j) c_mean += c[j] / n;
  for (int j = 0; j < n; ++j) {
    // The scaled form keeps its original arithmetic, so that older trials resume bit-exactly.
    const double psi =
        form.sigma_scaled ? (mu + sigma * noise[j]) * M_PI / 2 : mu * M_PI / 2 + sigma * noise[j];
    const double a_phi = (std::cos(psi) * adv_i[j] + std::sin(psi) * adv_n[j] - m) / s;
    const double d_psi = (-std::sin(psi) * adv_i[j] + std::cos(psi) * adv_n[j]) / s;
    const double weight = per_sample ? c[j] : c_mean;
    if (per_sample) out.objective += c[j] * a_phi / n;
    a_mean += a_phi / n;
    d_mu += weight * d_psi * (M_PI / 2) / n;
    d_sigma += weight * d_psi * sigma_scale * noise[j] / n;
    const double d = d_psi * (M_PI / 2);  // d_j = dA_Phi(j) / dmu
    d_mean += d / n;
    cd_mean += c[j] * d / n;
  }
  if (!per_sample) out.objective = c_mean * a_mean;
  out.d_mu_means = c_mean * d_mean;
  out.d_mu_covariance = cd_mean - c_mean * d_mean;
  out.d_p = d_mu * (1 - mu * mu);
  out.d_q = d_sigma * sigma;
  return out;
}

}  // namespace copo::learner
