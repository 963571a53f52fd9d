#include "learner/training_success.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace copo::learner {

double SmoothedSuccess(const std::deque<proto::EpisodeMetrics>& episodes, size_t finished_now,
                       int smoothing_episodes) {
  const size_t window =
      std::min(episodes.size(),
               std::max(finished_now, static_cast<size_t>(std::max(0, smoothing_episodes))));
  double sum = 0;
  int rated = 0;
  for (size_t i = episodes.size() - window; i < episodes.size(); ++i) {
    if (episodes[i].agents() <= 0) continue;
    sum += static_cast<double>(episodes[i].successes()) / episodes[i].agents();
    ++rated;
  }
  return rated ? sum / rated : std::numeric_limits<double>::quiet_NaN();
}

bool CarryBestCheckpoint(const proto::Checkpoint& previous, double smoothed, int64_t iteration,
                         proto::Checkpoint* ckpt) {
  const bool best = std::isfinite(smoothed) && (!previous.has_best_smoothed_success() ||
                                                smoothed >= previous.best_smoothed_success());
  if (best) {
    ckpt->set_best_smoothed_success(smoothed);
    ckpt->set_best_smoothed_iteration(iteration);
  } else if (previous.has_best_smoothed_success()) {
    ckpt->set_best_smoothed_success(previous.best_smoothed_success());
    ckpt->set_best_smoothed_iteration(previous.best_smoothed_iteration());
  }
  return best;
}

}  // namespace copo::learner
