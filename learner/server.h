// The learner process's core (docs/architecture.md data flow): publish weights version v, pull
// fragments, let the BatchAssembler judge each one and place it at (stream, seq), and once
// every span of the batch is in, run the update, write the metrics row, checkpoint every N
// iterations and publish v + 1. Until the trial's env-step budget is spent.
//
// Exactness: the streams start new episodes at every checkpoint (the Weights say
// window_start), so that the trial from a checkpoint on is a function of it alone. A
// restart, a resume, or a worker that lost its streams (its Hello) all go back to the
// latest checkpoint, and the trial then continues as it would have uninterrupted.
#pragma once

#include <atomic>
#include <memory>
#include <string>

#include "common/status.h"
#include "common/transport/channel.h"
#include "learner/algorithm.h"
#include "learner/checkpoint.h"
#include "proto/messages.pb.h"

namespace copo::learner {

struct ServerOptions {
  bool resume = false;      // continue from out_dir/checkpoints/latest
  std::string record_path;  // tee the fragment messages of the current batch to this file
  std::string bind_host;    // overrides the trial's learner_address (e.g. tcp://0.0.0.0)
  transport::Security security;
};

class LearnerServer {
 public:
  static StatusOr<std::unique_ptr<LearnerServer>> Create(const proto::TrialConfig& trial,
                                                         transport::Context& ctx,
                                                         const ServerOptions& options);
  ~LearnerServer();

  const std::string& fragments_endpoint() const;
  const std::string& weights_endpoint() const;
  // Runs until the budget is spent (Ok) or Stop() is called (Interrupted: nothing after
  // the latest checkpoint is kept); then tells the workers to stop.
  Status Run();
  void Stop() { stop_ = true; }

  int64_t iteration() const;
  int64_t env_steps() const;
  int64_t stale_fragments() const;
  int64_t refused_fragments() const;
  int64_t dropped_messages() const;
  int64_t rollbacks() const;  // times a worker's Hello sent the batch back to a checkpoint
  const Algorithm& algorithm() const;

  struct Impl;

 private:
  explicit LearnerServer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
  std::atomic<bool> stop_{false};
};

}  // namespace copo::learner
