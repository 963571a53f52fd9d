#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "common/nn/adam.h"
#include "common/nn/blas_bench.h"
#include "common/nn/gaussian.h"
#include "common/nn/mlp.h"
#include "common/nn/serialize.h"
#include "common/rng.h"

namespace copo::nn {
namespace {

MatrixF RandomMatrix(int rows, int cols, Rng& rng, double stddev = 1.0) {
  MatrixF m(rows, cols);
  for (int j = 0; j < cols; ++j) {
    for (int i = 0; i < rows; ++i) m(i, j) = static_cast<float>(rng.Normal(0.0, stddev));
  }
  return m;
}

// A net whose every parameter (biases too) is O(1), so finite differences see every path.
Mlp RandomNet(std::vector<int> sizes, uint64_t seed) {
  Mlp net(std::move(sizes));
  Rng rng(seed);
  for (float& p : net.params()) p = static_cast<float>(rng.Normal(0.0, 0.5));
  return net;
}

// L = sum(c .* y), accumulated in double so only the network's float rounding remains.
double Loss(const MatrixF& y, const MatrixF& c) {
  return (y.cast<double>().array() * c.cast<double>().array()).sum();
}

// Central differences have error O(eps^2) plus float rounding of L over eps.
void ExpectClose(double analytic, double numeric, const std::string& what) {
  const double tol = 1e-2 * std::max(std::abs(analytic), std::abs(numeric)) + 2e-3;
  EXPECT_NEAR(analytic, numeric, tol) << what;
}

constexpr float kEps = 1e-3f;

TEST(Mlp, LayoutAndFlops) {
  Mlp net({91, 256, 256, 4});
  EXPECT_EQ(net.num_layers(), 3);
  EXPECT_EQ(net.num_params(), 256 * 91 + 256 + 256 * 256 + 256 + 4 * 256 + 4);
  EXPECT_EQ(net.FlopsPerSample(), 91.0 * 256 + 256.0 * 256 + 256.0 * 4);
  // W of layer 1 starts right after layer 0's bias, and b after its W.
  auto p = net.params();
  EXPECT_EQ(net.W(p, 1).data(), p.data() + 256 * 91 + 256);
  EXPECT_EQ(net.b(p, 1).data(), p.data() + 256 * 91 + 256 + 256 * 256);
  EXPECT_EQ(net.W(p, 2).rows(), 4);
  EXPECT_EQ(net.W(p, 2).cols(), 256);
}

TEST(Mlp, BackwardMatchesFiniteDifferencesForParams) {
  Mlp net = RandomNet({5, 7, 6, 3}, 11);
  Rng rng(12);
  const MatrixF x = RandomMatrix(5, 4, rng);
  const MatrixF c = RandomMatrix(3, 4, rng);
  Workspace ws;
  net.Forward(x, &ws);
  std::vector<float> grad(net.num_params(), 0.0f);
  net.Backward(&ws, c, grad);  // dL/dy = c
  for (int i = 0; i < net.num_params(); ++i) {
    const float saved = net.params()[i];
    net.params()[i] = saved + kEps;
    const double up = Loss(net.Forward(x, &ws), c);
    net.params()[i] = saved - kEps;
    const double down = Loss(net.Forward(x, &ws), c);
    net.params()[i] = saved;
    ExpectClose(grad[i], (up - down) / (2.0 * kEps), "param " + std::to_string(i));
  }
}

TEST(Mlp, BackwardMatchesFiniteDifferencesForInputs) {
  Mlp net = RandomNet({5, 7, 6, 3}, 21);
  Rng rng(22);
  MatrixF x = RandomMatrix(5, 4, rng);
  const MatrixF c = RandomMatrix(3, 4, rng);
  Workspace ws;
  net.Forward(x, &ws);
  std::vector<float> grad(net.num_params(), 0.0f);
  MatrixF dx;
  net.Backward(&ws, c, grad, &dx);
  ASSERT_EQ(dx.rows(), 5);
  ASSERT_EQ(dx.cols(), 4);
  for (int j = 0; j < x.cols(); ++j) {
    for (int i = 0; i < x.rows(); ++i) {
      const float saved = x(i, j);
      x(i, j) = saved + kEps;
      const double up = Loss(net.Forward(x, &ws), c);
      x(i, j) = saved - kEps;
      const double down = Loss(net.Forward(x, &ws), c);
      x(i, j) = saved;
      ExpectClose(dx(i, j), (up - down) / (2.0 * kEps),
                  "x(" + std::to_string(i) + "," + std::to_string(j) + ")");
    }
  }
}

TEST(Mlp, BackwardAddsIntoGrad) {
  Mlp net = RandomNet({5, 7, 3}, 31);
  Rng rng(32);
  const MatrixF x = RandomMatrix(5, 6, rng);
  const MatrixF c = RandomMatrix(3, 6, rng);
  Workspace ws;
  net.Forward(x, &ws);
  std::vector<float> once(net.num_params(), 0.0f), twice(net.num_params(), 0.0f);
  net.Backward(&ws, c, once);
  net.Backward(&ws, c, twice);
  net.Backward(&ws, c, twice);
  for (int i = 0; i < net.num_params(); ++i) EXPECT_FLOAT_EQ(twice[i], 2.0f * once[i]) << i;
}

TEST(Mlp, JvpMatchesFiniteDifferencesOfForward) {
  Mlp net = RandomNet({5, 7, 6, 3}, 41);
  Rng rng(42);
  const MatrixF x = RandomMatrix(5, 4, rng);
  std::vector<float> v(net.num_params());
  for (float& e : v) e = static_cast<float>(rng.Normal());
  Workspace ws;
  net.Forward(x, &ws);
  const MatrixF jvp = net.Jvp(&ws, v);
  ASSERT_EQ(jvp.rows(), 3);
  ASSERT_EQ(jvp.cols(), 4);

  const std::vector<float> theta(net.params().begin(), net.params().end());
  auto forward_at = [&](float t) {
    for (int i = 0; i < net.num_params(); ++i) net.params()[i] = theta[i] + t * v[i];
    return MatrixF(net.Forward(x, &ws));
  };
  const MatrixF up = forward_at(kEps), down = forward_at(-kEps);
  for (int j = 0; j < 4; ++j) {
    for (int i = 0; i < 3; ++i) {
      const double fd = (static_cast<double>(up(i, j)) - down(i, j)) / (2.0 * kEps);
      ExpectClose(jvp(i, j), fd, "y(" + std::to_string(i) + "," + std::to_string(j) + ")");
    }
  }
}

// The per-sample signals of BackwardSignals rebuild what Backward sums (one path checked
// by finite differences above, the other by its equality with it).
TEST(Mlp, SignalsGiveBackwardsGradient) {
  Mlp net = RandomNet({5, 7, 6, 3}, 51);
  Rng rng(52);
  const MatrixF x = RandomMatrix(5, 9, rng);
  const MatrixF dy = RandomMatrix(3, 9, rng);
  Workspace ws;
  net.Forward(x, &ws);
  std::vector<float> want(net.num_params(), 0.0f), got(net.num_params(), 0.0f);
  net.Backward(&ws, dy, want);
  std::vector<MatrixF> deltas;
  net.BackwardSignals(&ws, dy, &deltas);
  ASSERT_EQ(deltas.size(), 3u);
  EXPECT_EQ(deltas[0].rows(), 7);
  EXPECT_EQ(deltas[2].rows(), 3);
  net.AddGradFromSignals(std::span<const MatrixF>(ws.activations).first(3), deltas, got);
  for (int i = 0; i < net.num_params(); ++i)
    EXPECT_NEAR(got[i], want[i], 1e-5 * (1 + std::fabs(want[i]))) << i;
}

// GradDotsFromSignals: for each sample its own gradient dotted with v, here checked against
// one Backward per sample, also on a subset of the columns (the LCF minibatches).
TEST(Mlp, GradDotsAreEachSamplesGradientAlongV) {
  Mlp net = RandomNet({4, 8, 5, 2}, 61);
  Rng rng(62);
  const MatrixF x = RandomMatrix(4, 7, rng);
  const MatrixF dy = RandomMatrix(2, 7, rng);
  std::vector<float> v(net.num_params());
  for (float& e : v) e = static_cast<float>(rng.Normal());
  Workspace ws;
  net.Forward(x, &ws);
  std::vector<MatrixF> deltas, scratch;
  net.BackwardSignals(&ws, dy, &deltas);
  const VectorF dots = net.GradDotsFromSignals(std::span<const MatrixF>(ws.activations).first(3),
                                               deltas, v, &scratch);
  ASSERT_EQ(dots.size(), 7);
  std::vector<double> want(7);
  for (int j = 0; j < 7; ++j) {
    Workspace one;
    net.Forward(x.col(j), &one);
    std::vector<float> grad(net.num_params(), 0.0f);
    net.Backward(&one, dy.col(j), grad);
    for (int i = 0; i < net.num_params(); ++i) want[j] += double(grad[i]) * v[i];
    EXPECT_NEAR(dots[j], want[j], 1e-4 * (1 + std::fabs(want[j]))) << j;
  }
  // Columns 5, 1, 2 alone give their own values.
  std::vector<MatrixF> acts(3), sub(3);
  const int cols[3] = {5, 1, 2};
  for (int l = 0; l < 3; ++l) {
    acts[l].resize(ws.activations[l].rows(), 3);
    sub[l].resize(deltas[l].rows(), 3);
    for (int k = 0; k < 3; ++k) {
      acts[l].col(k) = ws.activations[l].col(cols[k]);
      sub[l].col(k) = deltas[l].col(cols[k]);
    }
  }
  const VectorF some = net.GradDotsFromSignals(acts, sub, v, &scratch);
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(some[k], dots[cols[k]], 1e-5 * (1 + std::fabs(dots[cols[k]])));
}

TEST(Mlp, InitNormalisesEachUnitsWeights) {
  Mlp net({9, 16, 12, 4});
  Rng rng(7);
  for (float& p : net.params()) p = 3.0f;  // Init must overwrite biases too
  net.Init(rng);
  const auto p = std::as_const(net).params();
  for (int l = 0; l < net.num_layers(); ++l) {
    const double scale = l + 1 == net.num_layers() ? 0.01 : 1.0;
    const auto w = net.W(p, l);
    for (int r = 0; r < w.rows(); ++r) {
      EXPECT_NEAR(w.row(r).cast<double>().norm(), scale, 1e-6 * scale)
          << "layer " << l << " unit " << r;
    }
    EXPECT_EQ(net.b(p, l).cwiseAbs().maxCoeff(), 0.0f) << "layer " << l;
  }
  // A layer's weights are not all equal (normalised noise, not a constant).
  EXPECT_GT(net.W(p, 0).maxCoeff() - net.W(p, 0).minCoeff(), 0.1f);
}

TEST(Mlp, InitScalesAreParameters) {
  Mlp net({6, 8, 2});
  Rng rng(8);
  net.Init(rng, 2.0f, 0.5f);
  const auto p = std::as_const(net).params();
  EXPECT_NEAR(net.W(p, 0).row(3).norm(), 2.0f, 1e-5f);
  EXPECT_NEAR(net.W(p, 1).row(1).norm(), 0.5f, 1e-6f);
}

TEST(Mlp, InitIsDeterministicPerSeed) {
  Mlp a({9, 16, 4}), b({9, 16, 4}), c({9, 16, 4});
  Rng ra(5), rb(5), rc(6);
  a.Init(ra);
  b.Init(rb);
  c.Init(rc);
  EXPECT_EQ(std::memcmp(a.params().data(), b.params().data(), a.num_params() * sizeof(float)), 0);
  EXPECT_NE(std::memcmp(a.params().data(), c.params().data(), a.num_params() * sizeof(float)), 0);
}

TEST(Mlp, BatchForwardEqualsPerSampleForward) {
  Mlp net({13, 32, 32, 4});
  Rng rng(3);
  net.Init(rng, 1.0f, 1.0f);
  const MatrixF x = RandomMatrix(13, 37, rng);
  Workspace ws;
  const MatrixF batch = net.Forward(x, &ws);
  ASSERT_EQ(batch.rows(), 4);
  ASSERT_EQ(batch.cols(), 37);
  Workspace single;
  for (int j = 0; j < x.cols(); ++j) {
    const MatrixF y = net.Forward(x.col(j), &single);
    // gemm and gemv may sum in different orders: equal to float rounding.
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(y(i, 0), batch(i, j), 1e-5f) << i << "," << j;
  }
}

TEST(Mlp, ForwardIsDeterministic) {
  Mlp a({91, 256, 256, 4}), b({91, 256, 256, 4});
  Rng ra(99), rb(99);
  a.Init(ra);
  b.Init(rb);
  Rng rx(100);
  const MatrixF x = RandomMatrix(91, 512, rx);
  Workspace wa, wb;
  const MatrixF ya = a.Forward(x, &wa);
  const MatrixF yb = b.Forward(x, &wb);
  const MatrixF ya2 = a.Forward(x, &wa);
  EXPECT_EQ(std::memcmp(ya.data(), yb.data(), ya.size() * sizeof(float)), 0);
  EXPECT_EQ(std::memcmp(ya.data(), ya2.data(), ya.size() * sizeof(float)), 0);
}

// Head for d = 2 with n samples of random means and log-stds in a moderate range.
MatrixF RandomHead(int n, Rng& rng) { return RandomMatrix(4, n, rng, 0.5); }

void CheckGradient(const std::function<VectorF(const MatrixF&)>& f, const MatrixF& at,
                   const MatrixF& grad, const std::string& name) {
  // Each sample's value depends only on its own column, so perturb one entry and
  // read the change in that column's value.
  MatrixF h = at;
  for (int j = 0; j < h.cols(); ++j) {
    for (int i = 0; i < h.rows(); ++i) {
      const float saved = h(i, j);
      h(i, j) = saved + kEps;
      const double up = f(h)(j);
      h(i, j) = saved - kEps;
      const double down = f(h)(j);
      h(i, j) = saved;
      ExpectClose(grad(i, j), (up - down) / (2.0 * kEps),
                  name + " (" + std::to_string(i) + "," + std::to_string(j) + ")");
    }
  }
}

TEST(Gaussian, LogProbMatchesHandValue) {
  MatrixF head(4, 1);
  head << 0.5f, -1.0f, 0.0f, std::log(2.0f);  // mean (0.5, -1), std (1, 2)
  MatrixF a(2, 1);
  a << 1.0f, 0.0f;
  const double half_log_2pi = 0.5 * std::log(2.0 * M_PI);
  const double expected =
      (-0.5 * 0.25 - 0.0 - half_log_2pi) + (-0.5 * 0.25 - std::log(2.0) - half_log_2pi);
  const VectorF lp = GaussianLogProb(head, a);
  ASSERT_EQ(lp.size(), 1);
  EXPECT_NEAR(lp(0), expected, 1e-5);
}

TEST(Gaussian, LogProbGradMatchesFiniteDifferences) {
  Rng rng(51);
  const MatrixF head = RandomHead(5, rng);
  const MatrixF a = RandomMatrix(2, 5, rng);
  CheckGradient([&](const MatrixF& h) { return GaussianLogProb(h, a); }, head,
                GaussianLogProbGrad(head, a), "dlogp");
}

TEST(Gaussian, EntropyClosedForm) {
  MatrixF head(4, 2);
  head << 0.0f, 5.0f, 1.0f, -3.0f, 0.3f, 0.0f, -0.2f, 1.0f;
  const VectorF h = GaussianEntropy(head);
  const double per_dim = 0.5 * std::log(2.0 * M_PI * M_E);
  EXPECT_NEAR(h(0), 0.3 - 0.2 + 2.0 * per_dim, 1e-5);
  EXPECT_NEAR(h(1), 0.0 + 1.0 + 2.0 * per_dim, 1e-5);
}

TEST(Gaussian, KlOfItselfIsZero) {
  Rng rng(61);
  const MatrixF head = RandomHead(8, rng);
  const VectorF kl = GaussianKl(head, head);
  for (int j = 0; j < kl.size(); ++j) EXPECT_NEAR(kl(j), 0.0f, 1e-6f) << j;
  const MatrixF g = GaussianKlGrad(head, head);
  EXPECT_LT(g.cwiseAbs().maxCoeff(), 1e-6f);
}

TEST(Gaussian, KlMatchesOneDimensionalClosedForm) {
  // KL(N(0, 1) || N(1, 2^2)) = log 2 + (1 + 1) / 8 - 1/2, in both dimensions of d = 2,
  // the second with the roles of the distributions swapped:
  // KL(N(1, 4) || N(0, 1)) = -log 2 + (4 + 1) / 2 - 1/2.
  MatrixF old_head(4, 1), new_head(4, 1);
  old_head << 0.0f, 1.0f, 0.0f, std::log(2.0f);
  new_head << 1.0f, 0.0f, std::log(2.0f), 0.0f;
  const double expected = (std::log(2.0) + 0.25 - 0.5) + (-std::log(2.0) + 2.5 - 0.5);
  EXPECT_NEAR(GaussianKl(old_head, new_head)(0), expected, 1e-5);
}

TEST(Gaussian, KlGradMatchesFiniteDifferences) {
  Rng rng(71);
  const MatrixF old_head = RandomHead(5, rng);
  const MatrixF new_head = RandomHead(5, rng);
  CheckGradient([&](const MatrixF& h) { return GaussianKl(old_head, h); }, new_head,
                GaussianKlGrad(old_head, new_head), "dkl");
}

TEST(Gaussian, SampleHasTheHeadsMoments) {
  const int n = 40000;
  MatrixF head(4, n);
  head.row(0).setConstant(0.7f);
  head.row(1).setConstant(-2.0f);
  head.row(2).setConstant(std::log(0.5f));
  head.row(3).setConstant(std::log(3.0f));
  Rng rng(81);
  const MatrixF a = GaussianSample(head, rng);
  ASSERT_EQ(a.rows(), 2);
  ASSERT_EQ(a.cols(), n);
  const Eigen::VectorXd mean = a.cast<double>().rowwise().mean();
  const Eigen::VectorXd sd =
      ((a.cast<double>().colwise() - mean).array().square().rowwise().mean()).sqrt();
  EXPECT_NEAR(mean(0), 0.7, 0.02);
  EXPECT_NEAR(mean(1), -2.0, 0.1);
  EXPECT_NEAR(sd(0), 0.5, 0.02);
  EXPECT_NEAR(sd(1), 3.0, 0.1);
  Rng again(81);
  EXPECT_TRUE(GaussianSample(head, again) == a);
}

TEST(Adam, TwoStepsMatchHandComputedBiasCorrectedUpdates) {
  AdamConfig config;
  config.lr = 0.1f;
  Adam adam(3, config);
  std::vector<float> p = {1.0f, -1.0f, 2.0f};
  const std::vector<double> g1 = {0.5, -2.0, 0.0}, g2 = {1.0, 0.5, -0.25};
  const double b1 = 0.9, b2 = 0.999, eps = 1e-8, lr = 0.1;

  std::vector<float> gf(g1.begin(), g1.end());
  adam.Step(p, gf);
  EXPECT_EQ(adam.steps(), 1);
  // t = 1: m_hat = g, v_hat = g^2, so each parameter moves by lr * g / (|g| + eps).
  std::vector<double> expected = {1.0, -1.0, 2.0};
  for (int i = 0; i < 3; ++i) {
    expected[i] -= lr * g1[i] / (std::abs(g1[i]) + eps);
    EXPECT_NEAR(p[i], expected[i], 1e-6) << "step 1, " << i;
  }

  gf.assign(g2.begin(), g2.end());
  adam.Step(p, gf);
  for (int i = 0; i < 3; ++i) {
    const double m = b1 * (1 - b1) * g1[i] + (1 - b1) * g2[i];
    const double v = b2 * (1 - b2) * g1[i] * g1[i] + (1 - b2) * g2[i] * g2[i];
    const double m_hat = m / (1 - b1 * b1), v_hat = v / (1 - b2 * b2);
    expected[i] -= lr * m_hat / (std::sqrt(v_hat) + eps);
    EXPECT_NEAR(p[i], expected[i], 1e-5) << "step 2, " << i;
  }
}

TEST(Adam, MinimisesAQuadratic) {
  // f(x) = 0.5 sum_i a_i (x_i - t_i)^2 with very different curvatures.
  const std::vector<float> a = {0.01f, 1.0f, 100.0f, 5.0f}, t = {3.0f, -2.0f, 0.5f, 0.0f};
  std::vector<float> x(4, 0.0f), g(4);
  AdamConfig config;
  config.lr = 0.05f;
  Adam adam(4, config);
  for (int step = 0; step < 3000; ++step) {
    for (int i = 0; i < 4; ++i) g[i] = a[i] * (x[i] - t[i]);
    adam.Step(x, g);
  }
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(x[i], t[i], 0.05f) << i;
}

TEST(Serialize, RoundTripIsBitExact) {
  Mlp net({9, 16, 12, 4});
  Rng rng(4);
  net.Init(rng);
  net.params()[17] = -0.0f;
  net.params()[18] = 1e-40f;  // a denormal survives too
  proto::MlpParams msg;
  ToProto(net, &msg);
  EXPECT_EQ(msg.format_version(), kMlpFormatVersion);
  std::string wire;
  ASSERT_TRUE(msg.SerializeToString(&wire));
  proto::MlpParams parsed;
  ASSERT_TRUE(parsed.ParseFromString(wire));

  Mlp empty;
  ASSERT_TRUE(FromProto(parsed, &empty).ok());
  EXPECT_EQ(empty.sizes(), net.sizes());
  Mlp sized({9, 16, 12, 4});
  const Status s = FromProto(parsed, &sized);
  ASSERT_TRUE(s.ok()) << s.message();
  for (const Mlp* m : {&empty, &sized}) {
    ASSERT_EQ(m->num_params(), net.num_params());
    EXPECT_EQ(
        std::memcmp(m->params().data(), net.params().data(), net.num_params() * sizeof(float)), 0);
  }
}

TEST(Serialize, WrongVersionIsRejected) {
  Mlp net({3, 4, 2});
  proto::MlpParams msg;
  ToProto(net, &msg);
  msg.set_format_version(2);
  Mlp target({3, 4, 2});
  const Status s = FromProto(msg, &target);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("format_version 2"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("expected 1"), std::string::npos) << s.message();
  msg.clear_format_version();
  EXPECT_NE(FromProto(msg, &target).message().find("missing"), std::string::npos);
}

TEST(Serialize, WrongShapeIsRejectedAndTargetUnchanged) {
  Mlp net({3, 4, 2});
  proto::MlpParams msg;
  ToProto(net, &msg);
  Mlp target({3, 5, 2});
  target.params()[0] = 42.0f;
  const Status s = FromProto(msg, &target);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("sizes {3,4,2}, expected {3,5,2}"), std::string::npos) << s.message();
  EXPECT_EQ(target.params()[0], 42.0f);

