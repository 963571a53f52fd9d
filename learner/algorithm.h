// The learning algorithms of docs/spec.md 2 on one shared PPO core: IPO, CoPO, MFPO, CL
// and the ablations, each selected by name. An Algorithm owns the shared policy, its
// critics and (CoPO) the LCF distribution, and turns a TrainBatch into one update.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "common/nn/adam.h"
#include "common/nn/mlp.h"
#include "common/rng.h"
#include "common/status.h"
#include "learner/batch.h"
#include "learner/lcf.h"
#include "proto/algorithm_config.pb.h"
#include "proto/messages.pb.h"

namespace copo::learner {

// Which reward each named algorithm optimises and how it uses the LCF.
enum class Objective { kIndividual, kNeighbour, kGlobal, kCoordinated };
enum class LcfMode {
  kNone,     // no LCF
  kLearned,  // CoPO: N(mu, sigma) with the meta update
  kFixed,    // ablation (a): N(0, 0.1^2), never updated
  kUniform,  // LCF sweep: phi ~ U(0, 1), i.e. 0 .. 90 deg
};

// Ablation (a)'s LCF distribution (paper Table 2, "phi ~ N(0, 0.1^2)"): the one that
// Algorithm::DrawLcf samples and that ExportedLcf writes into a policy file.
inline constexpr double kFixedLcfMu = 0.0;
inline constexpr double kFixedLcfSigma = 0.1;

struct AlgorithmTraits {
  std::string name;
  Objective objective = Objective::kIndividual;
  LcfMode lcf = LcfMode::kNone;
  bool lcf_in_obs = false;  // (phi + 1) / 2 appended to policy and critic inputs
  bool neighbour_critic = false;
  bool global_critic = false;
  bool mean_field_critic = false;  // MFPO: critic extras
  bool curriculum = false;  // CL: the agents per episode grow over training (CurriculumAgents)
  // Ablation (c): with neighbour_ablation_reference, the reference's own reward mix
  // (docs/spec.md 2.5) instead of r_N.
  bool neighbour_ablation = false;
  // The value loss under algorithm.value_loss_clip BY_ALGORITHM: the clipped change for CoPO,
  // the clamped square for the others (copo's default for some hours of 2026-12-24, kept so
  // that trials stored with it resume as they ran; every reference script clips the change).
  proto::AlgorithmConfig::ValueLossClip value_loss_by_algorithm =
      proto::AlgorithmConfig::CLAMPED_SQUARE;
  // Under algorithm.cut_bootstrap_reference: the reference code bootstraps the individual
  // critic (critic 0) at a fragment's cut from the cut step's own value (CoPO's trainer,
  // CCPPO), not from the next observation.
  bool cut_bootstrap_from_own_value = false;
};

// The value loss a trial's algorithm trains with: value_loss_clip, BY_ALGORITHM resolved by
// the traits.
proto::AlgorithmConfig::ValueLossClip ValueLossOf(const proto::AlgorithmConfig& config,
                                                  const AlgorithmTraits& traits);
// Whether the individual critic bootstraps at a fragment's cut from the cut step's own value
// (cut_bootstrap_reference, for the algorithms whose reference code does so).
bool CutBootstrapsFromOwnValue(const proto::AlgorithmConfig& config, const AlgorithmTraits& traits);
// The settings as the update reads them: value_loss_clip resolved, and
// cut_bootstrap_reference at its default where the algorithm never reads it. Two configs
// with equal resolved settings train alike (the trial check, coordinator/trial_runner.h).
proto::AlgorithmConfig ResolvedSettings(proto::AlgorithmConfig config,
                                        const AlgorithmTraits& traits);

// Critic extras per transition the algorithm's critics take (MFPO), or -1 for an unknown
// mfpo_critic; 0 for the others.
int CriticExtraDim(const proto::AlgorithmConfig& config, int obs_dim);

// Valid names and their traits.
std::vector<std::string> AlgorithmNames();
StatusOr<AlgorithmTraits> TraitsOf(const std::string& name);

// What one update did (its progress.csv columns).
struct UpdateStats {
  int samples = 0;
  double policy_loss = 0, kl = 0, kl_coeff = 0, entropy = 0;
  double value_loss[3] = {0, 0, 0};  // individual, neighbourhood, global
  double lcf_mu = 0, lcf_sigma = 0, lcf_objective = 0;
  // Means over the LCF steps of LcfObjective's two parts of dJ / dmu.
  double lcf_grad_means = 0, lcf_grad_covariance = 0;
  double seconds = 0;
  double flops = 0;  // floating-point operations of the update's matrix products
};

class ThreadPair;

class Algorithm {
 public:
  // obs_dim: the env's observation size; extra_dim: critic extras per transition (MFPO).
  static StatusOr<std::unique_ptr<Algorithm>> Create(const proto::AlgorithmConfig& config,
                                                     int obs_dim, int extra_dim = 0);

