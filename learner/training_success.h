// The CoPO benchmark's training success (docs/spec.md 3.2), the series behind measure M2:
// per finished environment episode, the share of its agents that arrived; over an
// iteration, the mean of those shares over RLlib 1.2's metrics window.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>

#include "proto/messages.pb.h"

namespace copo::learner {

// episodes: the finished environment episodes, oldest first, the last `finished_now` of them
// finished in this iteration. The window is RLlib's CollectMetrics(min_history =
// smoothing_episodes): this iteration's episodes, topped up with the latest earlier ones to
// smoothing_episodes (all of this iteration's when there are more). An episode without
// agents has no share and is left out of the mean (as later RLlib versions drop NaN custom
// metrics; docs/spec.md 3.2); NaN when no episode in the window has one.
double SmoothedSuccess(const std::deque<proto::EpisodeMetrics>& episodes, size_t finished_now,
                       int smoothing_episodes);

// Carries the best checkpoint so far (Checkpoint.best_smoothed_*) from `previous` (the last
// checkpoint) into `ckpt`, the checkpoint of `iteration` whose row has `smoothed`; true when
// ckpt becomes the best: its smoothed success is at least the best so far (the later of
// equals wins). A NaN never becomes the best.
bool CarryBestCheckpoint(const proto::Checkpoint& previous, double smoothed, int64_t iteration,
                         proto::Checkpoint* ckpt);

}  // namespace copo::learner
