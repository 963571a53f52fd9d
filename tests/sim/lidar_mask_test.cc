// MetaDrive 0.2.5's lidar detector mask (component/vehicle_module/lidar.py:107-170): the
// beams it opens around hand-placed objects, computed here by hand from its formula; that it
// opens every beam that can hit a car, for both worlds' cars; and what it hides of the
// Tollgate's booths, as MetaDrive's lidar sees them (env.lidar_cast_every_beam: the old
// copo lidar, every beam cast).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "sim/lidar.h"
#include "sim/scenario.h"
#include "tests/sim/test_util.h"

namespace copo::sim {
namespace {

constexpr int kBeams = 72;
constexpr double kHalfSpan = (4.51 + 1.852) / 2;  // MetaDrive 0.2.5's DefaultVehicle: 3.181
constexpr double kPgdriveHalfSpan = (4.0 + 1.5) / 2;

std::vector<int> Opened(Vec2 origin, double heading, std::vector<Box2> objects,
                        double half_span = kHalfSpan,
                        MaskCandidates candidates = MaskCandidates::kBroadPhase,
                        double range = 20) {
  std::vector<uint8_t> mask(kBeams);
  LidarDetectorMask(origin, heading, range, half_span, candidates, objects, mask);
  std::vector<int> open;
  for (int k = 0; k < kBeams; ++k)
    if (mask[k]) open.push_back(k);
  return open;
}

Box2 Car(Vec2 c, double heading = 0) { return {c, heading, 4.51 / 2, 1.852 / 2}; }
Box2 Booth(Vec2 c) { return {c, 0, 5, 1.75}; }

TEST(LidarDetectorMask, OpensTheBeamsMetaDriveMarksAroundAnObject) {
  // A car 10 m ahead: span = asin(3.181 / 10) = 18.548 deg; _mark_this_range(-18.548 % 360
  // = 341.452, 18.548) opens floor(341.452 / 5) = 68 .. 71 and 0 .. ceil(18.548 / 5) = 4.
  const std::vector<int> ahead = {0, 1, 2, 3, 4, 68, 69, 70, 71};
  EXPECT_EQ(Opened({0, 0}, 0, {Car({10, 0})}), ahead);
  // 10 m to the left: MetaDrive's angle atan2(-10, 0) = -90 deg, so 251.452 .. 288.548:
  // floor(50.29) = 50 .. ceil(57.71) = 58 (beam 54 looks left, clockwise from the front).
  EXPECT_EQ(Opened({0, 0}, 0, {Car({0, 10})}),
            (std::vector<int>{50, 51, 52, 53, 54, 55, 56, 57, 58}));
  // Facing it (heading 90 deg), it is ahead again, wherever the ego stands.
  EXPECT_EQ(Opened({3, -2}, M_PI / 2, {Car({3, 8})}), ahead);
  // Its box is not what counts, only its centre: turned across the road, the same beams.
  EXPECT_EQ(Opened({0, 0}, 0, {Car({10, 0}, M_PI / 2)}), ahead);
  // Centres nearer than 3.181 m open every beam.
  EXPECT_EQ(Opened({0, 0}, 0, {Car({0, 3.1})}).size(), 72u);
  // A 10 x 3.5 m booth 24 m ahead (its end 19 m away, within the 20 m cylinder) is masked as a
  // car: asin(3.181 / 24) = 7.617 deg, floor(352.383 / 5) = 70 .. ceil(7.617 / 5) = 2, though
  // it spans +-4.2 deg at its near end.
  EXPECT_EQ(Opened({0, 0}, 0, {Booth({24, 0})}), (std::vector<int>{0, 1, 2, 70, 71}));
  // The union over objects; the ego's own box is skipped.
  std::vector<uint8_t> mask(kBeams);
  const std::vector<Box2> two = {Car({0, 0}), Car({10, 0}), Car({0, 10})};
  LidarDetectorMask({0, 0}, 0, 20, kHalfSpan, MaskCandidates::kBroadPhase, two, mask, 0);
  int open = 0;
  for (uint8_t m : mask) open += m;
  EXPECT_EQ(open, 18);
}

TEST(LidarDetectorMask, WhichObjectsCountInEachWorld) {
  // MetaDrive 0.2.5: a body that meets the 20 m cylinder (its near end at 19.9 m); not one
  // whose near end is 20.2 m away, though its centre is 25.2 m off.
  EXPECT_FALSE(Opened({0, 0}, 0, {Booth({24.9, 0})}).empty());
  EXPECT_TRUE(Opened({0, 0}, 0, {Booth({25.2, 0})}).empty());
  // pgdrive of 2021: a centre within 20 + 4 + 1.5 m, whatever the body; its car's spans are
  // narrower: asin(2.75 / 25.2) = 6.265 deg, 70 .. 2 again.
  EXPECT_EQ(
      Opened({0, 0}, 0, {Booth({25.2, 0})}, kPgdriveHalfSpan, MaskCandidates::kCentreDistance),
      (std::vector<int>{0, 1, 2, 70, 71}));
  EXPECT_TRUE(
      Opened({0, 0}, 0, {Booth({25.6, 0})}, kPgdriveHalfSpan, MaskCandidates::kCentreDistance)
          .empty());
}

// Every beam with a hit is opened: true of cars (the mask's half-width asin((L + W) / 2 / d)
// exceeds the asin(half diagonal / d) a car can span), not of booths.
int HitBeamsLeftShut(Vec2 other, double other_heading, double half_length, double half_width,
                     double ego_heading, double half_span, MaskCandidates candidates,
                     int* hit_beams) {
  const double range = 40;
  const std::vector<Box2> boxes = {{{0, 0}, ego_heading, half_length, half_width},
                                   {other, other_heading, half_length, half_width}};
  std::vector<float> out(kBeams);
  std::vector<uint8_t> mask(kBeams);
  CastLidar({0, 0}, ego_heading, range, boxes, out, 0);
  LidarDetectorMask({0, 0}, ego_heading, range, half_span, candidates, boxes, mask, 0);
  int shut = 0;
  for (int k = 0; k < kBeams; ++k) {
    *hit_beams += out[k] < 1;
    shut += out[k] < 1 && !mask[k];
  }
  return shut;
}

TEST(LidarDetectorMask, EveryBeamThatCanHitACarIsCast) {
  struct World {
    double half_length, half_width, half_span;
    MaskCandidates candidates;
  };
  const World worlds[] = {{4.51 / 2, 1.852 / 2, kHalfSpan, MaskCandidates::kBroadPhase},
                          {2.0, 0.75, kPgdriveHalfSpan, MaskCandidates::kCentreDistance}};
  for (const World& w : worlds) {
    int placements = 0, hit_beams = 0, shut = 0;
    for (double x = -43; x <= 43; x += 0.83)
      for (double y = -43; y <= 43; y += 0.79) {
        if (std::hypot(x, y) < 2 * w.half_width) continue;  // the two would overlap
        for (double h : {0.0, 0.4, M_PI / 2, 2.3})
          for (double ego : {0.0, 0.9, -2.0}) {
            ++placements;
            shut += HitBeamsLeftShut({x, y}, h, w.half_length, w.half_width, ego, w.half_span,
                                     w.candidates, &hit_beams);
          }
      }
    EXPECT_EQ(shut, 0);
    EXPECT_GT(hit_beams, placements);  // most placements are seen by several beams
  }
  // The same sweep finds booths left half seen.
  int hit_beams = 0, shut = 0;
  for (double x = -20; x <= 20; x += 1)
    shut +=
        HitBeamsLeftShut({x, 4}, 0, 5, 1.75, 0, kHalfSpan, MaskCandidates::kBroadPhase, &hit_beams);
  EXPECT_GT(shut, 0);
}

std::unique_ptr<MultiAgentEnv> Tollgate(bool every_beam, bool pgdrive_2021 = false) {
  proto::EnvConfig c;
  c.set_scenario("tollgate");
  c.set_num_agents(2);
  c.set_respawn(false);
  c.set_dynamics(proto::EnvConfig::KINEMATIC);
  c.set_lidar_cast_every_beam(every_beam);
  c.set_pgdrive_2021_rules(pgdrive_2021);
  c.set_pgdrive_2021_vehicle(pgdrive_2021);
  auto env = MultiAgentEnv::Create(c);
  EXPECT_TRUE(env.ok()) << env.status().message();
  return env.ok() ? std::move(env.value()) : nullptr;
}

// The first car's lidar (metres, range for no hit) at reset with these cars: each at x on
// the eastbound toll road's lane `lane` (the straight lanes run on from x = 107), facing east.
std::vector<double> LidarAt(MultiAgentEnv& env, std::vector<std::pair<double, int>> cars) {
  const int exit = testing::RoadByName(env, "exit_eb");
  std::vector<PlacedVehicle> placed;
  for (auto [x, lane] : cars)
    placed.push_back({testing::LaneOf(env, "toll_eb", lane), x - 107, 0, 0, 0, exit});
  EXPECT_TRUE(env.ResetWith(1, placed).ok());
  std::vector<double> m(kBeams);
  for (int k = 0; k < kBeams; ++k)
    m[k] = env.observations()[env.lidar_offset() + k] * env.lidar_range();
  return m;
}

TEST(TollgateLidar, TheBoothsBesideACarAreHalfSeen) {
  // A car on open lane 2 (y = -7) at x = 109, between the booths of lanes 1 and 3 (centres
  // (112, -3.5) and (112, -10.5), their near sides 1.75 m off). Their masks, from MetaDrive's
  // formula: d = 4.61 m, asin(3.181 / 4.61) = 43.6 deg about +-49.4 deg: beams 1 - 19 and
  // 53 - 71. The booths also reach 2 m behind the car, where beams 20 - 27 (right) and 45 - 52
  // (left) meet them 1.78 - 2.48 m away; MetaDrive never casts those.
  auto every = Tollgate(true), masked = Tollgate(false);
  const std::vector<double> whole = LidarAt(*every, {{109, 2}});
  const std::vector<double> seen = LidarAt(*masked, {{109, 2}});
  for (int k = 0; k < kBeams; ++k) {
    const bool shut = (k >= 20 && k <= 27) || (k >= 45 && k <= 52);
    SCOPED_TRACE("beam " + std::to_string(k));
    if (shut) {
      EXPECT_LT(whole[k], 2.5);
      EXPECT_EQ(seen[k], 20.0);
    } else {
      EXPECT_NEAR(seen[k], whole[k], 1e-9);
    }
  }
  EXPECT_NEAR(whole[20], 1.777, 0.002);  // 1.75 / cos(10 deg)
  EXPECT_NEAR(whole[27], 2.475, 0.002);  // 1.75 / cos(45 deg)
  EXPECT_NEAR(whole[45], 2.475, 0.002);
  // Another car behind on the right (lane 4, x = 105) opens beams 19 - 29 about itself
  // (MetaDrive's rule for every object): the booth of lane 3, in front of it, is seen there.
  const std::vector<double> with_other = LidarAt(*masked, {{109, 2}, {105, 4}});
  for (int k = 20; k <= 27; ++k) EXPECT_NEAR(with_other[k], whole[k], 1e-9) << "beam " << k;
  EXPECT_EQ(with_other[45], 20.0);
}

// The review's drive: one car alone on each of the four open eastbound toll lanes, at x =
// 92, 93, ..., 117, facing east; the beams that hit a booth when every beam is cast, and
// how many of them MetaDrive leaves uncast (they read 1.0).
struct Drive {
  int booth_beams = 0, uncast = 0, most_at_one_place = 0;
  double nearest_missed = 1e9;
};
Drive DriveTheOpenLanes(bool pgdrive_2021) {
  auto every = Tollgate(true, pgdrive_2021), masked = Tollgate(false, pgdrive_2021);
  Drive d;
  for (int lane : {0, 2, 4, 6})
    for (int x = 92; x <= 117; ++x) {
      const std::vector<double> whole = LidarAt(*every, {{x, lane}});
      const std::vector<double> seen = LidarAt(*masked, {{x, lane}});
      int here = 0;
      for (int k = 0; k < kBeams; ++k) {
        if (whole[k] >= 20) continue;
        ++d.booth_beams;
        if (seen[k] < 20) continue;
        ++here;
        d.nearest_missed = std::min(d.nearest_missed, whole[k]);
      }
      d.uncast += here;
      d.most_at_one_place = std::max(d.most_at_one_place, here);
    }
  std::printf(
      "  %s: %d of %d booth beams uncast (%.1f %%), at most %d at one place, the nearest "
      "%.2f m away\n",
      pgdrive_2021 ? "pgdrive 2021" : "MetaDrive 0.2.5", d.uncast, d.booth_beams,
      100.0 * d.uncast / d.booth_beams, d.most_at_one_place, d.nearest_missed);
  return d;
}

TEST(TollgateLidar, AlongTheOpenLanesAnEighthOfTheBoothBeamsAreNeverCast) {
  // The review counted 410 of 3207 (12.8 %), up to 16 at one place, the nearest 1.8 m off.
  const Drive md = DriveTheOpenLanes(false);
  EXPECT_NEAR(md.booth_beams, 3207, 5);
  EXPECT_NEAR(md.uncast, 410, 3);
  EXPECT_EQ(md.most_at_one_place, 16);
  EXPECT_NEAR(md.nearest_missed, 1.75, 0.01);
  // pgdrive's car of 2021 is smaller (4 x 1.5 m), and so is every booth's mask: a sixth.
  const Drive pg = DriveTheOpenLanes(true);
  EXPECT_EQ(pg.booth_beams, md.booth_beams);
  EXPECT_NEAR(pg.uncast, 558, 3);
  EXPECT_EQ(pg.most_at_one_place, 18);
}

// Cars only: the mask changes no observation in any scenario (the Tollgate's cars stay far
// from the booths over these steps; the next test drives among them).
TEST(LidarDetectorMask, RandomEpisodesObserveTheSameWithAndWithoutIt) {
  for (const std::string& scenario : ScenarioNames()) {
    SCOPED_TRACE(scenario);
    std::unique_ptr<MultiAgentEnv> envs[2];
    for (bool every : {false, true}) {
      proto::EnvConfig c;
      c.set_scenario(scenario);
      c.set_lidar_cast_every_beam(every);
      auto env = MultiAgentEnv::Create(c);
      ASSERT_TRUE(env.ok());
      envs[every] = std::move(env.value());
    }
    Rng rng(7);
    int compared = 0;
    for (auto& env : envs) env->Reset(3);
    for (int t = 0; t < 80 && !envs[0]->done(); ++t) {
      ASSERT_EQ(envs[0]->observations().size(), envs[1]->observations().size());
      for (size_t i = 0; i < envs[0]->observations().size(); ++i)
        ASSERT_EQ(envs[0]->observations()[i], envs[1]->observations()[i]) << "step " << t;
      compared += static_cast<int>(envs[0]->agent_ids().size());
      std::vector<float> actions(2 * envs[0]->agent_ids().size());
      for (float& a : actions) a = static_cast<float>(rng.Uniform(-1, 1));
      for (auto& env : envs) env->Step(actions);
    }
    EXPECT_GT(compared, 500);
  }
}

TEST(TollgateLidar, AmongTheBoothsOnlyBoothsAreHidden) {
  // Twelve cars at 2 m/s in and around the toll block, both ways, with random steering: every
  // beam the mask hides is one whose hit is a booth, never a car.
  std::unique_ptr<MultiAgentEnv> envs[2];
  for (bool every : {false, true}) {
    proto::EnvConfig c;
    c.set_scenario("tollgate");
    c.set_num_agents(12);
    c.set_respawn(false);
    c.set_lidar_cast_every_beam(every);
    auto env = MultiAgentEnv::Create(c);
    ASSERT_TRUE(env.ok());
    envs[every] = std::move(env.value());
  }
  MultiAgentEnv& masked = *envs[0];
  const int east = testing::RoadByName(masked, "exit_eb"),
            west = testing::RoadByName(masked, "entry_wb");
  std::vector<PlacedVehicle> placed;
  // (lane, x): eastbound lanes run from x = 107, westbound ones from x = 117.
  for (auto [lane, x] : std::vector<std::pair<int, double>>{
           {0, 100}, {1, 101}, {2, 104}, {3, 97}, {4, 111}, {6, 114}, {5, 103}, {7, 99}})
    placed.push_back({testing::LaneOf(masked, "toll_eb", lane), x - 107, 0, 2, 0, east});
  for (auto [lane, x] : std::vector<std::pair<int, double>>{{0, 121}, {2, 112}, {4, 109}, {5, 123}})
    placed.push_back({testing::LaneOf(masked, "toll_wb", lane), 117 - x, 0, 2, 0, west});
  for (auto& env : envs) {
    const Status st = env->ResetWith(2, placed);
    ASSERT_TRUE(st.ok()) << st.message();
  }
  std::vector<Box2> booths;
  for (const StaticBox& b : masked.map().booths)
    booths.push_back({b.center, b.heading, b.length / 2, b.width / 2});
  Rng rng(5);
  int hidden = 0;
  for (int t = 0; t < 40 && !masked.done(); ++t) {
    ASSERT_EQ(masked.observations().size(), envs[1]->observations().size());
    for (size_t a = 0; a < masked.agent_ids().size(); ++a) {
      const Vehicle* v = masked.FindVehicle(masked.agent_ids()[a]);
      std::vector<float> booth_only(kBeams);
      CastLidar(v->state.pos, v->state.heading, masked.lidar_range(), booths, booth_only);
      const float* m = masked.observations().data() + a * masked.obs_dim();
      const float* e = envs[1]->observations().data() + a * masked.obs_dim();
      for (int i = 0; i < masked.obs_dim(); ++i) {
        if (m[i] == e[i]) continue;
        const int k = i - masked.lidar_offset();
        ASSERT_TRUE(k >= 0 && k < kBeams) << "only the lidar differs";
        EXPECT_EQ(m[i], 1.0f);
        EXPECT_EQ(e[i], booth_only[k]) << "a hidden beam hits a booth first";
        ++hidden;
      }
    }
    std::vector<float> actions;
    for (size_t a = 0; a < masked.agent_ids().size(); ++a) {
      actions.push_back(static_cast<float>(rng.Uniform(-0.2, 0.2)));
      actions.push_back(0.05f);
    }
    for (auto& env : envs) env->Step(actions);
  }
  EXPECT_GT(hidden, 100);
}

}  // namespace
}  // namespace copo::sim
