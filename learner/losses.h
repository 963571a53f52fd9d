// The losses of the PPO core and the LCF objective, with their gradients, as plain
// functions over one minibatch so that each has a finite-difference test.
#pragma once

#include <span>

#include "common/nn/mlp.h"

namespace copo::learner {

struct PolicyLoss {
  double loss = 0;       // -mean(min(r A, clip(r, 1-eps, 1+eps) A)) + beta mean(KL)
  double surrogate = 0;  // mean of the clipped surrogate (objective)
  double kl = 0;         // mean KL(behaviour || current)
  nn::MatrixF d_head;    // d loss / d head, (2 act_dim x n)
};
// docs/spec.md 2.2: head = current policy output; behaviour_head / behaviour_logp from the batch.
PolicyLoss ClippedSurrogateLoss(const nn::MatrixF& head, const nn::MatrixF& actions,
                                const nn::MatrixF& behaviour_head,
                                std::span<const float> behaviour_logp,
                                std::span<const float> advantages, float clip_epsilon,
                                double kl_coeff);

struct ValueLoss {
  double loss = 0;  // mean(max((V - R)^2, (V_old + clip(V - V_old, -c, c) - R)^2))
  nn::MatrixF d_v;  // d loss / d V, (1 x n)
};
// docs/spec.md 2.2 value clipping.
ValueLoss ClippedValueLoss(const nn::MatrixF& v, std::span<const float> v_old,
                           std::span<const float> targets, float clip);
// RLlib's stock PPO value loss since ray 1.11 (algorithm.value_loss_clip CLAMPED_SQUARE):
// mean(min((V - R)^2, clip)); a sample whose squared error exceeds the clip gives no gradient.
ValueLoss ClampedSquareValueLoss(const nn::MatrixF& v, std::span<const float> targets, float clip);

struct LcfObjective {
  double objective = 0;     // J_LCF
  double d_p = 0, d_q = 0;  // dJ / dp, dJ / dq with mu = tanh(p), sigma = exp(q)
  // dJ / dmu of either estimator in two parts, whichever one is used: mean(c) mean(d)
  // (the reference's whole gradient) and cov(c, d) (what the paper's adds), with
  // d_j = dA_Phi(j) / dmu. They say which of the two moves the LCF.
  double d_mu_means = 0, d_mu_covariance = 0;
};
// Which of the LCF update's forms (docs/spec.md 2.3; algorithm.lcf_per_sample and
// algorithm.lcf_sigma_scaled).
struct LcfForm {
  bool per_sample = false;    // J = mean_i c_i A_Phi(i); false: mean(c) * mean(A_Phi)
  bool sigma_scaled = false;  // psi = (mu + sigma eps) pi/2; false: mu pi/2 + sigma eps
};
// docs/spec.md 2.3: J = mean_i c_i A_Phi(i), A_Phi(i) = (cos psi_i A_I + sin psi_i A_N - m) / s,
// psi_i = mu pi/2 + sigma noise_i (pi/2 when form.sigma_scaled); form.per_sample false:
// mean(c) * mean(A_Phi) (the reference code's estimator).
LcfObjective LcfObjectiveAndGrad(std::span<const float> c, std::span<const float> adv_i,
                                 std::span<const float> adv_n, std::span<const double> noise,
                                 double m, double s, double p, double q, LcfForm form);

}  // namespace copo::learner
