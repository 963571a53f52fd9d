// The per-sample coefficients of CoPO's LCF meta-gradient (docs/spec.md 2.3, paper Eq. 9-11).
// For an LCF minibatch B:
//   g_B = sum_{j in B} w_j grad_theta log pi_new(a_j | s_j),  the gradient of the clipped
//         surrogate objective on the standardised global advantage at the updated policy,
//         with w_j = ratio_j A_G(j) / |B| on the surrogate's unclipped branch and 0 where it
//         is clipped;
//   c_i = g_B . grad_theta log pi_old(a_i | s_i)  for every i in B.
// Neither policy changes during the LCF epochs, so each sample's backprop signals are
// computed once for the whole batch; a minibatch then costs one product per layer for g_B
// (its clipped samples left out) and one for the c_i, not a backward pass and a
// Jacobian-vector product per minibatch.
#pragma once

#include <span>
#include <vector>

#include "common/nn/mlp.h"
#include "learner/thread_pair.h"

namespace copo::learner {

class MetaGradient {
 public:
  // updated / before: the policy after and before this iteration's PPO epochs; inputs
  // (policy input x n) and actions (act_dim x n) of the batch; behaviour_logp and a_global
  // per sample. The networks and spans must outlive this object.
  MetaGradient(const nn::Mlp& updated, const nn::Mlp& before, const nn::MatrixF& inputs,
               const Eigen::Ref<const nn::MatrixF>& actions, std::span<const float> behaviour_logp,
               std::span<const float> a_global, float clip_epsilon, int minibatch_size,
               ThreadPair& pair);

  // c_i for the minibatch idx (|idx| = minibatch_size), in idx's order. idx is handled as
  // two halves, g = g_0 + g_1 in that order, so that the result is the same on one thread
  // or two.
  void Coefficients(std::span<const int> idx, nn::VectorF* c);

  // w_j of every sample (0: clipped).
  std::span<const float> weights() const { return weight_; }
  // Floating-point operations of the products so far, the set-up included.
  double flops() const;

 private:
  struct Signals {
    nn::Workspace ws;                 // the forward pass over the batch
    std::vector<nn::MatrixF> deltas;  // per layer, d f_j / d z for every sample
  };
  struct Half {
    std::span<const int> idx;
    std::vector<int> unclipped;  // the samples of idx with w_j != 0
    std::vector<nn::MatrixF> acts, deltas, scratch;
    std::vector<float> g;
    nn::VectorF c;
    double macs = 0;
  };
  void Take(const Signals& from, std::span<const int> idx, Half* to) const;

  const nn::Mlp& updated_;
  const nn::Mlp& before_;
  ThreadPair& pair_;
  std::vector<float> weight_;
  Signals net_[2];  // 0: updated (f_j = w_j log pi_new), 1: before (f_j = log pi_old)
  Half halves_[2];
  std::vector<float> g_;
  double setup_macs_ = 0;
};

}  // namespace copo::learner
