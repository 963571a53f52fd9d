// How the learner builds each train batch, the same way live (server.cc) and in replay:
// the batch of policy version v is rollout_streams streams x their spans, put together in
// the order (stream, seq) whichever worker ran a stream and whenever its fragments came.
// Every incoming FragmentBatch is judged on its own; a bad one is dropped and counted and
// the rest of the batch is kept.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "learner/batch.h"
#include "proto/messages.pb.h"

namespace copo::learner {

// The split of train_batch_env_steps over the streams, and of each stream's share into
// spans of at most fragment_env_steps (numbered seq = 0, 1, ...).
class BatchPlan {
 public:
  explicit BatchPlan(const proto::TrialConfig& trial);
  int streams() const { return streams_; }
  int StreamSteps(int stream) const;
  int Spans(int stream) const;
  int SpanSteps(int stream, int seq) const;
  // The streams worker `index` of `workers` runs: stream s belongs to worker s % workers.
  std::vector<int> StreamsOf(int index, int workers) const;

 private:
  int streams_, batch_steps_, span_;
};

// The random seed of one stream's draws (purpose 0: actions and LCFs of one version;
// purpose 1: a stream restart's episodes), from the trial seed only, so that it does not
// matter which worker runs the stream.
uint64_t StreamSeed(uint64_t trial_seed, int stream, int64_t version, int purpose);

// The largest FragmentBatch message a worker of this trial can send: a span of the most
// env steps, every agent acting in each, with its bootstrap rows and episode metrics, twice
// over for the encoding's overhead. The learner's socket refuses larger frames before it
// buffers them (max_message_bytes still caps it).
int64_t MaxFragmentMessageBytes(const proto::TrialConfig& trial);

// Bounds on what a fragment carries, from the simulator's ranges (see batch_assembler.cc).
inline constexpr double kMaxAbsReward = 100;                // per step, r_I, r_N and r_G alike
inline constexpr double kMaxAbsMean = 1e6;                  // the policy's action means
inline constexpr double kMinLogStd = -30, kMaxLogStd = 40;  // e^80 still a float (the KL)
inline constexpr double kMaxAbsAction = 1e20;  // sampled actions: 400 x e^40 from a mean

class BatchAssembler {
 public:
  explicit BatchAssembler(const proto::TrialConfig& trial);

  // Starts collecting the batch of weights `version` in `generation`.
  void Begin(int64_t version, uint64_t generation);

  enum class Verdict {
    kAccepted,
    kStale,      // another version or generation: sampled with other weights
    kForeign,    // observation, critic-extra or action size of another trial
    kBadHeader,  // stream, seq or env-step count that this batch does not have
    kDuplicate,  // its (stream, seq) place is taken
    kBadData,    // shapes, non-finite or out-of-bounds values, steps that do not add up:
                 // dropped, place filled
  };
  // Judges one message; `why` gets a one-line reason for anything but kAccepted/kStale.
  Verdict Offer(const proto::FragmentBatch& fragments, std::string* why);
  bool complete() const { return filled_ == slots_total_; }

  struct Assembled {
    TrainBatch batch;
    std::vector<proto::EpisodeMetrics> episodes;  // in canonical order
    proto::EpisodeMetrics agents_ended;           // summed over the accepted spans
    int env_steps = 0;
  };
  // REQUIRES: complete(). The batch in canonical order; Begin() must follow.
  Assembled Take();

  const BatchPlan& plan() const { return plan_; }
  int64_t version() const { return version_; }

 private:
  struct Slot {
    bool filled = false, bad = false;
    TrainBatch batch;
    std::vector<proto::EpisodeMetrics> episodes;
    proto::EpisodeMetrics agents_ended;
  };
  proto::TrialConfig trial_;
  BatchPlan plan_;
  int64_t version_ = 0;
  uint64_t generation_ = 0;
  std::vector<std::vector<Slot>> slots_;
  int filled_ = 0, slots_total_ = 0;
};

}  // namespace copo::learner
