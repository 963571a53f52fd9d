#include "common/nn/mlp.h"

#include <cassert>
#include <cmath>
#include <cstring>

namespace copo::nn {

Mlp::Mlp(std::vector<int> sizes) : sizes_(std::move(sizes)) {
  assert(sizes_.size() >= 2);
  int64_t total = 0;
  for (int l = 0; l < num_layers(); ++l) {
    assert(sizes_[l] > 0 && sizes_[l + 1] > 0);
    offsets_.push_back(static_cast<int>(total));
    total += static_cast<int64_t>(sizes_[l + 1]) * sizes_[l] + sizes_[l + 1];
  }
  params_.assign(static_cast<size_t>(total), 0.0f);
}

Eigen::Map<MatrixF> Mlp::W(std::span<float> flat, int l) const {
  assert(static_cast<int>(flat.size()) == num_params());
  return Eigen::Map<MatrixF>(flat.data() + offsets_[l], sizes_[l + 1], sizes_[l]);
}

Eigen::Map<const MatrixF> Mlp::W(std::span<const float> flat, int l) const {
  assert(static_cast<int>(flat.size()) == num_params());
  return Eigen::Map<const MatrixF>(flat.data() + offsets_[l], sizes_[l + 1], sizes_[l]);
}

Eigen::Map<VectorF> Mlp::b(std::span<float> flat, int l) const {
  assert(static_cast<int>(flat.size()) == num_params());
  const int start = offsets_[l] + sizes_[l + 1] * sizes_[l];
  return Eigen::Map<VectorF>(flat.data() + start, sizes_[l + 1]);
}

Eigen::Map<const VectorF> Mlp::b(std::span<const float> flat, int l) const {
  assert(static_cast<int>(flat.size()) == num_params());
  const int start = offsets_[l] + sizes_[l + 1] * sizes_[l];
  return Eigen::Map<const VectorF>(flat.data() + start, sizes_[l + 1]);
}

void Mlp::Init(Rng& rng, float hidden_scale, float output_scale) {
  // docs/spec.md 2.1, RLlib's normc_initializer: each row of W (one output unit's incoming
  // weights) is x / |x| * scale with x ~ N(0, I); drawn in double so the norm is exact
  // to float rounding.
  std::vector<double> row;
  for (int l = 0; l < num_layers(); ++l) {
    const float scale = l + 1 == num_layers() ? output_scale : hidden_scale;
    auto w = W(params(), l);
    row.resize(static_cast<size_t>(w.cols()));
    for (int r = 0; r < w.rows(); ++r) {
      double sq = 0.0;
      for (double& x : row) {
        x = rng.Normal();
        sq += x * x;
      }
      const double k = scale / std::sqrt(sq);
      for (int c = 0; c < w.cols(); ++c) w(r, c) = static_cast<float>(row[c] * k);
    }
    b(params(), l).setZero();
  }
}

const MatrixF& Mlp::Forward(const Eigen::Ref<const MatrixF>& x, Workspace* ws) const {
  assert(x.rows() == in_dim());
  auto& act = ws->activations;
  act.resize(static_cast<size_t>(num_layers()) + 1);
  act[0] = x;
  for (int l = 0; l < num_layers(); ++l) {
    MatrixF& y = act[l + 1];
    // One sgemm per layer for the whole batch (EIGEN_USE_BLAS).
    y.noalias() = W(params(), l) * act[l];
    y.colwise() += b(params(), l);
    if (l + 1 < num_layers()) y.array() = y.array().tanh();
  }
  return act.back();
}

void Mlp::Backward(Workspace* ws, const Eigen::Ref<const MatrixF>& dy, std::span<float> grad,
                   MatrixF* dx) const {
  const auto& act = ws->activations;
  assert(static_cast<int>(act.size()) == num_layers() + 1);
  assert(dy.rows() == out_dim() && dy.cols() == act.back().cols());
  assert(static_cast<int>(grad.size()) == num_params());
  ws->scratch.resize(2);
  MatrixF* delta = &ws->scratch[0];  // dL/dz of the current layer
  MatrixF* prev = &ws->scratch[1];
  *delta = dy;  // the output layer is linear: dL/dz = dL/dy
  for (int l = num_layers() - 1; l >= 0; --l) {
    const MatrixF& a = act[l];
    W(grad, l).noalias() += *delta * a.transpose();
    b(grad, l) += delta->rowwise().sum();
    if (l > 0) {
      prev->noalias() = W(params(), l).transpose() * *delta;
      // a = tanh(z) for hidden layers, so dtanh/dz = 1 - a^2.
      prev->array() *= 1.0f - a.array().square();
      std::swap(delta, prev);
    } else if (dx != nullptr) {
      dx->noalias() = W(params(), 0).transpose() * *delta;
    }
  }
}

MatrixF Mlp::Jvp(Workspace* ws, std::span<const float> v) const {
  const auto& act = ws->activations;
  assert(static_cast<int>(act.size()) == num_layers() + 1);
  assert(static_cast<int>(v.size()) == num_params());
  ws->scratch.resize(2);
  MatrixF& dz = ws->scratch[0];
  MatrixF& da = ws->scratch[1];
  for (int l = 0; l < num_layers(); ++l) {
    // z = W a + b  =>  dz = dW a + W da + db; the input does not depend on theta.
    dz.noalias() = W(v, l) * act[l];
    if (l > 0) dz.noalias() += W(params(), l) * da;
    dz.colwise() += b(v, l);
    if (l + 1 < num_layers()) {
      da = dz;
      da.array() *= 1.0f - act[l + 1].array().square();
    }
  }
  return dz;
}

void Mlp::BackwardSignals(Workspace* ws, const Eigen::Ref<const MatrixF>& dy,
                          std::vector<MatrixF>* deltas) const {
  const auto& act = ws->activations;
  assert(static_cast<int>(act.size()) == num_layers() + 1);
  assert(dy.rows() == out_dim() && dy.cols() == act.back().cols());
  deltas->resize(static_cast<size_t>(num_layers()));
  (*deltas)[num_layers() - 1] = dy;  // the output layer is linear
  for (int l = num_layers() - 1; l > 0; --l) {
    MatrixF& prev = (*deltas)[l - 1];
    prev.noalias() = W(params(), l).transpose() * (*deltas)[l];
    prev.array() *= 1.0f - act[l].array().square();
  }
}

void Mlp::AddGradFromSignals(std::span<const MatrixF> acts, std::span<const MatrixF> deltas,
                             std::span<float> grad) const {
  assert(static_cast<int>(acts.size()) >= num_layers());
  assert(static_cast<int>(deltas.size()) == num_layers());
  for (int l = 0; l < num_layers(); ++l) {
    W(grad, l).noalias() += deltas[l] * acts[l].transpose();
    b(grad, l) += deltas[l].rowwise().sum();
  }
}

VectorF Mlp::GradDotsFromSignals(std::span<const MatrixF> acts, std::span<const MatrixF> deltas,
                                 std::span<const float> v, std::vector<MatrixF>* scratch) const {
  assert(static_cast<int>(acts.size()) >= num_layers());
  assert(static_cast<int>(deltas.size()) == num_layers());
  // v . grad f_j = sum_l delta_l^T (V_l a_l + v_b_l): one product per layer for the batch.
  scratch->resize(1);
  MatrixF& t = (*scratch)[0];
  VectorF dots = VectorF::Zero(acts[0].cols());
  for (int l = 0; l < num_layers(); ++l) {
    t.noalias() = W(v, l) * acts[l];
    t.colwise() += b(v, l);
    dots.noalias() += (t.array() * deltas[l].array()).colwise().sum().matrix().transpose();
  }
  return dots;
}

void Mlp::SizeWorkspace(int n, Workspace* ws) const {
  ws->activations.resize(sizes_.size());
  for (size_t l = 0; l < sizes_.size(); ++l) ws->activations[l].resize(sizes_[l], n);
}

void GatherColumns(const Eigen::Ref<const MatrixF>& x, std::span<const int> idx, MatrixF* out) {
  out->resize(x.rows(), static_cast<Eigen::Index>(idx.size()));
  const size_t bytes = sizeof(float) * static_cast<size_t>(x.rows());
  for (size_t j = 0; j < idx.size(); ++j)
    std::memcpy(out->data() + j * x.rows(), x.data() + idx[j] * x.outerStride(), bytes);
}

double Mlp::FlopsPerSample() const {
  double macs = 0.0;
  for (int l = 0; l < num_layers(); ++l) macs += static_cast<double>(sizes_[l]) * sizes_[l + 1];
  return macs;
}

}  // namespace copo::nn
