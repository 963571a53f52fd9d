// The CoPO benchmark's training success (learner/training_success.h, docs/spec.md 3.2) on
// hand-made episode histories: RLlib 1.2's window of at least 100 episodes, all of an
// iteration's when it has more, and episodes without agents left out.
#include "learner/training_success.h"

#include <gtest/gtest.h>

#include <cmath>

namespace copo::learner {
namespace {

proto::EpisodeMetrics Episode(int agents, int successes) {
  proto::EpisodeMetrics e;
  e.set_agents(agents);
  e.set_successes(successes);
  return e;
}

TEST(TrainingSuccess, MeanOfEpisodeSharesNotOfAgents) {
  // 1/4 and 3/3: the mean of the shares is 0.625; pooled over agents it would be 4/7.
  std::deque<proto::EpisodeMetrics> h = {Episode(4, 1), Episode(3, 3)};
  EXPECT_DOUBLE_EQ(SmoothedSuccess(h, 1, 100), 0.625);
}

TEST(TrainingSuccess, TheLast100WhenTheIterationHasFewer) {
  // 150 episodes: the first 50 all failed, the last 100 half succeeded.
  std::deque<proto::EpisodeMetrics> h;
  for (int i = 0; i < 50; ++i) h.push_back(Episode(10, 0));
  for (int i = 0; i < 100; ++i) h.push_back(Episode(10, 5));
  EXPECT_DOUBLE_EQ(SmoothedSuccess(h, 3, 100), 0.5);
  // Fewer than 100 so far: all of them.
  std::deque<proto::EpisodeMetrics> few = {Episode(10, 0), Episode(10, 10), Episode(10, 5)};
  EXPECT_DOUBLE_EQ(SmoothedSuccess(few, 1, 100), 0.5);
}

TEST(TrainingSuccess, AllOfTheIterationsEpisodesWhenItHasMore) {
  // 20 earlier episodes at 0, then 120 finished in this iteration at 1: the window is the
  // 120, not the last 100 and not 140.
  std::deque<proto::EpisodeMetrics> h;
  for (int i = 0; i < 20; ++i) h.push_back(Episode(5, 0));
  for (int i = 0; i < 120; ++i) h.push_back(Episode(5, 5));
  EXPECT_DOUBLE_EQ(SmoothedSuccess(h, 120, 100), 1.0);
  // The window of 100 would still see the older ones with a window of 130.
  EXPECT_NEAR(SmoothedSuccess(h, 120, 130), 120.0 / 130, 1e-12);
}

TEST(TrainingSuccess, EpisodesWithoutAgentsAreLeftOutButFillTheWindow) {
  std::deque<proto::EpisodeMetrics> h = {Episode(4, 4), Episode(0, 0), Episode(4, 0)};
  // The window of 2 holds an empty episode and a failed one: 0, not NaN and not 0.5.
  EXPECT_DOUBLE_EQ(SmoothedSuccess(h, 1, 2), 0.0);
  EXPECT_DOUBLE_EQ(SmoothedSuccess(h, 1, 3), 0.5);
  EXPECT_TRUE(std::isnan(SmoothedSuccess({Episode(0, 0)}, 1, 100)));
  EXPECT_TRUE(std::isnan(SmoothedSuccess({}, 0, 100)));
}

TEST(TrainingSuccess, TheBestCheckpointHasTheHighestSmoothedSuccessTheLaterOfEquals) {
  proto::Checkpoint last;
  struct Step {
    double smoothed;
    bool best;
    int64_t best_iteration;
  };
  const Step steps[] = {{NAN, false, -1}, {0.2, true, 20}, {0.5, true, 30}, {0.3, false, 30},
                        {NAN, false, 30}, {0.5, true, 60}, {0.1, false, 60}};
  int64_t iteration = 10;
  for (const Step& s : steps) {
    proto::Checkpoint ckpt;
    EXPECT_EQ(CarryBestCheckpoint(last, s.smoothed, iteration, &ckpt), s.best) << iteration;
    if (s.best_iteration < 0) {
      EXPECT_FALSE(ckpt.has_best_smoothed_success());
    } else {
      EXPECT_EQ(ckpt.best_smoothed_iteration(), s.best_iteration) << iteration;
    }
    last = ckpt;
    iteration += 10;
  }
  EXPECT_DOUBLE_EQ(last.best_smoothed_success(), 0.5);
}

}  // namespace
}  // namespace copo::learner
