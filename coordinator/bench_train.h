// `copo bench train`: a real training run on this box, end to end, and where its time
// goes (sampling, learning, transport), next to the machine's sgemm figure.
#pragma once

#include <string>

#include "common/status.h"

namespace copo::coordinator {

struct BenchTrainOptions {
  std::string scenario = "intersection";
  std::string algorithm = "copo";
  int64_t steps = 10240;  // 10 iterations of 1024 env steps
  int workers = 2;
  bool json = false;
};

Status RunBenchTrain(const BenchTrainOptions& opt);

}  // namespace copo::coordinator
