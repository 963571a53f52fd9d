#include "learner/gae.h"

namespace copo::learner {

GaeResult ComputeGae(std::span<const float> rewards, std::span<const float> values,
                     std::span<const uint8_t> terminated, std::span<const int> fragment_begin,
                     std::span<const float> bootstrap_values, float gamma, float lambda) {
  const size_t n = rewards.size();
  GaeResult out;
  out.advantages.assign(n, 0.0f);
  out.returns.assign(n, 0.0f);
  for (size_t f = 0; f + 1 < fragment_begin.size(); ++f) {
    const int begin = fragment_begin[f], end = fragment_begin[f + 1];
    // Past a terminal step nothing is added; a cut or truncation bootstraps.
    double next_value = terminated[end - 1] ? 0.0 : bootstrap_values[f];
    double next_advantage = 0.0;
    for (int t = end - 1; t >= begin; --t) {
      const double delta = rewards[t] + gamma * next_value - values[t];
      const double a = delta + gamma * lambda * next_advantage;
      out.advantages[t] = static_cast<float>(a);
      out.returns[t] = static_cast<float>(a + values[t]);
      next_value = values[t];
      next_advantage = a;
    }
  }
  return out;
}

}  // namespace copo::learner
