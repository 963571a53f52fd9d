// PPO learns: several point-mass agents must reach their goals; the mean return must rise
// past a threshold within a fixed number of iterations, for IPO and for CoPO.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "common/nn/gaussian.h"
#include "learner/algorithm.h"
#include "learner/gae.h"

namespace copo::learner {
namespace {

// 4 agents on a plane, each with its own goal; obs = (goal - position) / 10 and the
// agent's (phi + 1) / 2 is added by the algorithm where it uses one. Action: a step of
// up to 0.5 m per axis. Reward: the distance gained towards the goal this step.
struct PointMassTask {
  static constexpr int kAgents = 4, kSteps = 20, kObs = 2;
  Rng rng;
  explicit PointMassTask(uint64_t seed) : rng(seed) {}

  // Runs `episodes` episodes with the algorithm's policy; returns the batch (one fragment
  // per agent and episode) and the mean return per agent.
  TrainBatch Collect(const Algorithm& algo, int episodes, double* mean_return) {
    TrainBatch b;
    b.obs_dim = kObs;
    b.fragment_begin.push_back(0);
    double total = 0;
    for (int e = 0; e < episodes; ++e) {
      double pos[kAgents][2], goal[kAgents][2];
      std::vector<float> lcf(kAgents);
      for (int i = 0; i < kAgents; ++i) {
        for (int k = 0; k < 2; ++k) {
          pos[i][k] = rng.Uniform(-5, 5);
          goal[i][k] = rng.Uniform(-5, 5);
        }
        lcf[i] = static_cast<float>(algo.DrawLcf(rng));
      }
      // Step-major records of this episode, regrouped agent-major below.
      std::vector<float> obs_t(kSteps * kAgents * kObs), act_t(kSteps * kAgents * 2),
          logp_t(kSteps * kAgents), dist_t(kSteps * kAgents * 4), r_t(kSteps * kAgents),
          rn_t(kSteps * kAgents), rg_t(kSteps * kAgents);
      for (int t = 0; t < kSteps; ++t) {
        float* obs = &obs_t[t * kAgents * kObs];
        for (int i = 0; i < kAgents; ++i)
          for (int k = 0; k < 2; ++k)
            obs[i * kObs + k] = static_cast<float>((goal[i][k] - pos[i][k]) / 10);
        nn::MatrixF heads;
        algo.PolicyHeads(std::span<const float>(obs, kAgents * kObs), lcf, kAgents, &heads);
        const nn::MatrixF act = nn::GaussianSample(heads, rng);
        const nn::VectorF logp = nn::GaussianLogProb(heads, act);
        double mean_r = 0;
        for (int i = 0; i < kAgents; ++i) {
          const int row = t * kAgents + i;
          const double before = std::hypot(goal[i][0] - pos[i][0], goal[i][1] - pos[i][1]);
          for (int k = 0; k < 2; ++k) pos[i][k] += 0.5 * std::clamp<double>(act(k, i), -1, 1);
          const double after = std::hypot(goal[i][0] - pos[i][0], goal[i][1] - pos[i][1]);
          r_t[row] = static_cast<float>(before - after);
          mean_r += r_t[row] / kAgents;
          for (int k = 0; k < 2; ++k) act_t[2 * row + k] = act(k, i);
          for (int k = 0; k < 4; ++k) dist_t[4 * row + k] = heads(k, i);
          logp_t[row] = logp[i];
        }
        for (int i = 0; i < kAgents; ++i) {
          const int row = t * kAgents + i;
          total += r_t[row];
          rn_t[row] = static_cast<float>((mean_r * kAgents - r_t[row]) / (kAgents - 1));
          rg_t[row] = static_cast<float>(mean_r);
        }
      }
      for (int i = 0; i < kAgents; ++i) {
        for (int t = 0; t < kSteps; ++t) {
          const int row = t * kAgents + i;
          b.obs.insert(b.obs.end(), &obs_t[row * kObs], &obs_t[row * kObs] + kObs);
          b.actions.insert(b.actions.end(), &act_t[2 * row], &act_t[2 * row] + 2);
          b.behaviour_dist.insert(b.behaviour_dist.end(), &dist_t[4 * row], &dist_t[4 * row] + 4);
          b.behaviour_logp.push_back(logp_t[row]);
          b.reward.push_back(r_t[row]);
          b.reward_neighbour.push_back(rn_t[row]);
          b.reward_global.push_back(rg_t[row]);
          b.terminated.push_back(0);
          b.truncated.push_back(t == kSteps - 1);  // the episode's time limit, its horizon
          b.lcf.push_back(lcf[i]);
        }
        b.fragment_begin.push_back(b.size());
        for (int k = 0; k < 2; ++k)
          b.bootstrap_obs.push_back(static_cast<float>((goal[i][k] - pos[i][k]) / 10));
      }
    }
    *mean_return = total / (episodes * kAgents);
    return b;
  }
};

// What a training run left: returns, the stats of its first and last update, the critics'
// error on the last batch against an untrained copy of the same algorithm.
struct TrainingRun {
  double first = 0, last = 0;
  UpdateStats first_stats, last_stats;
  double lcf_mu = 0, lcf_sigma = 0;
  double critic_mse[3] = {0, 0, 0}, fresh_mse[3] = {0, 0, 0};
};

// Mean squared error of critic k on `b` against its lambda = 1 returns of the rewards it
// learns (bootstrapped with the trained critic's values, so the targets are the same for
// both networks).
void CriticErrors(const Algorithm& trained, const Algorithm& fresh, const TrainBatch& b, int k,
                  double* mse_trained, double* mse_fresh) {
  const int n = b.size(), f = b.num_fragments(), lcf_in = trained.traits().lcf_in_obs ? 1 : 0;
  const int d = trained.obs_dim();
  nn::MatrixF in(d + lcf_in, n), boot(d + lcf_in, f);
  for (int t = 0; t < n; ++t) {
    for (int j = 0; j < d; ++j) in(j, t) = b.obs[t * d + j];
    if (lcf_in) in(d, t) = (b.lcf[t] + 1) / 2;
  }
  for (int i = 0; i < f; ++i) {
    for (int j = 0; j < d; ++j) boot(j, i) = b.bootstrap_obs[i * d + j];
    if (lcf_in) boot(d, i) = (b.lcf[b.fragment_begin[i + 1] - 1] + 1) / 2;
  }
  nn::Workspace ws;
  const nn::MatrixF v = trained.critic(k)->Forward(in, &ws);
  const std::vector<float> values(v.data(), v.data() + n);
  const nn::MatrixF vb = trained.critic(k)->Forward(boot, &ws);
  const std::vector<float> vboot(vb.data(), vb.data() + f);
  const std::vector<float>* r[3] = {&b.reward, &b.reward_neighbour, &b.reward_global};
  const float gamma = k == 2 ? trained.config().gamma_global() : trained.config().gamma();
  const GaeResult g = ComputeGae(*r[k], values, b.terminated, b.fragment_begin, vboot, gamma, 1);
  const nn::MatrixF v0 = fresh.critic(k)->Forward(in, &ws);
  *mse_trained = *mse_fresh = 0;
  for (int t = 0; t < n; ++t) {
    *mse_trained += (values[t] - g.returns[t]) * (values[t] - g.returns[t]) / n;
    *mse_fresh += (v0(0, t) - g.returns[t]) * (v0(0, t) - g.returns[t]) / n;
  }
}

TrainingRun TrainAndReport(const std::string& name, int iterations) {
  proto::AlgorithmConfig c;
  c.set_name(name);
  c.set_seed(2);
  c.set_hidden_units(64);
  c.set_minibatch_size(256);
  c.set_lcf_minibatch_size(256);
  auto created = Algorithm::Create(c, PointMassTask::kObs);
  EXPECT_TRUE(created.ok()) << created.status().message();
  Algorithm& algo = *created.value();
  const auto fresh = std::move(Algorithm::Create(c, PointMassTask::kObs).value());
  PointMassTask task(9);
  TrainingRun run;
  double ret = 0;
  TrainBatch batch;
  for (int it = 0; it < iterations; ++it) {
    batch = task.Collect(algo, 24, &ret);
    if (it == 0) run.first = ret;
    auto stats = algo.Update(batch);
    EXPECT_TRUE(stats.ok()) << stats.status().message();
    if (stats.ok()) (it == 0 ? run.first_stats : run.last_stats) = *stats;
    run.last = ret;
  }
  for (int k = 0; k < 3; ++k)
    if (algo.critic(k)) CriticErrors(algo, *fresh, batch, k, &run.critic_mse[k], &run.fresh_mse[k]);
  run.lcf_mu = algo.lcf().mu();
  run.lcf_sigma = algo.lcf().sigma();
  std::printf(
      "%s: mean return %.2f at the first iteration, %.2f at the last; value loss "
      "(I, N, G) %.3g %.3g %.3g -> %.3g %.3g %.3g; critic MSE trained / fresh "
      "%.3g/%.3g %.3g/%.3g %.3g/%.3g; LCF mu %.4f sigma %.4f\n",
      name.c_str(), run.first, run.last, run.first_stats.value_loss[0],
      run.first_stats.value_loss[1], run.first_stats.value_loss[2], run.last_stats.value_loss[0],
      run.last_stats.value_loss[1], run.last_stats.value_loss[2], run.critic_mse[0],
      run.fresh_mse[0], run.critic_mse[1], run.fresh_mse[1], run.critic_mse[2], run.fresh_mse[2],
      run.lcf_mu, run.lcf_sigma);
  return run;
}

TEST(PpoLearns, IpoReachesTheGoals) {
  const TrainingRun r = TrainAndReport("ipo", 40);
  // A random walk gains nothing on average; the goals are about 5 m away.
  EXPECT_LT(r.first, 1.0);
  EXPECT_GT(r.last, 3.0) << "first " << r.first;
  EXPECT_LT(r.critic_mse[0], 0.5 * r.fresh_mse[0]);
}

TEST(PpoLearns, CopoReachesTheGoals) {
  const TrainingRun r = TrainAndReport("copo", 40);
  EXPECT_LT(r.first, 1.0);
  EXPECT_GT(r.last, 3.0) << "first " << r.first;
  // CoPO-specific: the meta update moved the LCF distribution from N(0, 0.1), and the
  // neighbourhood and global critics learned their returns (an untrained one is far off).
  EXPECT_GT(std::fabs(r.lcf_mu) + std::fabs(r.lcf_sigma - 0.1), 1e-3);
  EXPECT_EQ(r.last_stats.lcf_mu, r.lcf_mu);
  EXPECT_NE(r.last_stats.lcf_objective, 0.0);
  EXPECT_NE(r.last_stats.lcf_grad_means, 0.0);
  EXPECT_NE(r.last_stats.lcf_grad_covariance, 0.0);
  for (int k = 0; k < 3; ++k) {
    EXPECT_LT(r.critic_mse[k], 0.5 * r.fresh_mse[k]) << "critic " << k;
    EXPECT_GT(r.last_stats.value_loss[k], 0.0) << "critic " << k;
  }
}

// A two-agent social dilemma where only coordination pays. Each one-step episode pairs two
// agents; agent i's action x_i = clip(a_i[0]) in [-1, 1] is how much it helps:
//   r_i = -0.5 x_i + x_j.
// Helping costs the helper 0.5 and gives the other 1, so each agent's own reward says
// "never help" (IPO: x -> -1, team reward -0.5 per agent) while the team reward
// (r_i + r_j) / 2 = 0.25 (x_i + x_j) is highest when both help. CoPO's coordinated
// advantage cos(phi pi/2) A_I + sin(phi pi/2) A_N favours helping once tan(phi pi/2) > 0.5,
// and its meta update raises phi because the global advantage rewards it.
struct DilemmaGame {
  static constexpr int kObs = 2;
  Rng rng;
  explicit DilemmaGame(uint64_t seed) : rng(seed) {}

