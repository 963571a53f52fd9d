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
  for (size_t i = 0; i < params.size(); ++i) {
    const float g = grad[i];
    m_[i] = b1 * m_[i] + (1.0f - b1) * g;
    v_[i] = b2 * v_[i] + (1.0f - b2) * g * g;
    const float m_hat = m_[i] * c1;
    const float v_hat = v_[i] * c2;
    params[i] -= config_.lr * m_hat / (std::sqrt(v_hat) + config_.eps);
  }
}

}  // namespace copo::nn
