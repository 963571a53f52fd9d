// `copo eval` and `copo render`: whole episodes with a built-in policy.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>

#include "common/status.h"

namespace copo::coordinator {

struct EvalOptions {
  std::string scenario;               // empty with a checkpoint: the checkpoint's scenario
  std::string policy;                 // heuristic | random, or empty with a checkpoint
  std::string checkpoint;             // a results folder: its latest checkpoint drives every agent
  double heuristic_fraction = 0;      // with a checkpoint: this share driven by the heuristic
  double lcf_degrees = std::nan("");  // with a checkpoint: every agent's LCF, degrees
  int episodes = 5;
  uint64_t seed = 0;
  int agents = 0;
  bool json = false;
};
Status RunEval(const EvalOptions& opt);

struct RenderCommandOptions {
  std::string scenario;
  std::string policy;
  std::string checkpoint;
  uint64_t seed = 0;
  int agents = 0;
  std::string png;
  std::string mp4;
  std::string snapshot_png;
  int snapshot_step = 100;
  int max_steps = 0;
};
Status RunRender(const RenderCommandOptions& opt);

}  // namespace copo::coordinator