  // One docs/spec.md 2.2 / 2.3 update. An invalid batch (bad shapes, a NaN) is rejected:
  // the weights are kept, the rejection counted, and the reason returned.
  StatusOr<UpdateStats> Update(const TrainBatch& batch);

  // The action distribution for n agents (policy output, 2 act_dim x n, column-major).
  void PolicyHeads(std::span<const float> obs, std::span<const float> lcf, int n,
                   nn::MatrixF* heads) const;
  // Everything a trial needs to continue exactly: networks, optimizer moments, LCF, KL
  // coefficient, random streams. Load checks the algorithm, the sizes and the version and
  // leaves this algorithm unchanged on error.
  void Save(proto::Checkpoint* out) const;
  Status Load(const proto::Checkpoint& in);
  // The broadcast to rollout workers, and its inverse (policy and LCF only).
  void SaveWeights(int64_t version, proto::Weights* out) const;
  Status LoadWeights(const proto::Weights& in);

  // A new agent's LCF, per the algorithm's LcfMode (0 without one).
  double DrawLcf(Rng& rng) const;

  const AlgorithmTraits& traits() const { return traits_; }
  const proto::AlgorithmConfig& config() const { return config_; }
  int obs_dim() const { return obs_dim_; }
  int extra_dim() const { return extra_dim_; }
  int policy_input_dim() const { return policy_.in_dim(); }
  nn::Mlp& policy() { return policy_; }
  const nn::Mlp& policy() const { return policy_; }
  // Critic k: 0 individual, 1 neighbourhood, 2 global; nullptr if the algorithm has none.
  const nn::Mlp* critic(int k) const { return has_critic_[k] ? &critics_[k] : nullptr; }
  nn::Mlp* mutable_critic(int k) { return has_critic_[k] ? &critics_[k] : nullptr; }
  const LcfDistribution& lcf() const { return lcf_; }
  void set_lcf(const LcfDistribution& d) { lcf_ = d; }
  double kl_coeff() const { return kl_coeff_; }
  int64_t iterations() const { return iterations_; }
  int64_t rejected_batches() const { return rejected_; }

 private:
  Algorithm() = default;
  void BuildInputs(const TrainBatch& batch, nn::MatrixF* policy_in, nn::MatrixF* critic_in,
                   nn::MatrixF* bootstrap_in) const;
  void MetaUpdate(const TrainBatch& batch, const nn::MatrixF& policy_in,
                  const std::vector<float>& theta_old, const std::vector<float>& adv_i,
                  const std::vector<float>& adv_n, const std::vector<float>& adv_g,
                  ThreadPair& pair, UpdateStats* stats);

  proto::AlgorithmConfig config_;
  AlgorithmTraits traits_;
  int obs_dim_ = 0, extra_dim_ = 0, act_dim_ = 2;
  nn::Mlp policy_;
  nn::Adam policy_opt_;
  nn::Mlp critics_[3];
  nn::Adam critic_opt_[3];
  bool has_critic_[3] = {true, false, false};
  LcfDistribution lcf_;
  nn::Adam lcf_opt_;
  double kl_coeff_ = 1.0;
  Rng rng_;          // network initialisation
  Rng shuffle_rng_;  // PPO minibatches
  Rng lcf_rng_;      // LCF minibatches and reparameterisation noise
  bool meta_update_ = true;
  int64_t iterations_ = 0;
  int64_t rejected_ = 0;
};

// Keeps the memory one update frees for the next one (glibc: large blocks from the heap, not
// mmap, and no trimming), so that after the first update a learner faults in no fresh pages
// for its batch-sized matrices. Call once, early, in a process that runs updates.
void KeepUpdateMemory();

// CL (docs/spec.md 2.4): the share of num_agents active in each of 4 equal phases of training.
int CurriculumAgents(int num_agents, int64_t env_steps_done, int64_t total_env_steps);

// Whether a progress row at env_steps counts for M2 and checkpoints/best (docs/spec.md 3.2).
// Every row does, except CL's before the last quarter of its budget: the CoPO benchmark's
// notebook reads CL's training success only where timesteps_total > 1.5M of its 2M, the
// phase in which every agent drives (its few-agent phases succeed easily, and the repository
// warns that their checkpoints test poorly).
bool CountsForMeasures(bool curriculum, int64_t env_steps, int64_t total_env_steps);

}  // namespace copo::learner
