// `copo bench train`: a real training run on this box, end to end, and where its time
// goes (sampling, learning, transport), next to the machine's sgemm figure.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "common/status.h"

namespace copo::coordinator {

struct BenchTrainOptions {
  // Shorthands of copo train (coordinator/shorthands.h: --env, --algo, --steps, --workers,
  // --batch-steps), over the bench's own trial: CoPO on the Intersection for 16000 env steps (10
  // iterations of the default batch), 2 workers.
  std::vector<std::pair<std::string, std::string>> shorthands;
  bool json = false;
};

// The shorthands of copo train that copo bench train takes too.
inline const char* const kBenchTrainShorthands[] = {"--env", "--algo", "--steps", "--workers",
                                                    "--batch-steps"};

Status RunBenchTrain(const BenchTrainOptions& opt);

}  // namespace copo::coordinator
