// copo replay: feed a recorded fragment stream to a fresh learner, batch by batch as the
// live learner cut them, to reproduce (or debug) its updates without any simulator.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "common/status.h"
#include "learner/algorithm.h"
#include "proto/messages.pb.h"

namespace copo::learner {

struct ReplayResult {
  int64_t iterations = 0;
  int64_t env_steps = 0;
  uint64_t policy_hash = 0;  // FNV-1a of the final policy parameters
};

// Policy parameters as a 64-bit fingerprint (the same for identical weights).
uint64_t PolicyHash(const Algorithm& algo);

StatusOr<ReplayResult> Replay(
    const proto::TrialConfig& trial, const std::string& stream_path,
    const std::function<void(int64_t, const UpdateStats&)>& on_update = {});

}  // namespace copo::learner
