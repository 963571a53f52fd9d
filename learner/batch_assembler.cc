#include "learner/batch_assembler.h"

#include <algorithm>
#include <cmath>

#include "common/hash.h"
#include "learner/fragment_codec.h"

namespace copo::learner {

BatchPlan::BatchPlan(const proto::TrialConfig& trial)
    : streams_(std::max(1, trial.rollout_streams())),
      batch_steps_(std::max(1, trial.train_batch_env_steps())),
      span_(std::max(1, trial.fragment_env_steps())) {}

int BatchPlan::StreamSteps(int stream) const {
  // The first (batch % streams) streams take one step more.
  return batch_steps_ / streams_ + (stream < batch_steps_ % streams_ ? 1 : 0);
}

int BatchPlan::Spans(int stream) const { return (StreamSteps(stream) + span_ - 1) / span_; }

int BatchPlan::SpanSteps(int stream, int seq) const {
  return std::min(span_, StreamSteps(stream) - seq * span_);
}

std::vector<int> BatchPlan::StreamsOf(int index, int workers) const {
  std::vector<int> out;
  for (int s = 0; s < streams_; ++s)
    if (s % std::max(1, workers) == index && StreamSteps(s) > 0) out.push_back(s);
  return out;
}

uint64_t StreamSeed(uint64_t trial_seed, int stream, int64_t version, int purpose) {
  Fnv1a h;
  h.Add(trial_seed);
  h.Add(static_cast<int64_t>(stream));
  h.Add(version);
  h.Add(static_cast<int64_t>(purpose));
  return h.digest();
}

BatchAssembler::BatchAssembler(const proto::TrialConfig& trial) : trial_(trial), plan_(trial) {
  Begin(0, 0);
}

void BatchAssembler::Begin(int64_t version, uint64_t generation) {
  version_ = version;
  generation_ = generation;
  slots_.assign(plan_.streams(), {});
  slots_total_ = 0;
  for (int s = 0; s < plan_.streams(); ++s) {
    slots_[s].resize(plan_.Spans(s));
    slots_total_ += plan_.Spans(s);
  }
  filled_ = 0;
}

int64_t MaxFragmentMessageBytes(const proto::TrialConfig& trial) {
  const BatchPlan plan(trial);
  int span = 0;
  for (int s = 0; s < plan.streams(); ++s) span = std::max(span, plan.SpanSteps(s, 0));
  // num_agents caps the live vehicles (0, unresolved: the largest a trial may have).
  const int64_t agents = trial.env().num_agents() > 0 ? trial.env().num_agents() : 1000;
  const int64_t rows = int64_t{span} * agents;  // transitions, and at most as many fragments
  const int64_t width = int64_t{trial.obs_dim()} + std::max(0, trial.extra_dim());
  // Per transition: obs, extras, 2 actions, logp, 4 of the distribution, 3 rewards, the LCF
  // as floats; 2 flags; its step (a varint). Per fragment: its start, the bootstrap row.
  const int64_t per_row = 4 * (width + 11) + 2 + 5 + 5 + 4 * width;
  return 2 * (rows * per_row + int64_t{span} * 64) + (64 << 10);
}

namespace {

// The simulator's observations are in [0, 1] (sim/env.cc Unit, lidar distances over the
// range). Its step reward is +10 on success, -10 for a crash or leaving the road, or else
// the progress along the route in 0.1 s plus at most 0.5 x km/h / 80: beyond 100 a car
// would cover 90 m in one step, 40 times its top speed. r_N and r_G are means of other
// agents' r_I (or cos / sin mixes of them): the same bound holds. The env clips actions to
// [-1, 1], so once a policy saturates, its means, standard deviations and samples can drift
// far past it and the trial goes on, as RLlib's does, which bounds neither (a reference IPO
// trial in the Tollgate sampled 1200 after 240k env steps, and its log-std passed 10 after
// 670k). Means of 1e6 (beyond any drift a 1M-step trial's Adam steps allow), log-stds
// beyond 40 (where the KL's e^(2 log-std) nears the float range) or samples beyond 1e20
// are a diverged network or a corrupt message.
// Checked in double; one line names the first bad value.
Status CheckBounds(const TrainBatch& b, const proto::TrialConfig& trial) {
  auto range = [](const std::vector<float>& v, double lo, double hi, const char* what,
                  int width) -> Status {
    for (size_t i = 0; i < v.size(); ++i)
      if (!(v[i] >= lo && v[i] <= hi))
        return Status::Invalid(std::string(what) + " " + std::to_string(v[i]) + " (row " +
                               std::to_string(i / std::max(1, width)) + ") is outside [" +
                               std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return Status::Ok();
  };
  const int d = b.obs_dim;
  for (Status s :
       {range(b.obs, 0, 1, "an observation", d),
        range(b.bootstrap_obs, 0, 1, "a bootstrap observation", d),
        range(b.reward, -kMaxAbsReward, kMaxAbsReward, "a reward", 1),
        range(b.reward_neighbour, -kMaxAbsReward, kMaxAbsReward, "a neighbourhood reward", 1),
        range(b.reward_global, -kMaxAbsReward, kMaxAbsReward, "a global reward", 1),
        range(b.lcf, -1, 1, "an LCF", 1),
        range(b.actions, -kMaxAbsAction, kMaxAbsAction, "an action", 2)})
    if (!s.ok()) return s;
  for (size_t i = 0; i < b.terminated.size(); ++i)
    if (b.terminated[i] > 1 || b.truncated[i] > 1 || (b.terminated[i] && b.truncated[i]))
      return Status::Invalid("row " + std::to_string(i) + " is both ended and cut short");
  // The behaviour distribution (mean, log-std per action dimension) and the log-probability
  // of the action under it, which must agree: the ratio of the PPO loss divides by it.
  const int n = b.size();
  for (int i = 0; i < n; ++i) {
    const float* h = &b.behaviour_dist[static_cast<size_t>(i) * 4];
    double logp = 0, slack = 0;
    for (int k = 0; k < 2; ++k) {
      const double mean = h[k], log_std = h[2 + k];
      if (!(std::fabs(mean) <= kMaxAbsMean) || !(log_std >= kMinLogStd && log_std <= kMaxLogStd))
        return Status::Invalid("row " + std::to_string(i) + ": a policy mean of " +
                               std::to_string(mean) + " or log-std of " + std::to_string(log_std));
      const double a = b.actions[static_cast<size_t>(i) * 2 + k], sd = std::exp(log_std);
      const double z = (a - mean) / sd;
      logp += -0.5 * z * z - log_std - 0.5 * std::log(2 * M_PI);
      // The worker's float arithmetic: a few float ulps of the action, over the std.
      const double dz = 4 * 6e-8 * (std::fabs(a) + std::fabs(mean)) / sd;
      slack += (std::fabs(z) + dz) * dz;
    }
    const double got = b.behaviour_logp[i];
    if (!(std::fabs(got - logp) <= 1e-3 * (1 + std::fabs(logp)) + slack))
      return Status::Invalid("row " + std::to_string(i) + ": behaviour log-probability " +
                             std::to_string(got) + " is not its action's (" + std::to_string(logp) +
                             ")");
  }
  // MFPO's extras: neighbours' observations in [0, 1] and their actions.
  const int e = b.extra_dim;
  if (e > 0) {
    const auto mode = trial.algorithm().mfpo_critic();
    auto is_action = [&](int j) {
      if (mode == proto::AlgorithmConfig::MEAN_FIELD_ACTIONS) return j >= d;
      if (mode == proto::AlgorithmConfig::CONCAT) return j % (d + 2) >= d;
      return false;
    };
    for (const std::vector<float>* v : {&b.critic_extra, &b.bootstrap_extra})
      for (size_t i = 0; i < v->size(); ++i) {
        const int j = static_cast<int>(i % e);
        const double lo = is_action(j) ? -kMaxAbsAction : 0, hi = is_action(j) ? kMaxAbsAction : 1;
        if (!((*v)[i] >= lo && (*v)[i] <= hi))
          return Status::Invalid("critic extra " + std::to_string((*v)[i]) + " (column " +
                                 std::to_string(j) + ") is outside [" + std::to_string(lo) + ", " +
                                 std::to_string(hi) + "]");
      }
  }
  return Status::Ok();
}

// Counts that cannot be: negative ones, more endings than agents, a non-finite reward.
Status CheckCounts(const proto::EpisodeMetrics& e, const char* what, bool whole_episode) {
  const int64_t ended =
      int64_t{e.successes()} + e.crash_vehicle() + e.crash_object() + e.out_of_road() + e.horizon();
  if (e.agents() < 0 || e.successes() < 0 || e.crash_vehicle() < 0 || e.crash_object() < 0 ||
      e.out_of_road() < 0 || e.horizon() < 0 || e.steps() < 0 || ended > e.agents() ||
      !std::isfinite(e.reward_sum()) ||
      std::fabs(e.reward_sum()) >
          kMaxAbsReward * std::max(1, e.steps()) * std::max(1, e.agents()) ||
      (whole_episode && e.steps() < 1))
    return Status::Invalid(std::string("impossible counts for ") + what);
  return Status::Ok();
}

}  // namespace

BatchAssembler::Verdict BatchAssembler::Offer(const proto::FragmentBatch& f, std::string* why) {
  if (f.obs_dim() != trial_.obs_dim() || f.extra_dim() != trial_.extra_dim() || f.act_dim() != 2) {
    *why = "observation size " + std::to_string(f.obs_dim()) + ", critic extras " +
           std::to_string(f.extra_dim()) + " and action size " + std::to_string(f.act_dim()) +
           ", expected " + std::to_string(trial_.obs_dim()) + ", " +
           std::to_string(trial_.extra_dim()) + " and 2";
    return Verdict::kForeign;
  }
  if (f.policy_version() != version_ || f.generation() != generation_) return Verdict::kStale;
  const int s = f.stream(), k = f.seq();
  if (s < 0 || s >= plan_.streams() || k < 0 || k >= plan_.Spans(s)) {
    *why = "stream " + std::to_string(s) + " seq " + std::to_string(k) + " is not in the batch";
    return Verdict::kBadHeader;
  }
  if (f.env_steps() != plan_.SpanSteps(s, k)) {
    *why = "stream " + std::to_string(s) + " seq " + std::to_string(k) + " claims " +
           std::to_string(f.env_steps()) + " env steps, its span has " +
           std::to_string(plan_.SpanSteps(s, k));
    return Verdict::kBadHeader;
  }
  Slot& slot = slots_[s][k];
  if (slot.filled) {
    *why = "stream " + std::to_string(s) + " seq " + std::to_string(k) + " came twice";
    return Verdict::kDuplicate;
  }
  slot.filled = true;
  ++filled_;
  AppendProto(f, &slot.batch);
  // The span is spent in the env whatever its data: the place is filled either way, so
  // that one bad message does not hold up the batch of everyone else.
  Status valid = slot.batch.ValidateSpan(f.env_steps());
  if (valid.ok()) valid = CheckBounds(slot.batch, trial_);
  if (valid.ok() && f.episodes_size() > f.env_steps())
    valid = Status::Invalid("more episodes than steps");
  // The metrics it carries must add up too: they feed the progress rows.
  for (const proto::EpisodeMetrics& e : f.episodes())
    if (valid.ok()) valid = CheckCounts(e, "an episode", /*whole_episode=*/true);
  if (valid.ok() && f.has_agents_ended())
    valid = CheckCounts(f.agents_ended(), "the agents that ended", false);
  if (valid.ok() && f.agents_ended().agents() > slot.batch.num_fragments())
    valid = Status::Invalid("more agents ended than it has fragments");
  if (!valid.ok()) {
    *why = "stream " + std::to_string(s) + " seq " + std::to_string(k) + ": " + valid.message();
    slot.bad = true;
    slot.batch = TrainBatch();
    return Verdict::kBadData;
  }
  slot.episodes.assign(f.episodes().begin(), f.episodes().end());
  slot.agents_ended = f.agents_ended();
  return Verdict::kAccepted;
}

BatchAssembler::Assembled BatchAssembler::Take() {
  Assembled out;
  out.batch.obs_dim = trial_.obs_dim();
  out.batch.extra_dim = trial_.extra_dim();
  out.batch.fragment_begin.push_back(0);
  for (int s = 0; s < plan_.streams(); ++s)
    for (int k = 0; k < plan_.Spans(s); ++k) {
      Slot& slot = slots_[s][k];
      out.env_steps += plan_.SpanSteps(s, k);
      if (slot.bad) continue;
      out.batch.Append(slot.batch);
      for (auto& e : slot.episodes) out.episodes.push_back(std::move(e));
      const proto::EpisodeMetrics& a = slot.agents_ended;
      proto::EpisodeMetrics& sum = out.agents_ended;
      sum.set_agents(sum.agents() + a.agents());
      sum.set_successes(sum.successes() + a.successes());
      sum.set_crash_vehicle(sum.crash_vehicle() + a.crash_vehicle());
      sum.set_crash_object(sum.crash_object() + a.crash_object());
      sum.set_out_of_road(sum.out_of_road() + a.out_of_road());
      sum.set_horizon(sum.horizon() + a.horizon());
    }
  return out;
}

}  // namespace copo::learner