  TrainBatch Collect(const Algorithm& algo, int pairs, double* team_reward) {
    const int n = 2 * pairs;
    TrainBatch b;
    b.obs_dim = kObs;
    std::vector<float> lcf(n);
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < kObs; ++k) b.obs.push_back(static_cast<float>(rng.Uniform()));
      lcf[i] = static_cast<float>(algo.DrawLcf(rng));
    }
    nn::MatrixF heads;
    algo.PolicyHeads(b.obs, lcf, n, &heads);
    const nn::MatrixF act = nn::GaussianSample(heads, rng);
    const nn::VectorF logp = nn::GaussianLogProb(heads, act);
    double team = 0;
    b.fragment_begin.push_back(0);
    for (int i = 0; i < n; ++i) {
      const int j = i ^ 1;  // the partner
      const double xi = std::clamp<double>(act(0, i), -1, 1),
                   xj = std::clamp<double>(act(0, j), -1, 1);
      const double ri = -0.5 * xi + xj, rj = -0.5 * xj + xi;
      b.reward.push_back(static_cast<float>(ri));
      b.reward_neighbour.push_back(static_cast<float>(rj));  // the only neighbour
      b.reward_global.push_back(static_cast<float>((ri + rj) / 2));
      team += (ri + rj) / 2 / n;
      for (int k = 0; k < 2; ++k) b.actions.push_back(act(k, i));
      for (int k = 0; k < 4; ++k) b.behaviour_dist.push_back(heads(k, i));
      b.behaviour_logp.push_back(logp[i]);
      b.terminated.push_back(1);
      b.truncated.push_back(0);
      b.lcf.push_back(lcf[i]);
      b.fragment_begin.push_back(i + 1);
      for (int k = 0; k < kObs; ++k) b.bootstrap_obs.push_back(0.0f);
    }
    *team_reward = team;
    return b;
  }
};

