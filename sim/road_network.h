// The fixed road network of a scenario: lanes grouped into directed roads between nodes,
// lane lines and curbs, successors, point look-ups and routes. Built once per scenario;
// an episode reset never rebuilds it (STYLE convention 2).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sim/geometry.h"

namespace copo::sim {

enum class LineType : unsigned char {
  kNone,
  kBrokenWhite,
  kContinuousWhite,
  kBrokenYellow,
  kContinuousYellow,
};
inline bool IsContinuous(LineType t) {
  return t == LineType::kContinuousWhite || t == LineType::kContinuousYellow;
}

constexpr double kLaneWidth = 3.5;  // docs/spec.md 1.3
// MetaDrive 0.2.5's sidewalk beside a road edge (component/lane/metadrive_lane.py
// construct_sidewalk): 3 m wide, from 0.6 m outside the edge line.
constexpr double kCurbOffset = 0.6;
constexpr double kCurbWidth = 3.0;
// Its drivable lane surfaces (on_lane, localisation) reach this far beyond a lane's sides
// (SIDEWALK_LINE_DIST in construct_lane_in_block).
constexpr double kSurfaceMargin = 0.6;

struct LaneSpec {
  LaneShape shape;
  LineType left = LineType::kNone;
  LineType right = LineType::kNone;
  bool curb_left = false;
  bool curb_right = false;
};

struct Lane {
  int id = -1;
  int road = -1;
  int index = 0;  // 0 is next to the centre line
  LaneShape shape;
  double width = kLaneWidth;
  LineType left = LineType::kNone, right = LineType::kNone;
  bool curb_left = false, curb_right = false;
  std::vector<int> next;  // lanes of following roads this lane leads into
};

struct Road {
  int id = -1;
  int from = -1, to = -1;  // nodes
  std::string name;
  std::vector<int> lanes;  // lane ids by index
  // Success zone on a destination road starts at this s (default: 5 m before the end).
  double success_from_s = -1;
  // MetaDrive's Road.is_negative_road (road.py:30-31): the name of its end node has a '-'
  // (the return roads its CreateAdverseRoad adds, and a few connectors ending on one).
  bool negative = false;
};

// MetaDrive builds each lane line once (pg_block.py create_in_world): every lane its right
// line; lane 0 of a positive road also its left (the centre line). Every other left line
// is a neighbour's right line, or the positive road's centre line, built from there.
inline bool MetaDriveBuildsLine(const Road& road, const Lane& lane, bool left) {
  return !left || (lane.index == 0 && !road.negative);
}

// Where a lane look-up found a point.
struct LanePoint {
  int lane = -1;
  double s = 0, d = 0;
};

class RoadNetwork {
 public:
  int AddNode() { return num_nodes_++; }
  // Adds a road from `from` to `to`; lanes by index (0 next to the centre line).
  int AddRoad(int from, int to, const std::string& name, const std::vector<LaneSpec>& lanes);
  // Computes successors and the look-up grid. Call once after the last AddRoad.
  void Finalize();

  const Lane& lane(int id) const { return lanes_[id]; }
  const Road& road(int id) const { return roads_[id]; }
  Road& mutable_road(int id) { return roads_[id]; }
  int num_lanes() const { return static_cast<int>(lanes_.size()); }
  int num_roads() const { return static_cast<int>(roads_.size()); }
  int num_nodes() const { return num_nodes_; }
  const std::vector<Lane>& lanes() const { return lanes_; }
  const std::vector<Road>& roads() const { return roads_; }
  const std::vector<int>& roads_from(int node) const { return out_roads_[node]; }
  // The road of that name, or -1.
  int RoadByName(const std::string& name) const;

  // Length of a road: that of its lane 0.
  double RoadLength(int road) const { return lanes_[roads_[road].lanes[0]].shape.length(); }
  double SuccessFromS(int road) const;

  // Every lane whose surface contains p (|d| <= width/2, 0 <= s <= length).
  void LanesAt(Vec2 p, std::vector<LanePoint>* out) const;
  // MetaDrive's on_lane: p lies on some lane's drivable surface, which is wider than the
  // lane by kSurfaceMargin on each side. With a heading, pgdrive's of 2021: only a surface
  // whose lane points within 90 deg of it counts (scene_utils.py ray_localization).
  bool OnSurface(Vec2 p, std::optional<double> heading = std::nullopt) const;
  // The lane of `road` nearest to p laterally, with p's coordinates on it.
  LanePoint NearestLaneOfRoad(int road, Vec2 p) const;

  // Shortest route (by length) of roads from `from_road` to `to_road`, both included.
  // Empty when unreachable.
  std::vector<int> ShortestRoute(int from_road, int to_road) const;

  // Axis-aligned bounds of all lanes (metres).
  void Bounds(Vec2* lo, Vec2* hi) const {
    *lo = lo_;
    *hi = hi_;
  }

 private:
  int CellOf(double x, double y) const;

  int num_nodes_ = 0;
  std::vector<Lane> lanes_;
  std::vector<Road> roads_;
  std::vector<std::vector<int>> out_roads_;
  // Uniform grid of lane ids for point look-ups.
  Vec2 lo_, hi_;
  double cell_ = 8.0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::vector<int>> grid_;
};

// Parallel straight lanes of one road, lane 0 at `first_offset` to the right of the
// line start->end, the others further right. Lines: `center` on lane 0's left, broken
// white separators, `edge` (continuous white, with a curb when `curb`) on the outside.
std::vector<LaneSpec> ParallelStraight(Vec2 start, Vec2 end, int n, LineType center,
                                       LineType separator, bool edge_and_curb,
                                       double first_offset = kLaneWidth / 2);
// Concentric arc lanes: lane 0 on `radius0`, lane i on radius0 + i * width for a left
// (counter-clockwise) bend and radius0 - i * width for a right bend, so that lane 0
// stays next to the centre line (left of the driving direction).
std::vector<LaneSpec> ConcentricArcs(Vec2 center, double radius0, double start_angle, double sweep,
                                     int n, LineType center_line, LineType separator, LineType edge,
                                     bool curb);

}  // namespace copo::sim
