// The Parking Lot against MetaDrive 0.2.5's MultiAgentParkingLotEnv map: every road of
// MAParkingLotMap (component/pgblock/parking_lot.py ParkingLot, t_intersection.py
// TInterSection on a FirstPGBlock) as MetaDrive's own code computes it, converted to this
// simulator's frame (x, -y); its spawn roads, slots, destinations and success zone
// (marl_parking_lot.py ParkingLotSpawnManager, base_vehicle.py arrive_destination).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>
#include <string>
#include <vector>

#include "sim/scenario.h"
#include "tests/sim/test_util.h"

namespace copo::sim {
namespace {

using testing::HoldSpeedThrottle;
using testing::MakeEnv;

constexpr double kTol = 1e-3;
constexpr double kAxisY = 1.75;  // the aisle's centre line, between y = 0 and y = 3.5

Vec2 FromMd(Vec2 p) { return {p.x, -p.y}; }

int RoadOf(const ScenarioMap& map, const std::string& name) {
  for (const Road& r : map.net.roads())
    if (r.name == name) return r.id;
  ADD_FAILURE() << "no road named " << name;
  return -1;
}

const LaneShape& ShapeOf(const ScenarioMap& map, const std::string& name) {
  return map.net.lane(map.net.road(RoadOf(map, name)).lanes[0]).shape;
}

// One row of the table of every road in MetaDrive's frame (lane 0; every road has one).
struct MdRoad {
  const char* md;    // MetaDrive's road, start node -> end node
  const char* name;  // ours
  Vec2 start, end;
  double length;
  bool arc;
  Vec2 center;
  double radius;
  bool clockwise;            // MetaDrive's direction +1: a right bend
  const char *left, *right;  // line codes: - B C S (white line and sidewalk) By Cy
};

// Printed by MetaDrive's geometry code (PGBlock, create_pg_block_utils, NodeRoadNetwork).
// clang-format off
const MdRoad kMdRoads[] = {
    {"> -> >>", "entrance_in", {0, 0}, {10, 0}, 10, false, {0, 0}, 0, false, "Cy", "S"},
    {"->> -> ->", "entrance_out", {10, -3.5}, {0, -3.5}, 10, false, {0, 0}, 0, false, "Cy", "S"},
    {">> -> >>>", "entry_in", {10, 0}, {20, 0}, 10, false, {0, 0}, 0, false, "Cy", "S"},
    {"->>> -> ->>", "entry_out", {20, -3.5}, {10, -3.5}, 10, false, {0, 0}, 0, false, "Cy", "S"},
    {">>> -> 1P0_0_", "aisle_east", {20, 0}, {38.5, 0}, 18.5, false, {0, 0}, 0, false, "B", "-"},
    {">>> -> 1P1_3_", "space1_far_straight", {20, 0}, {30.5, 0}, 10.5, false, {0, 0}, 0, false, "-", "-"},
    {">>> -> 1P2_3_", "space2_far_straight", {20, 0}, {27, 0}, 7, false, {0, 0}, 0, false, "-", "-"},
    {">>> -> 1P3_3_", "space3_far_straight", {20, 0}, {23.5, 0}, 3.5, false, {0, 0}, 0, false, "-", "-"},
    {">>> -> 1P4_4_", "space4_far_bend", {20, 0}, {24, -4}, 6.283, true, {20, -4}, 4, false, "-", "-"},
    {">>> -> 1P5_1_", "space5_near_bend", {20, 0}, {24, 4}, 6.283, true, {20, 4}, 4, true, "-", "S"},
    {">>> -> 1P6_0_", "space6_near_straight", {20, 0}, {23.5, 0}, 3.5, false, {0, 0}, 0, false, "-", "-"},
    {">>> -> 1P7_0_", "space7_near_straight", {20, 0}, {27, 0}, 7, false, {0, 0}, 0, false, "-", "-"},
    {">>> -> 1P8_0_", "space8_near_straight", {20, 0}, {30.5, 0}, 10.5, false, {0, 0}, 0, false, "-", "-"},
    {"-1P0_0_ -> ->>>", "aisle_west", {38.5, -3.5}, {20, -3.5}, 18.5, false, {0, 0}, 0, false, "B", "-"},
    {"-1P0_0_ -> 1P1_1_", "space1_near_bend", {38.5, -3.5}, {34.5, -7.5}, 6.283, true, {38.5, -7.5}, 4, true, "-", "S"},
    {"-1P0_0_ -> 1P2_0_", "space2_near_straight", {38.5, -3.5}, {35, -3.5}, 3.5, false, {0, 0}, 0, false, "-", "-"},
    {"-1P0_0_ -> 1P3_0_", "space3_near_straight", {38.5, -3.5}, {31.5, -3.5}, 7, false, {0, 0}, 0, false, "-", "-"},
    {"-1P0_0_ -> 1P4_0_", "space4_near_straight", {38.5, -3.5}, {28, -3.5}, 10.5, false, {0, 0}, 0, false, "-", "-"},
    {"-1P0_0_ -> 1P5_3_", "space5_far_straight", {38.5, -3.5}, {28, -3.5}, 10.5, false, {0, 0}, 0, false, "-", "-"},
    {"-1P0_0_ -> 1P6_3_", "space6_far_straight", {38.5, -3.5}, {31.5, -3.5}, 7, false, {0, 0}, 0, false, "-", "-"},
    {"-1P0_0_ -> 1P7_3_", "space7_far_straight", {38.5, -3.5}, {35, -3.5}, 3.5, false, {0, 0}, 0, false, "-", "-"},
    {"-1P0_0_ -> 1P8_4_", "space8_far_bend", {38.5, -3.5}, {34.5, 0.5}, 6.283, true, {38.5, 0.5}, 4, false, "-", "-"},
    {"1P0_0_ -> 1P0_1_", "socket_east", {38.5, 0}, {42.5, 0}, 4, false, {0, 0}, 0, false, "By", "S"},
    {"-1P0_1_ -> -1P0_0_", "socket_west", {42.5, -3.5}, {38.5, -3.5}, 4, false, {0, 0}, 0, false, "By", "S"},
    {"1P1_1_ -> 1P1_2_", "space1_in", {34.5, -7.5}, {34.5, -15.5}, 8, false, {0, 0}, 0, false, "C", "S"},
    {"1P1_3_ -> 1P1_4_", "space1_far_bend", {30.5, 0}, {34.5, -4}, 6.283, true, {30.5, -4}, 4, false, "-", "-"},
    {"1P1_4_ -> 1P1_1_", "space1_far_link", {34.5, -4}, {34.5, -7.5}, 3.5, false, {0, 0}, 0, false, "-", "-"},
    {"1P1_5_ -> 1P1_6_", "space1_out", {34.5, -15.5}, {34.5, -7.5}, 8, false, {0, 0}, 0, false, "-", "-"},
    {"1P1_6_ -> 1P1_7_", "space1_exit_near_bend", {34.5, -7.5}, {30.5, -3.5}, 6.283, true, {30.5, -7.5}, 4, true, "-", "-"},
    {"1P1_6_ -> 1P1_8_", "space1_exit_far_link", {34.5, -7.5}, {34.5, -4}, 3.5, false, {0, 0}, 0, false, "-", "-"},
    {"1P1_7_ -> ->>>", "space1_exit_near_straight", {30.5, -3.5}, {20, -3.5}, 10.5, false, {0, 0}, 0, false, "-", "-"},
    {"1P1_8_ -> 1P0_0_", "space1_exit_far_bend", {34.5, -4}, {38.5, 0}, 6.283, true, {38.5, -4}, 4, false, "-", "-"},
    {"1P2_0_ -> 1P2_1_", "space2_near_bend", {35, -3.5}, {31, -7.5}, 6.283, true, {35, -7.5}, 4, true, "-", "-"},
    {"1P2_1_ -> 1P2_2_", "space2_in", {31, -7.5}, {31, -15.5}, 8, false, {0, 0}, 0, false, "C", "-"},
    {"1P2_3_ -> 1P2_4_", "space2_far_bend", {27, 0}, {31, -4}, 6.283, true, {27, -4}, 4, false, "-", "-"},
    {"1P2_4_ -> 1P2_1_", "space2_far_link", {31, -4}, {31, -7.5}, 3.5, false, {0, 0}, 0, false, "-", "-"},
    {"1P2_5_ -> 1P2_6_", "space2_out", {31, -15.5}, {31, -7.5}, 8, false, {0, 0}, 0, false, "-", "-"},
    {"1P2_6_ -> 1P2_7_", "space2_exit_near_bend", {31, -7.5}, {27, -3.5}, 6.283, true, {27, -7.5}, 4, true, "-", "-"},
    {"1P2_6_ -> 1P2_8_", "space2_exit_far_link", {31, -7.5}, {31, -4}, 3.5, false, {0, 0}, 0, false, "-", "-"},
    {"1P2_7_ -> ->>>", "space2_exit_near_straight", {27, -3.5}, {20, -3.5}, 7, false, {0, 0}, 0, false, "-", "-"},
    {"1P2_8_ -> 1P2_9_", "space2_exit_far_bend", {31, -4}, {35, 0}, 6.283, true, {35, -4}, 4, false, "-", "-"},
    {"1P2_9_ -> 1P0_0_", "space2_exit_far_straight", {35, 0}, {38.5, 0}, 3.5, false, {0, 0}, 0, false, "-", "-"},
    {"1P3_0_ -> 1P3_1_", "space3_near_bend", {31.5, -3.5}, {27.5, -7.5}, 6.283, true, {31.5, -7.5}, 4, true, "-", "-"},
    {"1P3_1_ -> 1P3_2_", "space3_in", {27.5, -7.5}, {27.5, -15.5}, 8, false, {0, 0}, 0, false, "C", "-"},
    {"1P3_3_ -> 1P3_4_", "space3_far_bend", {23.5, 0}, {27.5, -4}, 6.283, true, {23.5, -4}, 4, false, "-", "-"},
    {"1P3_4_ -> 1P3_1_", "space3_far_link", {27.5, -4}, {27.5, -7.5}, 3.5, false, {0, 0}, 0, false, "-", "-"},
    {"1P3_5_ -> 1P3_6_", "space3_out", {27.5, -15.5}, {27.5, -7.5}, 8, false, {0, 0}, 0, false, "-", "-"},
    {"1P3_6_ -> 1P3_7_", "space3_exit_near_bend", {27.5, -7.5}, {23.5, -3.5}, 6.283, true, {23.5, -7.5}, 4, true, "-", "-"},
    {"1P3_6_ -> 1P3_8_", "space3_exit_far_link", {27.5, -7.5}, {27.5, -4}, 3.5, false, {0, 0}, 0, false, "-", "-"},
    {"1P3_7_ -> ->>>", "space3_exit_near_straight", {23.5, -3.5}, {20, -3.5}, 3.5, false, {0, 0}, 0, false, "-", "-"},
    {"1P3_8_ -> 1P3_9_", "space3_exit_far_bend", {27.5, -4}, {31.5, 0}, 6.283, true, {31.5, -4}, 4, false, "-", "-"},
    {"1P3_9_ -> 1P0_0_", "space3_exit_far_straight", {31.5, 0}, {38.5, 0}, 7, false, {0, 0}, 0, false, "-", "-"},
    {"1P4_0_ -> 1P4_1_", "space4_near_bend", {28, -3.5}, {24, -7.5}, 6.283, true, {28, -7.5}, 4, true, "-", "-"},
    {"1P4_1_ -> 1P4_2_", "space4_in", {24, -7.5}, {24, -15.5}, 8, false, {0, 0}, 0, false, "C", "-"},
    {"1P4_4_ -> 1P4_1_", "space4_far_link", {24, -4}, {24, -7.5}, 3.5, false, {0, 0}, 0, false, "-", "-"},
    {"1P4_5_ -> 1P4_6_", "space4_out", {24, -15.5}, {24, -7.5}, 8, false, {0, 0}, 0, false, "-", "S"},
    {"1P4_6_ -> ->>>", "space4_exit_near_bend", {24, -7.5}, {20, -3.5}, 6.283, true, {20, -7.5}, 4, true, "-", "S"},
    {"1P4_6_ -> 1P4_8_", "space4_exit_far_link", {24, -7.5}, {24, -4}, 3.5, false, {0, 0}, 0, false, "-", "-"},
    {"1P4_8_ -> 1P4_9_", "space4_exit_far_bend", {24, -4}, {28, 0}, 6.283, true, {28, -4}, 4, false, "-", "-"},
    {"1P4_9_ -> 1P0_0_", "space4_exit_far_straight", {28, 0}, {38.5, 0}, 10.5, false, {0, 0}, 0, false, "-", "-"},
    {"1P5_1_ -> 1P5_2_", "space5_in", {24, 4}, {24, 12}, 8, false, {0, 0}, 0, false, "C", "S"},
    {"1P5_3_ -> 1P5_4_", "space5_far_bend", {28, -3.5}, {24, 0.5}, 6.283, true, {28, 0.5}, 4, false, "-", "-"},
    {"1P5_4_ -> 1P5_1_", "space5_far_link", {24, 0.5}, {24, 4}, 3.5, false, {0, 0}, 0, false, "-", "-"},
    {"1P5_5_ -> 1P5_6_", "space5_out", {24, 12}, {24, 4}, 8, false, {0, 0}, 0, false, "-", "-"},
    {"1P5_6_ -> 1P5_7_", "space5_exit_near_bend", {24, 4}, {28, 0}, 6.283, true, {28, 4}, 4, true, "-", "-"},
    {"1P5_6_ -> 1P5_8_", "space5_exit_far_link", {24, 4}, {24, 0.5}, 3.5, false, {0, 0}, 0, false, "-", "-"},
    {"1P5_7_ -> 1P0_0_", "space5_exit_near_straight", {28, 0}, {38.5, 0}, 10.5, false, {0, 0}, 0, false, "-", "-"},
    {"1P5_8_ -> ->>>", "space5_exit_far_bend", {24, 0.5}, {20, -3.5}, 6.283, true, {20, 0.5}, 4, false, "-", "-"},
    {"1P6_0_ -> 1P6_1_", "space6_near_bend", {23.5, 0}, {27.5, 4}, 6.283, true, {23.5, 4}, 4, true, "-", "-"},
    {"1P6_1_ -> 1P6_2_", "space6_in", {27.5, 4}, {27.5, 12}, 8, false, {0, 0}, 0, false, "C", "-"},
    {"1P6_3_ -> 1P6_4_", "space6_far_bend", {31.5, -3.5}, {27.5, 0.5}, 6.283, true, {31.5, 0.5}, 4, false, "-", "-"},
    {"1P6_4_ -> 1P6_1_", "space6_far_link", {27.5, 0.5}, {27.5, 4}, 3.5, false, {0, 0}, 0, false, "-", "-"},
    {"1P6_5_ -> 1P6_6_", "space6_out", {27.5, 12}, {27.5, 4}, 8, false, {0, 0}, 0, false, "-", "-"},
    {"1P6_6_ -> 1P6_7_", "space6_exit_near_bend", {27.5, 4}, {31.5, 0}, 6.283, true, {31.5, 4}, 4, true, "-", "-"},
    {"1P6_6_ -> 1P6_8_", "space6_exit_far_link", {27.5, 4}, {27.5, 0.5}, 3.5, false, {0, 0}, 0, false, "-", "-"},
    {"1P6_7_ -> 1P0_0_", "space6_exit_near_straight", {31.5, 0}, {38.5, 0}, 7, false, {0, 0}, 0, false, "-", "-"},
    {"1P6_8_ -> 1P6_9_", "space6_exit_far_bend", {27.5, 0.5}, {23.5, -3.5}, 6.283, true, {23.5, 0.5}, 4, false, "-", "-"},
    {"1P6_9_ -> ->>>", "space6_exit_far_straight", {23.5, -3.5}, {20, -3.5}, 3.5, false, {0, 0}, 0, false, "-", "-"},
    {"1P7_0_ -> 1P7_1_", "space7_near_bend", {27, 0}, {31, 4}, 6.283, true, {27, 4}, 4, true, "-", "-"},
    {"1P7_1_ -> 1P7_2_", "space7_in", {31, 4}, {31, 12}, 8, false, {0, 0}, 0, false, "C", "-"},
    {"1P7_3_ -> 1P7_4_", "space7_far_bend", {35, -3.5}, {31, 0.5}, 6.283, true, {35, 0.5}, 4, false, "-", "-"},
    {"1P7_4_ -> 1P7_1_", "space7_far_link", {31, 0.5}, {31, 4}, 3.5, false, {0, 0}, 0, false, "-", "-"},
    {"1P7_5_ -> 1P7_6_", "space7_out", {31, 12}, {31, 4}, 8, false, {0, 0}, 0, false, "-", "-"},
    {"1P7_6_ -> 1P7_7_", "space7_exit_near_bend", {31, 4}, {35, 0}, 6.283, true, {35, 4}, 4, true, "-", "-"},
    {"1P7_6_ -> 1P7_8_", "space7_exit_far_link", {31, 4}, {31, 0.5}, 3.5, false, {0, 0}, 0, false, "-", "-"},
    {"1P7_7_ -> 1P0_0_", "space7_exit_near_straight", {35, 0}, {38.5, 0}, 3.5, false, {0, 0}, 0, false, "-", "-"},
    {"1P7_8_ -> 1P7_9_", "space7_exit_far_bend", {31, 0.5}, {27, -3.5}, 6.283, true, {27, 0.5}, 4, false, "-", "-"},
    {"1P7_9_ -> ->>>", "space7_exit_far_straight", {27, -3.5}, {20, -3.5}, 7, false, {0, 0}, 0, false, "-", "-"},
    {"1P8_0_ -> 1P8_1_", "space8_near_bend", {30.5, 0}, {34.5, 4}, 6.283, true, {30.5, 4}, 4, true, "-", "-"},
    {"1P8_1_ -> 1P8_2_", "space8_in", {34.5, 4}, {34.5, 12}, 8, false, {0, 0}, 0, false, "C", "-"},
    {"1P8_4_ -> 1P8_1_", "space8_far_link", {34.5, 0.5}, {34.5, 4}, 3.5, false, {0, 0}, 0, false, "-", "-"},
    {"1P8_5_ -> 1P8_6_", "space8_out", {34.5, 12}, {34.5, 4}, 8, false, {0, 0}, 0, false, "-", "S"},
    {"1P8_6_ -> 1P0_0_", "space8_exit_near_bend", {34.5, 4}, {38.5, 0}, 6.283, true, {38.5, 4}, 4, true, "-", "S"},
    {"1P8_6_ -> 1P8_8_", "space8_exit_far_link", {34.5, 4}, {34.5, 0.5}, 3.5, false, {0, 0}, 0, false, "-", "-"},
    {"1P8_8_ -> 1P8_9_", "space8_exit_far_bend", {34.5, 0.5}, {30.5, -3.5}, 6.283, true, {30.5, 0.5}, 4, false, "-", "-"},
    {"1P8_9_ -> ->>>", "space8_exit_far_straight", {30.5, -3.5}, {20, -3.5}, 10.5, false, {0, 0}, 0, false, "-", "-"},
    {"1P0_1_ -> 2T2_0_", "t_left", {42.5, 0}, {56, -13.5}, 21.206, true, {42.5, -13.5}, 13.5, false, "-", "-"},
    {"1P0_1_ -> 2T0_0_", "t_right", {42.5, 0}, {52.5, 10}, 15.708, true, {42.5, 10}, 10, true, "-", "S"},
    {"2T0_0_ -> 2T0_1_", "t_south_out", {52.5, 10}, {52.5, 20}, 10, false, {0, 0}, 0, false, "Cy", "S"},
    {"-2T0_1_ -> -2T0_0_", "t_south_in", {56, 20}, {56, 10}, 10, false, {0, 0}, 0, false, "Cy", "S"},
    {"-2T0_0_ -> -1P0_1_", "t_south_left", {56, 10}, {42.5, -3.5}, 21.206, true, {42.5, 10}, 13.5, false, "-", "-"},
    {"-2T0_0_ -> 2T2_0_", "t_south_through", {56, 10}, {56, -13.5}, 23.5, false, {0, 0}, 0, false, "By", "S"},
    {"2T2_0_ -> 2T2_1_", "t_north_out", {56, -13.5}, {56, -23.5}, 10, false, {0, 0}, 0, false, "Cy", "S"},
    {"-2T2_1_ -> -2T2_0_", "t_north_in", {52.5, -23.5}, {52.5, -13.5}, 10, false, {0, 0}, 0, false, "Cy", "S"},
    {"-2T2_0_ -> 2T0_0_", "t_north_through", {52.5, -13.5}, {52.5, 10}, 23.5, false, {0, 0}, 0, false, "-", "-"},
    {"-2T2_0_ -> -1P0_1_", "t_north_right", {52.5, -13.5}, {42.5, -3.5}, 15.708, true, {42.5, -13.5}, 10, true, "-", "S"},
};
// clang-format on

LineType LineOf(const char* code) {
  if (!std::strcmp(code, "B")) return LineType::kBrokenWhite;
  if (!std::strcmp(code, "C") || !std::strcmp(code, "S")) return LineType::kContinuousWhite;
  if (!std::strcmp(code, "By")) return LineType::kBrokenYellow;
  if (!std::strcmp(code, "Cy")) return LineType::kContinuousYellow;
  return LineType::kNone;
}

void ExpectNear(Vec2 a, Vec2 b, const std::string& what) {
  EXPECT_NEAR(a.x, b.x, kTol) << what;
  EXPECT_NEAR(a.y, b.y, kTol) << what;
}

TEST(ParkingLot, EveryRoadIsMetaDrives) {
  auto map = BuildParkingLot();
  const RoadNetwork& net = map->net;
  EXPECT_EQ(net.num_roads(), static_cast<int>(std::size(kMdRoads)));
  std::set<std::string> names;
  for (const MdRoad& md : kMdRoads) {
    SCOPED_TRACE(std::string(md.md) + " = " + md.name);
    names.insert(md.name);
    const int id = RoadOf(*map, md.name);
    ASSERT_GE(id, 0);
    ASSERT_EQ(net.road(id).lanes.size(), 1u);
    const Lane& lane = net.lane(net.road(id).lanes[0]);
    const LaneShape& sh = lane.shape;
    EXPECT_EQ(lane.width, 3.5);
    ExpectNear(sh.start(), FromMd(md.start), "start");
    ExpectNear(sh.end(), FromMd(md.end), "end");
    EXPECT_NEAR(sh.length(), md.length, kTol);
    ASSERT_EQ(sh.is_arc(), md.arc);
    if (md.arc) {
      ExpectNear(sh.center(), FromMd(md.center), "centre");
      EXPECT_NEAR(sh.radius(), md.radius, kTol);
      EXPECT_EQ(sh.sweep() < 0, md.clockwise);  // a right bend either way
      EXPECT_NEAR(std::fabs(sh.sweep()), M_PI / 2, 1e-9);
    }
    EXPECT_EQ(lane.left, LineOf(md.left));
    EXPECT_EQ(lane.right, LineOf(md.right));
    EXPECT_EQ(lane.curb_left, !std::strcmp(md.left, "S"));
    EXPECT_EQ(lane.curb_right, !std::strcmp(md.right, "S"));
  }
  EXPECT_EQ(names.size(), std::size(kMdRoads));  // one road of ours for each of MetaDrive's
}

TEST(ParkingLot, KeyDimensions) {
  auto map = BuildParkingLot();
  // Aisle x 20 .. 38.5 (2 r + 3 w), socket to 42.5.
  EXPECT_NEAR(ShapeOf(*map, "aisle_east").start().x, 20.0, kTol);
  EXPECT_NEAR(ShapeOf(*map, "aisle_east").end().x, 38.5, kTol);
  EXPECT_NEAR(ShapeOf(*map, "aisle_west").start().x, 38.5, kTol);
  EXPECT_NEAR(ShapeOf(*map, "socket_east").end().x, 42.5, kTol);
  // Spaces 1 - 4 at y > 0 (MetaDrive's y < 0), 5 - 8 at y < 0; 5.75 .. 13.75 m off the axis.
  const double xs[] = {34.5, 31, 27.5, 24, 24, 27.5, 31, 34.5};
  ASSERT_EQ(map->spaces.size(), 8u);
  for (int k = 0; k < 8; ++k) {
    SCOPED_TRACE("space " + std::to_string(k + 1));
    const double side = k < 4 ? 1 : -1;
    const std::string name = "space" + std::to_string(k + 1);
    const LaneShape& in = ShapeOf(*map, name + "_in");
    const LaneShape& out = ShapeOf(*map, name + "_out");
    EXPECT_EQ(map->spaces[k].road, RoadOf(*map, name + "_in"));
    EXPECT_EQ(map->spaces[k].spawn_road, RoadOf(*map, name + "_out"));
    EXPECT_NEAR(in.start().x, xs[k], kTol);
    EXPECT_NEAR(in.end().x, xs[k], kTol);
    EXPECT_NEAR(side * (in.start().y - kAxisY), 5.75, kTol);
    EXPECT_NEAR(side * (in.end().y - kAxisY), 13.75, kTol);
    // The out-lane is the same centre line reversed.
    ExpectNear(out.start(), in.end(), "out start");
    ExpectNear(out.end(), in.start(), "out end");
    // Near bend r = 4; far access: bend r = 4, then 3.5 m straight to the mouth.
    EXPECT_NEAR(ShapeOf(*map, name + "_near_bend").radius(), 4.0, kTol);
    EXPECT_NEAR(ShapeOf(*map, name + "_far_bend").radius(), 4.0, kTol);
    EXPECT_NEAR(ShapeOf(*map, name + "_far_link").length(), 3.5, kTol);
    ExpectNear(ShapeOf(*map, name + "_far_link").end(), in.start(), "far link end");
    EXPECT_NEAR(side * (ShapeOf(*map, name + "_far_link").start().y - kAxisY), 2.25, kTol);
  }
  // Continuous white dividers between the spaces, the outer ones with sidewalks.
  std::set<long> dividers;
  for (const ParkingSpace& s : map->spaces)
    for (int id : {s.road, s.spawn_road}) {
      const Lane& l = map->net.lane(map->net.road(id).lanes[0]);
      for (double side : {1.0, -1.0})
        if ((side > 0 ? l.left : l.right) == LineType::kContinuousWhite)
          dividers.insert(std::lround(l.shape.Position(1, side * 1.75).x * 100));
    }
  EXPECT_EQ(dividers, (std::set<long>{2225, 2575, 2925, 3275, 3625}));
  // T-junction: right turn r = 10 to the exit going -y at x = 52.5, left turn r = 13.5 to
  // the one going +y at x = 56; centre (54.25, 1.75); exits 10 m, 11.75 .. 21.75 off-axis.
  EXPECT_NEAR(ShapeOf(*map, "t_right").radius(), 10.0, kTol);
  EXPECT_LT(ShapeOf(*map, "t_right").sweep(), 0);
  EXPECT_NEAR(ShapeOf(*map, "t_left").radius(), 13.5, kTol);
  EXPECT_GT(ShapeOf(*map, "t_left").sweep(), 0);
  EXPECT_NEAR(ShapeOf(*map, "t_north_right").radius(), 10.0, kTol);
  EXPECT_NEAR(ShapeOf(*map, "t_south_left").radius(), 13.5, kTol);
  const double centre_x =
      (ShapeOf(*map, "t_north_through").start().x + ShapeOf(*map, "t_south_through").start().x) / 2;
  EXPECT_NEAR(centre_x, 54.25, kTol);
  EXPECT_NEAR(ShapeOf(*map, "t_south_through").length(), 23.5, kTol);
  for (const char* exit : {"t_south_out", "t_north_out"}) {
    const LaneShape& sh = ShapeOf(*map, exit);
    EXPECT_NEAR(sh.length(), 10.0, kTol) << exit;
    EXPECT_NEAR(std::fabs(sh.start().y - kAxisY), 11.75, kTol) << exit;
    EXPECT_NEAR(std::fabs(sh.end().y - kAxisY), 21.75, kTol) << exit;
  }
  EXPECT_NEAR(ShapeOf(*map, "t_south_out").start().x, 52.5, kTol);
  EXPECT_NEAR(ShapeOf(*map, "t_north_out").start().x, 56.0, kTol);
  // The far side of the box: a white line with a sidewalk at x = 57.75.
  const Lane& far = map->net.lane(map->net.road(RoadOf(*map, "t_south_through")).lanes[0]);
  EXPECT_TRUE(far.curb_right);
  EXPECT_NEAR(far.shape.Position(1, -1.75).x, 57.75, kTol);
}

TEST(ParkingLot, SpawnRoadsSlotsAndDestinations) {
  auto map = BuildParkingLot();
  const RoadNetwork& net = map->net;
  // MetaDrive's order: in_spawn_roads, then the spaces' out-roads 1 - 8; one slot each.
  ASSERT_EQ(map->spawn_roads.size(), 11u);
  EXPECT_EQ(map->SpawnCapacity(), 11);
  const int entry_out = RoadOf(*map, "entry_out"), south_out = RoadOf(*map, "t_south_out"),
            north_out = RoadOf(*map, "t_north_out");
  const std::set<int> exits = {entry_out, south_out, north_out};
  std::set<int> space_in_roads;
  for (const ParkingSpace& s : map->spaces) space_in_roads.insert(s.road);
  struct End {
    const char* in;
    int out;
    Vec2 slot;  // s = 4
  };
  const End ends[] = {{"entry_in", entry_out, {14, 0}},
                      {"t_south_in", south_out, {56, -16}},
                      {"t_north_in", north_out, {52.5, 19.5}}};
  for (int i = 0; i < 3; ++i) {
    const SpawnRoad& sr = map->spawn_roads[i];
    SCOPED_TRACE(ends[i].in);
    EXPECT_EQ(sr.road, RoadOf(*map, ends[i].in));
    EXPECT_EQ(sr.slots_per_lane, 1);
    EXPECT_EQ(sr.space, -1);
    ExpectNear(net.lane(net.road(sr.road).lanes[0]).shape.Position(4, 0), ends[i].slot, "slot");
    EXPECT_EQ(std::set<int>(sr.destinations.begin(), sr.destinations.end()), space_in_roads);
    std::set<int> fallback(sr.fallback_destinations.begin(), sr.fallback_destinations.end());
    std::set<int> others = exits;
    others.erase(ends[i].out);
    EXPECT_EQ(fallback, others);
  }
  // The T in-roads' slots lie 17.75 m off the aisle axis.
  EXPECT_NEAR(-16 - kAxisY, -17.75, kTol);
  EXPECT_NEAR(19.5 - kAxisY, 17.75, kTol);
  for (int k = 0; k < 8; ++k) {
    const SpawnRoad& sr = map->spawn_roads[3 + k];
    SCOPED_TRACE("space " + std::to_string(k + 1));
    EXPECT_EQ(sr.road, map->spaces[k].spawn_road);
    EXPECT_EQ(sr.space, k);
    EXPECT_EQ(sr.slots_per_lane, 1);
    EXPECT_EQ(std::set<int>(sr.destinations.begin(), sr.destinations.end()), exits);
    // In the space, 9.75 m off the axis, facing the aisle.
    const LaneShape& sh = net.lane(net.road(sr.road).lanes[0]).shape;
    const double side = k < 4 ? 1 : -1;
    EXPECT_NEAR(side * (sh.Position(4, 0).y - kAxisY), 9.75, kTol);
    EXPECT_NEAR(Heading(sh.HeadingAt(4)).y, -side, 1e-9);
  }
}

std::vector<std::string> RouteNames(const ScenarioMap& map, const std::string& from,
                                    const std::string& to) {
  std::vector<std::string> names;
  for (int r : map.net.ShortestRoute(RoadOf(map, from), RoadOf(map, to)))
    names.push_back(map.net.road(r).name);
  return names;
}

TEST(ParkingLot, EverySpawnRoadReachesItsDestinations) {
  auto map = BuildParkingLot();
  for (const SpawnRoad& sr : map->spawn_roads) {
    std::vector<int> dests = sr.destinations;
    dests.insert(dests.end(), sr.fallback_destinations.begin(), sr.fallback_destinations.end());
    for (int d : dests)
      EXPECT_FALSE(map->net.ShortestRoute(sr.road, d).empty())
          << map->net.road(sr.road).name << " -> " << map->net.road(d).name;
  }
  // MetaDrive's routes (its road names in the comments).
  using V = std::vector<std::string>;
  // >> >>> 1P1_3_ 1P1_4_ 1P1_1_ 1P1_2_: across the centre line into space 1.
  EXPECT_EQ(
      RouteNames(*map, "entry_in", "space1_in"),
      (V{"entry_in", "space1_far_straight", "space1_far_bend", "space1_far_link", "space1_in"}));
  // >> >>> 1P5_1_ 1P5_2_: a right bend straight off the entry.
  EXPECT_EQ(RouteNames(*map, "entry_in", "space5_in"),
            (V{"entry_in", "space5_near_bend", "space5_in"}));
  EXPECT_EQ(RouteNames(*map, "t_north_in", "space3_in"),
            (V{"t_north_in", "t_north_right", "socket_west", "space3_near_straight",
               "space3_near_bend", "space3_in"}));
  EXPECT_EQ(RouteNames(*map, "t_south_in", "space8_in"),
            (V{"t_south_in", "t_south_left", "socket_west", "space8_far_bend", "space8_far_link",
               "space8_in"}));
  EXPECT_EQ(RouteNames(*map, "space1_out", "t_north_out"),
            (V{"space1_out", "space1_exit_far_link", "space1_exit_far_bend", "socket_east",
               "t_left", "t_north_out"}));
  EXPECT_EQ(RouteNames(*map, "space2_out", "entry_out"),
            (V{"space2_out", "space2_exit_near_bend", "space2_exit_near_straight", "entry_out"}));
  EXPECT_EQ(RouteNames(*map, "space6_out", "entry_out"),
            (V{"space6_out", "space6_exit_far_link", "space6_exit_far_bend",
               "space6_exit_far_straight", "entry_out"}));
  EXPECT_EQ(RouteNames(*map, "t_south_in", "t_north_out"),
            (V{"t_south_in", "t_south_through", "t_north_out"}));
  // The env builds every route at creation.
  EXPECT_NE(MakeEnv("parkinglot"), nullptr);
}

TEST(ParkingLot, RulesAndSuccessThreeMetresIntoTheSpace) {
  auto map = BuildParkingLot();
  EXPECT_TRUE(map->rules.allow_reverse);
  EXPECT_FALSE(map->rules.white_lines_are_limits);
  EXPECT_TRUE(map->rules.yellow_lines_are_limits);
  EXPECT_TRUE(map->rules.off_surface_is_limit);
  for (const ParkingSpace& s : map->spaces) EXPECT_NEAR(map->net.SuccessFromS(s.road), 3.0, 1e-9);

  // arrive_destination: L - 5 < s on the 8 m space lane.
  auto env = MakeEnv("parkinglot", 1, /*respawn=*/false);
  const int space = testing::RoadByName(*env, "space6_in");
  PlacedVehicle p{env->map().net.road(space).lanes[0], 1.0, 0, 1.0, 0, space};
  ASSERT_TRUE(env->ResetWith(1, {&p, 1}).ok());
  const float hold = HoldSpeedThrottle(env->vehicle_params(), 1.0);
  Event e = Event::kNone;
  double s_before = 0;
  for (int t = 0; t < 40 && e == Event::kNone; ++t) {
    s_before = env->vehicles()[0].ref_s;
    const float a[2] = {0, hold};
    e = env->Step(a).info[0].event;
  }
  EXPECT_EQ(e, Event::kSuccess);
  EXPECT_LT(s_before, 3.0);
  EXPECT_GT(s_before, 2.7);
}

// A car leaving space 2 (or 1) drives at an angle to its left from 2 m into the out-lane.
Event DriveAcross(const std::string& space, int steps, bool* hit_curb, double* x) {
  auto env = MakeEnv("parkinglot", 1, /*respawn=*/false);
  const int out = testing::RoadByName(*env, space + "_out");
  PlacedVehicle p{env->map().net.road(out).lanes[0],     2.0, 0, 2.0, 0.8,
                  testing::RoadByName(*env, "entry_out")};
  EXPECT_TRUE(env->ResetWith(1, {&p, 1}).ok());
  const float hold = HoldSpeedThrottle(env->vehicle_params(), 2.0);
  Event e = Event::kNone;
  for (int t = 0; t < steps && e == Event::kNone; ++t) {
    const float a[2] = {0, hold};
    e = env->Step(a).info[0].event;
  }
  *hit_curb = env->vehicles()[0].hit_curb;
  *x = env->vehicles()[0].state.pos.x;
  return e;
}

TEST(ParkingLot, WhiteDividersMayBeCrossedSidewalksMayNot) {
  bool curb;
  double x;
  // From space 2 (x = 31) over the divider at x = 32.75 into space 1.
  EXPECT_EQ(DriveAcross("space2", 15, &curb, &x), Event::kNone);
  EXPECT_GT(x, 32.75);
  // From space 1 towards the lot's edge at x = 36.25: its sidewalk ends the agent.
  EXPECT_EQ(DriveAcross("space1", 30, &curb, &x), Event::kOutOfRoad);
  EXPECT_TRUE(curb);
}

TEST(ParkingLot, ResetGivesEveryArrivalItsOwnSpace) {
  // MetaDrive 0.2.5 (get_parking_space): every road-end car gets a space nobody else is sent
  // to, a car that starts in a space does not hold it (so an arrival may be sent into it);
  // a car from a space drives to an exit. copo's old rule (parking_space_reserve_on_spawn)
  // never sends an arrival into a space a car stands in.
  for (bool reserve : {false, true}) {
    proto::EnvConfig c;
    c.set_scenario("parkinglot");
    c.set_respawn(false);
    c.set_parking_space_reserve_on_spawn(reserve);
    auto created = MultiAgentEnv::Create(c);
    ASSERT_TRUE(created.ok()) << created.status().message();
    MultiAgentEnv& env = *created.value();
    const ScenarioMap& map = env.map();
    const std::set<int> exits = {testing::RoadByName(env, "entry_out"),
                                 testing::RoadByName(env, "t_south_out"),
                                 testing::RoadByName(env, "t_north_out")};
    int into_occupied = 0;
    for (uint64_t seed = 0; seed < 20; ++seed) {
      env.Reset(seed);
      EXPECT_EQ(env.vehicles().size(), 10u);
      std::set<int> started_in, destinations;
      for (const Vehicle& v : env.vehicles()) {
        if (v.spawn_space >= 0) {
          EXPECT_TRUE(started_in.insert(v.spawn_space).second);
        }
      }
      for (const Vehicle& v : env.vehicles()) {
        const SpawnRoad& sr = map.spawn_roads[v.spawn_road];
        if (sr.space >= 0) {
          EXPECT_EQ(v.space, -1);
          EXPECT_TRUE(exits.count(v.destination())) << "seed " << seed;
          continue;
        }
        if (reserve && v.space < 0) {
          // copo's rule: every space held by a car in it or bound for it; another exit.
          EXPECT_TRUE(exits.count(v.destination())) << "seed " << seed;
          continue;
        }
        ASSERT_GE(v.space, 0) << "seed " << seed;  // 3 road ends, 8 spaces: always one
        EXPECT_EQ(v.destination(), map.spaces[v.space].road);
        EXPECT_TRUE(destinations.insert(v.space).second);
        into_occupied += started_in.count(v.space);
      }
    }
    if (reserve)
      EXPECT_EQ(into_occupied, 0);
    else
      EXPECT_GT(into_occupied, 0);
  }
}

}  // namespace
}  // namespace copo::sim
