#include "common/nn/gaussian.h"

#include <cassert>
#include <cmath>

namespace copo::nn {
namespace {

constexpr float kHalfLog2Pi = 0.91893853320467274178f;  // 0.5 log(2 pi)

int HalfRows(const Eigen::Ref<const MatrixF>& head) {
  assert(head.rows() % 2 == 0);
  return static_cast<int>(head.rows() / 2);
}

}  // namespace

VectorF GaussianLogProb(const Eigen::Ref<const MatrixF>& head, const Eigen::Ref<const MatrixF>& a) {
  const int d = HalfRows(head);
  assert(a.rows() == d && a.cols() == head.cols());
  const auto mean = head.topRows(d).array();
  const auto log_std = head.bottomRows(d).array();
  // log N(a; mu, s^2) = -0.5 ((a - mu) / s)^2 - log s - 0.5 log(2 pi), per dimension.
  const MatrixF per_dim =
      -0.5f * ((a.array() - mean) * (-log_std).exp()).square() - log_std - kHalfLog2Pi;
  return per_dim.colwise().sum().transpose();
}

MatrixF GaussianLogProbGrad(const Eigen::Ref<const MatrixF>& head,
                            const Eigen::Ref<const MatrixF>& a) {
  const int d = HalfRows(head);
  assert(a.rows() == d && a.cols() == head.cols());
  const auto mean = head.topRows(d).array();
  const MatrixF inv_std = (-head.bottomRows(d).array()).exp();
  const MatrixF z = (a.array() - mean) * inv_std.array();
  MatrixF g(head.rows(), head.cols());
  // d/dmu = (a - mu) / s^2; d/dlog s = z^2 - 1.
  g.topRows(d) = z.array() * inv_std.array();
  g.bottomRows(d) = z.array().square() - 1.0f;
  return g;
}

VectorF GaussianEntropy(const Eigen::Ref<const MatrixF>& head) {
  const int d = HalfRows(head);
  // 0.5 log(2 pi e) = 0.5 log(2 pi) + 0.5 per dimension.
  return (head.bottomRows(d).array() + (kHalfLog2Pi + 0.5f)).colwise().sum().transpose();
}

VectorF GaussianKl(const Eigen::Ref<const MatrixF>& old_head,
                   const Eigen::Ref<const MatrixF>& new_head) {
  const int d = HalfRows(new_head);
  assert(old_head.rows() == new_head.rows() && old_head.cols() == new_head.cols());
  const auto mu0 = old_head.topRows(d).array(), mu1 = new_head.topRows(d).array();
  const auto ls0 = old_head.bottomRows(d).array(), ls1 = new_head.bottomRows(d).array();
  // KL(N0 || N1) = log s1 - log s0 + (s0^2 + (mu0 - mu1)^2) / (2 s1^2) - 1/2, per dim.
  const MatrixF per_dim =
      ls1 - ls0 + ((2.0f * ls0).exp() + (mu0 - mu1).square()) * (-2.0f * ls1).exp() * 0.5f - 0.5f;
  return per_dim.colwise().sum().transpose();
}

MatrixF GaussianKlGrad(const Eigen::Ref<const MatrixF>& old_head,
                       const Eigen::Ref<const MatrixF>& new_head) {
  const int d = HalfRows(new_head);
  assert(old_head.rows() == new_head.rows() && old_head.cols() == new_head.cols());
  const auto mu0 = old_head.topRows(d).array(), mu1 = new_head.topRows(d).array();
  const auto ls0 = old_head.bottomRows(d).array(), ls1 = new_head.bottomRows(d).array();
  const MatrixF inv_var1 = (-2.0f * ls1).exp();
  MatrixF g(new_head.rows(), new_head.cols());
  // d/dmu1 = (mu1 - mu0) / s1^2; d/dlog s1 = 1 - (s0^2 + (mu0 - mu1)^2) / s1^2.
  g.topRows(d) = (mu1 - mu0) * inv_var1.array();
  g.bottomRows(d) = 1.0f - ((2.0f * ls0).exp() + (mu0 - mu1).square()) * inv_var1.array();
  return g;
}

MatrixF GaussianSample(const Eigen::Ref<const MatrixF>& head, Rng& rng) {
  const int d = HalfRows(head);
  MatrixF a(d, head.cols());
  // Sample-major draw order, so sample j's noise does not depend on the batch size.
  for (Eigen::Index j = 0; j < head.cols(); ++j) {
    for (int i = 0; i < d; ++i) {
      a(i, j) = head(i, j) + std::exp(head(d + i, j)) * static_cast<float>(rng.Normal());
    }
  }
  return a;
}

}  // namespace copo::nn
