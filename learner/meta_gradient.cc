#include "learner/meta_gradient.h"

#include <algorithm>
#include <cmath>

#include "common/nn/gaussian.h"

namespace copo::learner {

using nn::MatrixF;

MetaGradient::MetaGradient(const nn::Mlp& updated, const nn::Mlp& before, const MatrixF& inputs,
                           const Eigen::Ref<const MatrixF>& actions,
                           std::span<const float> behaviour_logp, std::span<const float> a_global,
                           float clip_epsilon, int minibatch_size, ThreadPair& pair)
    : updated_(updated), before_(before), pair_(pair), weight_(inputs.cols()) {
  const int n = static_cast<int>(inputs.cols());
  // The batch-sized matrices are allocated here, on the calling thread: allocated by the
  // helper thread they would come from its own malloc arena, which returns them to the
  // system when freed, so that every update would fault them in again.
  const std::vector<int>& sizes = updated_.sizes();
  for (Signals& sig : net_) {
    updated_.SizeWorkspace(n, &sig.ws);
    sig.deltas.resize(sizes.size() - 1);
    for (size_t l = 0; l + 1 < sizes.size(); ++l) sig.deltas[l].resize(sizes[l + 1], n);
  }
  pair_.Run([&](int h) {
    Signals& sig = net_[h];
    const nn::Mlp& p = h == 0 ? updated_ : before_;
    const MatrixF& head = p.Forward(inputs, &sig.ws);
    MatrixF d_head = nn::GaussianLogProbGrad(head, actions);
    if (h == 0) {
      const nn::VectorF logp = nn::GaussianLogProb(head, actions);
      for (int j = 0; j < n; ++j) {
        const float ratio = std::exp(logp[j] - behaviour_logp[j]);
        const float a = a_global[j];
        // d/d logp of the surrogate objective min(r A, clip(r) A): the unclipped branch only.
        const float unclipped = ratio * a;
        const float clipped = std::clamp(ratio, 1 - clip_epsilon, 1 + clip_epsilon) * a;
        weight_[j] = (unclipped <= clipped ? unclipped : 0.0f) / minibatch_size;
        d_head.col(j) *= weight_[j];
      }
    }
    p.BackwardSignals(&sig.ws, d_head, &sig.deltas);
  });
  // Both forward passes, and both signals back through every layer but the first.
  const double f = updated_.FlopsPerSample();
  setup_macs_ = 2.0 * n * (2 * f - double(updated_.in_dim()) * updated_.sizes()[1]);
  for (Half& w : halves_) {
    w.acts.resize(updated_.num_layers());
    w.deltas.resize(updated_.num_layers());
  }
}

void MetaGradient::Take(const Signals& from, std::span<const int> idx, Half* to) const {
  for (int l = 0; l < updated_.num_layers(); ++l) {
    nn::GatherColumns(from.ws.activations[l], idx, &to->acts[l]);
    nn::GatherColumns(from.deltas[l], idx, &to->deltas[l]);
  }
}

void MetaGradient::Coefficients(std::span<const int> idx, nn::VectorF* c) {
  const size_t mb = idx.size();
  halves_[0].idx = idx.subspan(0, mb / 2);
  halves_[1].idx = idx.subspan(mb / 2);
  const double f = updated_.FlopsPerSample();
  // g: the surrogate objective's gradient at the updated policy.
  pair_.Run([&](int h) {
    Half& w = halves_[h];
    w.unclipped.clear();
    for (int j : w.idx)
      if (weight_[j] != 0.0f) w.unclipped.push_back(j);
    Take(net_[0], w.unclipped, &w);
    w.g.assign(updated_.num_params(), 0.0f);
    updated_.AddGradFromSignals(w.acts, w.deltas, w.g);
    w.macs += f * static_cast<double>(w.unclipped.size());
  });
  g_ = halves_[0].g;
  for (size_t k = 0; k < g_.size(); ++k) g_[k] += halves_[1].g[k];
  // c_i: the directional derivative of log pi_old(a_i | s_i) along g.
  pair_.Run([&](int h) {
    Half& w = halves_[h];
    Take(net_[1], w.idx, &w);
    w.c = before_.GradDotsFromSignals(w.acts, w.deltas, g_, &w.scratch);
    w.macs += f * static_cast<double>(w.idx.size());
  });
  c->resize(static_cast<Eigen::Index>(mb));
  *c << halves_[0].c, halves_[1].c;
}

double MetaGradient::flops() const { return 2 * (setup_macs_ + halves_[0].macs + halves_[1].macs); }

}  // namespace copo::learner
