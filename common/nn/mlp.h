// Batched multilayer perceptrons on Eigen: tanh hidden layers, a linear output layer
// (docs/spec.md 2.1). Activations are column-major (features x batch), so a flat agent-major
// array [n x dim] is used as a (dim x n) matrix without copying.
//
// Parameters live in one flat vector, layer by layer: W (out x in, column-major), then b.
// Forward keeps what Backward and Jvp need in a Workspace owned by the caller, so one
// network can serve several threads with one workspace each.
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "common/rng.h"

namespace copo::nn {

using MatrixF = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic>;  // column-major
using VectorF = Eigen::Matrix<float, Eigen::Dynamic, 1>;
using ConstMapF = Eigen::Map<const MatrixF>;
using MapF = Eigen::Map<MatrixF>;

// What Forward leaves for Backward and Jvp: each layer's output (after tanh for hidden
// layers). REQUIRES: used with the network and input batch of the last Forward.
struct Workspace {
  std::vector<MatrixF> activations;  // activations[0] = input, ..., back() = output
  std::vector<MatrixF> scratch;      // Backward / Jvp temporaries
};

// Columns idx of x into out (x.rows() x idx.size()).
void GatherColumns(const Eigen::Ref<const MatrixF>& x, std::span<const int> idx, MatrixF* out);

class Mlp {
 public:
  Mlp() = default;
  // sizes = {in, hidden..., out}; at least {in, out}.
  explicit Mlp(std::vector<int> sizes);

  const std::vector<int>& sizes() const { return sizes_; }
  int in_dim() const { return sizes_.front(); }
  int out_dim() const { return sizes_.back(); }
  int num_layers() const { return static_cast<int>(sizes_.size()) - 1; }
  int num_params() const { return static_cast<int>(params_.size()); }

  std::span<float> params() { return params_; }
  std::span<const float> params() const { return params_; }
  // Views of layer l's weight (out x in) and bias inside a flat vector shaped like params().
  Eigen::Map<MatrixF> W(std::span<float> flat, int l) const;
  Eigen::Map<const MatrixF> W(std::span<const float> flat, int l) const;
  Eigen::Map<VectorF> b(std::span<float> flat, int l) const;
  Eigen::Map<const VectorF> b(std::span<const float> flat, int l) const;

  // docs/spec.md 2.1: normalised-column init (each output unit's weight vector drawn from N(0,1)
  // and scaled to norm `hidden_scale`, or `output_scale` for the last layer); zero biases.
  void Init(Rng& rng, float hidden_scale = 1.0f, float output_scale = 0.01f);

  // y = f(x) for a batch x (in x n). Returns the output (out x n) held in ws.
  const MatrixF& Forward(const Eigen::Ref<const MatrixF>& x, Workspace* ws) const;
  // Given dL/dy (out x n) for the last Forward, adds dL/dparams into `grad` (shaped like
  // params()) and, when dx is not null, writes dL/dx (in x n).
  void Backward(Workspace* ws, const Eigen::Ref<const MatrixF>& dy, std::span<float> grad,
                MatrixF* dx = nullptr) const;
  // Forward-mode derivative of the last Forward's output along the parameter direction v
  // (shaped like params()): d y / d theta . v, (out x n). Needed by the LCF meta-gradient.
  MatrixF Jvp(Workspace* ws, std::span<const float> v) const;

  // Per-sample gradients without forming them (the LCF meta-gradient's products). For a
  // per-sample scalar f_j with d f_j / d y_j = dy.col(j), a sample's gradient is, layer by
  // layer, dW_l = delta_l a_l^T and db_l = delta_l with delta_l = d f_j / d z_{l+1}.
  // BackwardSignals writes every layer's delta_l for the last Forward (deltas[l]: out_l x n).
  void BackwardSignals(Workspace* ws, const Eigen::Ref<const MatrixF>& dy,
                       std::vector<MatrixF>* deltas) const;
  // Given the layer inputs acts[l] (in_l x n; activations[0..L-1] of a Forward, or some of
  // their columns) and the matching deltas, adds sum_j grad f_j into `grad`.
  void AddGradFromSignals(std::span<const MatrixF> acts, std::span<const MatrixF> deltas,
                          std::span<float> grad) const;
  // v . grad f_j for every sample j (a vector of n), from the same acts and deltas.
  VectorF GradDotsFromSignals(std::span<const MatrixF> acts, std::span<const MatrixF> deltas,
                              std::span<const float> v, std::vector<MatrixF>* scratch) const;

  // Sizes ws's activations for a Forward of n samples, so that the matrices are allocated
  // by the calling thread (a helper thread's malloc arena gives big blocks back).
  void SizeWorkspace(int n, Workspace* ws) const;

  // Multiply-add count of one forward pass per sample (for GFLOP/s figures).
  double FlopsPerSample() const;

 private:
  std::vector<int> sizes_;
  std::vector<int> offsets_;  // start of each layer's W in params_
  std::vector<float> params_;
};

}  // namespace copo::nn