  proto::MlpParams one;
  one.set_format_version(kMlpFormatVersion);
  one.add_sizes(3);
  Mlp empty;
  EXPECT_FALSE(FromProto(one, &empty).ok());
  EXPECT_TRUE(empty.sizes().empty());
}

TEST(Serialize, WrongValueCountIsRejected) {
  Mlp net({3, 4, 2});
  proto::MlpParams msg;
  ToProto(net, &msg);
  msg.add_values(1.0f);
  Mlp target({3, 4, 2});
  const Status s = FromProto(msg, &target);
  ASSERT_FALSE(s.ok());
  const std::string want = std::to_string(net.num_params() + 1) + " values, expected " +
                           std::to_string(net.num_params());
  EXPECT_NE(s.message().find(want), std::string::npos) << s.message();
  Mlp empty;
  EXPECT_FALSE(FromProto(msg, &empty).ok());
  EXPECT_TRUE(empty.sizes().empty());
}

TEST(Blas, EigenProductsGoThroughBlas) {
#ifndef EIGEN_USE_BLAS
  FAIL() << "copo_common must export EIGEN_USE_BLAS";
#endif
  EXPECT_FALSE(BlasCoreName().empty());
  const int before = BlasThreads();
  const double gflops = MeasureSgemmGflops(64, 64, 64, 1, 0.01);
  EXPECT_TRUE(std::isfinite(gflops));
  EXPECT_GT(gflops, 0.1);
  EXPECT_EQ(BlasThreads(), before);
}

// The note of `copo bench learner`: read against the kernel OpenBLAS reports and the CPU's
// flags in /proc/cpuinfo (not the compiler's cpuid), both ways.
TEST(Blas, PinnedBelowAvx512ReadsTheVariableKernelAndCpu) {
  std::ifstream info("/proc/cpuinfo");
  std::string line, flags;
  while (std::getline(info, line))
    if (line.rfind("flags", 0) == 0) {
      flags = line + " ";
      break;
    }
  bool avx512 = !flags.empty();
  for (const char* f : {"avx512f", "avx512bw", "avx512dq", "avx512vl"})
    avx512 = avx512 && flags.find(std::string(" ") + f + " ") != std::string::npos;
  const std::string core = BlasCoreName();
  const bool pinned = std::getenv("OPENBLAS_CORETYPE") != nullptr;
  EXPECT_EQ(PinnedBelowAvx512(), pinned && avx512 && (core == "Haswell" || core == "Zen"))
      << "core " << core << ", OPENBLAS_CORETYPE " << (pinned ? "set" : "unset");
}

}  // namespace
}  // namespace copo::nn
