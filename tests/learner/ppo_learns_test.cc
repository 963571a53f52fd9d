// PPO learns: several point-mass agents must reach their goals; the mean return must rise
// past a threshold within a fixed number of iterations, for IPO and for CoPO.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "common/nn/gaussian.h"
#include "learner/algorithm.h"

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
          b.truncated.push_back(t == kSteps - 1);  // the episode's time limit: bootstrap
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

double TrainAndReport(const std::string& name, int iterations, double* first) {
  proto::AlgorithmConfig c;
  c.set_name(name);
  c.set_seed(2);
  c.set_hidden_units(64);
  c.set_minibatch_size(256);
  c.set_lcf_minibatch_size(256);
  auto created = Algorithm::Create(c, PointMassTask::kObs);
  EXPECT_TRUE(created.ok()) << created.status().message();
  Algorithm& algo = *created.value();
  PointMassTask task(9);
  double ret = 0, last = 0;
  for (int it = 0; it < iterations; ++it) {
    TrainBatch batch = task.Collect(algo, 24, &ret);
    if (it == 0) *first = ret;
    auto stats = algo.Update(batch);
    EXPECT_TRUE(stats.ok()) << stats.status().message();
    last = ret;
  }
  std::printf("%s: mean return %.2f at the first iteration, %.2f at the last\n", name.c_str(),
              *first, last);
  return last;
}

TEST(PpoLearns, IpoReachesTheGoals) {
  double first = 0;
  const double last = TrainAndReport("ipo", 40, &first);
  // A random walk gains nothing on average; the goals are about 5 m away.
  EXPECT_LT(first, 1.0);
  EXPECT_GT(last, 3.0) << "first " << first;
}

TEST(PpoLearns, CopoReachesTheGoals) {
  double first = 0;
  const double last = TrainAndReport("copo", 40, &first);
  EXPECT_LT(first, 1.0);
  EXPECT_GT(last, 3.0) << "first " << first;
}

}  // namespace
}  // namespace copo::learner
