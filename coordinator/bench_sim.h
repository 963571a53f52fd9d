// `copo bench sim`: single-thread simulator throughput with the share of time in each part,
// next to the machine's own reference figure (the cost of one Bullet rayTest).
#pragma once

#include <string>

#include "common/status.h"

namespace copo::coordinator {

struct BenchSimOptions {
  std::string scenario = "roundabout";
  int agents = 0;    // 0: the scenario's default
  int steps = 3000;  // env steps to time
  bool json = false;
};

Status RunBenchSim(const BenchSimOptions& opt);

}  // namespace copo::coordinator
