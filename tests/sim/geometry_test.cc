#include "sim/geometry.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/rng.h"

namespace copo::sim {
namespace {

TEST(LaneShape, StraightPositionAndBack) {
  const LaneShape l = LaneShape::Straight({1, 2}, {1, 12});  // pointing +y
  EXPECT_DOUBLE_EQ(l.length(), 10);
  const Vec2 p = l.Position(3, 0.5);  // left of +y is -x
  EXPECT_NEAR(p.x, 0.5, 1e-12);
  EXPECT_NEAR(p.y, 5, 1e-12);
  double s, d;
  l.LocalCoordinates(p, &s, &d);
  EXPECT_NEAR(s, 3, 1e-12);
  EXPECT_NEAR(d, 0.5, 1e-12);
  EXPECT_NEAR(l.HeadingAt(4), M_PI / 2, 1e-12);
}

TEST(LaneShape, CounterClockwiseArc) {
  // Quarter circle of radius 10 from (10, 0) to (0, 10); left is towards the centre.
  const LaneShape l = LaneShape::Arc({0, 0}, 10, 0, M_PI / 2);
  EXPECT_NEAR(l.length(), 5 * M_PI, 1e-12);
  const Vec2 mid = l.Position(l.length() / 2, 0);
  EXPECT_NEAR(mid.x, 10 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(mid.y, 10 / std::sqrt(2.0), 1e-12);
  const Vec2 inner = l.Position(0, 1);
  EXPECT_NEAR(inner.x, 9, 1e-12);
  EXPECT_NEAR(inner.y, 0, 1e-12);
  EXPECT_NEAR(l.HeadingAt(0), M_PI / 2, 1e-12);
  EXPECT_NEAR(l.HeadingAt(l.length()), M_PI, 1e-12);
  EXPECT_NEAR(l.Curvature(), 0.1, 1e-12);
}

TEST(LaneShape, ClockwiseArc) {
  // From (0, 10) heading east, turning right around the origin; left is outward.
  const LaneShape l = LaneShape::Arc({0, 0}, 10, M_PI / 2, -M_PI / 2);
  EXPECT_NEAR(l.HeadingAt(0), 0, 1e-12);
  const Vec2 outer = l.Position(0, 1);
  EXPECT_NEAR(outer.x, 0, 1e-12);
  EXPECT_NEAR(outer.y, 11, 1e-12);
  const Vec2 end = l.end();
  EXPECT_NEAR(end.x, 10, 1e-12);
  EXPECT_NEAR(end.y, 0, 1e-12);
  EXPECT_NEAR(l.Curvature(), -0.1, 1e-12);
}

TEST(LaneShape, RoundTripOnRandomPoints) {
  Rng rng(7);
  const LaneShape lanes[] = {
      LaneShape::Straight({-3, 4}, {20, -7}),
      LaneShape::Arc({5, 5}, 13.5, 0.3, 1.7),
      LaneShape::Arc({-2, 1}, 10, 2.5, -2.2),
  };
  for (const LaneShape& l : lanes) {
    for (int i = 0; i < 200; ++i) {
      const double s = rng.Uniform(0, l.length());
      const double d = rng.Uniform(-1.75, 1.75);
      double s2, d2;
      l.LocalCoordinates(l.Position(s, d), &s2, &d2);
      EXPECT_NEAR(s2, s, 1e-9);
      EXPECT_NEAR(d2, d, 1e-9);
    }
  }
}

TEST(LaneShape, ArcPointsBeforeStartHaveNegativeS) {
  const LaneShape l = LaneShape::Arc({0, 0}, 10, 0, M_PI / 2);
  double s, d;
  l.LocalCoordinates(Vec2{10, -1}, &s, &d);  // just before the start, going ccw
  EXPECT_LT(s, 0);
  EXPECT_NEAR(s, -10 * std::atan2(1, 10), 1e-9);
}

TEST(Angles, WrapAngle) {
  EXPECT_NEAR(WrapAngle(3 * M_PI / 2), -M_PI / 2, 1e-12);
  EXPECT_NEAR(WrapAngle(-3 * M_PI / 2), M_PI / 2, 1e-12);
  EXPECT_NEAR(WrapAngle(M_PI), M_PI, 1e-12);
}

}  // namespace
}  // namespace copo::sim
