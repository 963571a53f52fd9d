#include "sim/lidar.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace copo::sim {
namespace {

constexpr double kRange = 40;

std::vector<float> Cast(Vec2 origin, double heading, const std::vector<Box2>& boxes,
                        int beams = 72) {
  std::vector<float> out(beams);
  CastLidar(origin, heading, kRange, boxes, out);
  return out;
}

TEST(Lidar, NothingInRangeGivesOne) {
  const auto out = Cast({0, 0}, 0, {Box2{{100, 0}, 0, 2, 1}});
  for (float v : out) EXPECT_EQ(v, 1.0f);
}

TEST(Lidar, BoxStraightAhead) {
  // A 4 x 2 m box whose near face is 10 m ahead.
  const auto out = Cast({0, 0}, 0, {Box2{{12, 0}, 0, 2, 1}});
  EXPECT_NEAR(out[0], 10 / kRange, 1e-6);
  // Beam 1 (5 deg) hits the face at x = 10 too: distance 10 / cos(5 deg).
  EXPECT_NEAR(out[1], 10 / std::cos(5 * M_PI / 180) / kRange, 1e-6);
  // Beam 2 (10 deg) reaches y = 10 tan(10 deg) = 1.76 > 1 at x = 10 and passes the box.
  EXPECT_EQ(out[2], 1.0f);
  EXPECT_EQ(out[18], 1.0f);
  EXPECT_EQ(out[36], 1.0f);
}

TEST(Lidar, BoxAtKnownBearingWithRotatedEgo) {
  // Ego at (5, 5) facing +y; box to its left (world -x) 7 m away. Beams run clockwise as
  // MetaDrive's do, so the left is beam 54 (270 deg clockwise) and the right beam 18.
  const auto out = Cast({5, 5}, M_PI / 2, {Box2{{-3, 5}, M_PI / 2, 2.25, 1.0}});
  // The box's long side is along y, so its face towards the ego is at x = -3 + 1 = -2.
  EXPECT_NEAR(out[54], 7 / kRange, 1e-6);
  EXPECT_EQ(out[18], 1.0f);
}

TEST(Lidar, Beam18SeesACarOnTheRight) {
  // MetaDrive's beam 18 points to the vehicle's right: a car 6 m to the right of an ego
  // facing +x (right is -y here) reads (6 - 0.926) / 40 on beam 18 and nothing on 54.
  const auto out = Cast({0, 0}, 0, {Box2{{0, -6}, 0, 2.2575, 0.926}});
  EXPECT_NEAR(out[18], (6 - 0.926) / kRange, 1e-6);
  EXPECT_EQ(out[54], 1.0f);
}

TEST(Lidar, NearestOfTwoBoxesWinsAndSkipIgnoresOwnBox) {
  const std::vector<Box2> boxes = {Box2{{0, 0}, 0, 2.25, 0.93}, Box2{{20, 0}, 0, 1, 1},
                                   Box2{{8, 0}, 0, 1, 1}};
  std::vector<float> out(72);
  CastLidar({0, 0}, 0, kRange, boxes, out, /*skip=*/0);
  EXPECT_NEAR(out[0], 7 / kRange, 1e-6);
  CastLidar({0, 0}, 0, kRange, boxes, out);  // inside our own box: everything at 0
  EXPECT_EQ(out[0], 0.0f);
  EXPECT_EQ(out[40], 0.0f);
}

TEST(Lidar, BoxBehindAcrossTheWrap) {
  // A box straddling the beam at 180 deg, and one 5 deg to the right (clockwise: beam 1).
  const auto out = Cast(
      {0, 0}, 0, {Box2{{-6, 0}, 0, 1, 1}, Box2{{15, -15 * std::tan(5 * M_PI / 180)}, 0, 0.5, 0.5}});
  EXPECT_NEAR(out[36], 5 / kRange, 1e-6);
  EXPECT_LT(out[1], 1.0f);
  EXPECT_EQ(out[2], 1.0f);
  EXPECT_EQ(out[71], 1.0f);
}

TEST(Lidar, AgreesWithBruteForceRayTests) {
  std::vector<Box2> boxes;
  for (int i = 0; i < 30; ++i)
    boxes.push_back(
        {{std::cos(i * 1.3) * (5 + i), std::sin(i * 0.7) * (4 + i)}, i * 0.4, 2.25, 0.93});
  const Vec2 origin{0.5, -0.3};
  const double heading = 0.77;
  const auto out = Cast(origin, heading, boxes);
  for (int k = 0; k < 72; ++k) {
    double best = kRange;
    for (const Box2& b : boxes) {
      const double t = RayBoxDistance(origin, Heading(heading - k * M_PI / 36), b);
      if (t >= 0) best = std::min(best, t);
    }
    EXPECT_NEAR(out[k], std::min(best, kRange) / kRange, 1e-6) << "beam " << k;
  }
}

TEST(Boxes, OverlapBySeparatingAxes) {
  const Box2 a{{0, 0}, 0, 2, 1};
  EXPECT_TRUE(BoxesOverlap(a, Box2{{3.9, 0}, 0, 2, 1}));
  EXPECT_FALSE(BoxesOverlap(a, Box2{{4.1, 0}, 0, 2, 1}));
  // Rotated 45 deg: its corner reaches 2 * sqrt(2) ~ 2.83 from its centre along x.
  EXPECT_TRUE(BoxesOverlap(a, Box2{{4.7, 0}, M_PI / 4, 2, 2}));
  EXPECT_FALSE(BoxesOverlap(a, Box2{{4.9, 0}, M_PI / 4, 2, 2}));
}

}  // namespace
}  // namespace copo::sim
