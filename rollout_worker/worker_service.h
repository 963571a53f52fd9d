// The rollout worker process's loop: wait for weights version v, sample this worker's
// share of the train batch with it in fragments of at most fragment_env_steps, push them,
// and wait for v + 1. Stops on the learner's STOP, or when the learner stays silent.
#pragma once

#include <string>

#include "common/status.h"
#include "common/transport/channel.h"
#include "proto/messages.pb.h"

namespace copo::worker {

struct WorkerOptions {
  proto::TrialConfig trial;
  std::string fragments_endpoint, weights_endpoint;
  int index = 0;  // this worker's number: its id and its random streams
  transport::Security security;
  double learner_timeout_s = 120;  // give up when no weights come for this long
};

// Returns Ok after a STOP; an error (with a clear message) when the worker is refused.
Status RunWorker(transport::Context& ctx, const WorkerOptions& options);

}  // namespace copo::worker
