#include "common/nn/adam.h"

#include <cassert>
#include <cmath>

namespace copo::nn {

Adam::Adam(int num_params, AdamConfig config)
    : config_(config),
      m_(static_cast<size_t>(num_params), 0.0f),
      v_(static_cast<size_t>(num_params), 0.0f) {}

void Adam::Step(std::span<float> params, std::span<const float> grad) {
  assert(params.size() == m_.size() && grad.size() == m_.size());
  ++t_;
  const float b1 = config_.beta1, b2 = config_.beta2;
  // Kingma and Ba (2015), Algorithm 1; the bias corrections in double because
  // beta2^t is close to 1 for many steps.
  const auto t = static_cast<double>(t_);
  const auto c1 = static_cast<float>(1.0 / (1.0 - std::pow(static_cast<double>(b1), t)));
  const auto c2 = static_cast<float>(1.0 / (1.0 - std::pow(static_cast<double>(b2), t)));
  // Plain pointers the compiler may assume apart, so that the loop vectorises.
  float* __restrict p = params.data();
  const float* __restrict gr = grad.data();
  float* __restrict m = m_.data();
  float* __restrict v = v_.data();
  const float lr = config_.lr, eps = config_.eps;
  for (size_t i = 0; i < params.size(); ++i) {
    const float g = gr[i];
    m[i] = b1 * m[i] + (1.0f - b1) * g;
    v[i] = b2 * v[i] + (1.0f - b2) * g * g;
    const float m_hat = m[i] * c1;
    const float v_hat = v[i] * c2;
    p[i] -= lr * m_hat / (std::sqrt(v_hat) + eps);
  }
}

}  // namespace copo::nn