double TrainOnDilemma(const std::string& name, int iterations, double* mu,
                      bool per_sample = false) {
  proto::AlgorithmConfig c;
  c.set_name(name);
  c.set_lcf_per_sample(per_sample);
  c.set_seed(3);
  c.set_hidden_units(32);
  c.set_minibatch_size(128);
  c.set_lcf_minibatch_size(128);
  c.set_learning_rate(1e-3f);
  c.set_lcf_learning_rate(1e-2f);  // the paper's 1e-4 is for millions of steps
  auto created = Algorithm::Create(c, DilemmaGame::kObs);
  EXPECT_TRUE(created.ok()) << created.status().message();
  Algorithm& algo = *created.value();
  DilemmaGame game(11);
  double team = 0, first = 0, recent = 0;
  const int window = 20;
  for (int it = 0; it < iterations; ++it) {
    TrainBatch b = game.Collect(algo, 256, &team);
    if (it == 0) first = team;
    if (it >= iterations - window) recent += team / window;
    EXPECT_TRUE(algo.Update(b).ok());
  }
  *mu = algo.lcf().mu();
  std::printf(
      "%s%s on the dilemma: team reward %.3f at the first iteration, %.3f over the last "
      "%d; LCF mu %.3f (%.1f deg)\n",
      name.c_str(), per_sample ? " (per-sample LCF estimator)" : "", first, recent, window, *mu,
      *mu * 90);
  return recent;
}

// 60 iterations: both helping saturates the reward by about iteration 20, after which the
// advantages vanish and the fast LCF step (1e-2) only wanders; trained for 200 the LCF of some
// seeds falls back below 0 and the pair defects again, with either estimator.
TEST(PpoLearns, CopoCooperatesInTheDilemmaWhereIpoDefects) {
  double mu_ipo = 0;
  const double ipo = TrainOnDilemma("ipo", 60, &mu_ipo);
  EXPECT_LT(ipo, -0.2);  // IPO learns to defect
  for (bool per_sample : {false, true}) {
    double mu_copo = 0;
    const double copo = TrainOnDilemma("copo", 60, &mu_copo, per_sample);
    EXPECT_GT(mu_copo, 0.3) << per_sample;  // phi past the 26.6 deg where helping pays
    EXPECT_GT(copo, ipo + 0.4) << per_sample;
  }
}

}  // namespace
}  // namespace copo::learner
