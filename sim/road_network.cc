#include "sim/road_network.h"

#include <algorithm>
#include <cassert>
#include <limits>
#include <queue>

namespace copo::sim {

int RoadNetwork::AddRoad(int from, int to, const std::string& name,
                         const std::vector<LaneSpec>& lanes) {
  assert(from >= 0 && from < num_nodes_ && to >= 0 && to < num_nodes_ && !lanes.empty());
  Road road;
  road.id = static_cast<int>(roads_.size());
  road.from = from;
  road.to = to;
  road.name = name;
  for (size_t i = 0; i < lanes.size(); ++i) {
    Lane lane;
    lane.id = static_cast<int>(lanes_.size());
    lane.road = road.id;
    lane.index = static_cast<int>(i);
    lane.shape = lanes[i].shape;
    lane.left = lanes[i].left;
    lane.right = lanes[i].right;
    lane.curb_left = lanes[i].curb_left;
    lane.curb_right = lanes[i].curb_right;
    road.lanes.push_back(lane.id);
    lanes_.push_back(lane);
  }
  roads_.push_back(road);
  return road.id;
}

void RoadNetwork::Finalize() {
  out_roads_.assign(num_nodes_, {});
  for (const Road& r : roads_) out_roads_[r.from].push_back(r.id);

  // Successors: a lane leads into a lane of a following road when its end lies on that
  // lane's surface (near its start) with a similar heading.
  for (Lane& a : lanes_) {
    const Vec2 end = a.shape.end();
    const double heading = a.shape.HeadingAt(a.shape.length());
    for (int rid : out_roads_[roads_[a.road].to]) {
      for (int bid : roads_[rid].lanes) {
        const Lane& b = lanes_[bid];
        double s, d;
        b.shape.LocalCoordinates(end, &s, &d);
        const bool near_start = s > -0.5 && s < std::min(4.0, b.shape.length());
        const bool aligned =
            std::fabs(WrapAngle(b.shape.HeadingAt(std::max(s, 0.0)) - heading)) < Deg(30);
        if (near_start && aligned && std::fabs(d) < b.width / 2) a.next.push_back(bid);
      }
    }
  }

  // Bounds and grid: each lane is registered in every cell its sampled surface touches.
  lo_ = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
  hi_ = {-lo_.x, -lo_.y};
  auto sample = [&](const Lane& l, auto&& fn) {
    const int n = std::max(2, static_cast<int>(l.shape.length() / 1.0) + 1);
    for (int i = 0; i <= n; ++i) {
      const double s = l.shape.length() * i / n;
      for (double d : {-l.width / 2, 0.0, l.width / 2}) fn(l.shape.Position(s, d));
    }
  };
  for (const Lane& l : lanes_) {
    sample(l, [&](Vec2 p) {
      lo_ = {std::min(lo_.x, p.x), std::min(lo_.y, p.y)};
      hi_ = {std::max(hi_.x, p.x), std::max(hi_.y, p.y)};
    });
  }
  lo_ = lo_ - Vec2{cell_, cell_};
  hi_ = hi_ + Vec2{cell_, cell_};
  nx_ = static_cast<int>((hi_.x - lo_.x) / cell_) + 1;
  ny_ = static_cast<int>((hi_.y - lo_.y) / cell_) + 1;
  grid_.assign(static_cast<size_t>(nx_) * ny_, {});
  for (const Lane& l : lanes_) {
    sample(l, [&](Vec2 p) {
      // Register in the 3x3 neighbourhood so that sampling gaps never miss a cell.
      const int cx = static_cast<int>((p.x - lo_.x) / cell_);
      const int cy = static_cast<int>((p.y - lo_.y) / cell_);
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy) {
          const int x = cx + dx, y = cy + dy;
          if (x < 0 || y < 0 || x >= nx_ || y >= ny_) continue;
          auto& cell = grid_[static_cast<size_t>(y) * nx_ + x];
          if (cell.empty() || cell.back() != l.id) {
            if (std::find(cell.begin(), cell.end(), l.id) == cell.end()) cell.push_back(l.id);
          }
        }
    });
  }
}

int RoadNetwork::CellOf(double x, double y) const {
  const int cx = static_cast<int>(std::floor((x - lo_.x) / cell_));
  const int cy = static_cast<int>(std::floor((y - lo_.y) / cell_));
  if (cx < 0 || cy < 0 || cx >= nx_ || cy >= ny_) return -1;
  return cy * nx_ + cx;
}

void RoadNetwork::LanesAt(Vec2 p, std::vector<LanePoint>* out) const {
  out->clear();
  const int c = CellOf(p.x, p.y);
  if (c < 0) return;
  for (int id : grid_[c]) {
    const Lane& l = lanes_[id];
    double s, d;
    l.shape.LocalCoordinates(p, &s, &d);
    if (s >= 0 && s <= l.shape.length() && std::fabs(d) <= l.width / 2) out->push_back({id, s, d});
  }
}

bool RoadNetwork::OnSurface(Vec2 p, std::optional<double> heading) const {
  const int c = CellOf(p.x, p.y);
  if (c < 0) return false;
  for (int id : grid_[c]) {
    const Lane& l = lanes_[id];
    double s, d;
    l.shape.LocalCoordinates(p, &s, &d);
    if (s >= -0.05 && s <= l.shape.length() + 0.05 &&
        std::fabs(d) <= l.width / 2 + kSurfaceMargin &&
        (!heading || std::cos(l.shape.HeadingAt(s) - *heading) > 0))
      return true;
  }
  return false;
}

LanePoint RoadNetwork::NearestLaneOfRoad(int road, Vec2 p) const {
  LanePoint best;
  double best_d = std::numeric_limits<double>::max();
  for (int id : roads_[road].lanes) {
    double s, d;
    lanes_[id].shape.LocalCoordinates(p, &s, &d);
    if (std::fabs(d) < best_d) {
      best_d = std::fabs(d);
      best = {id, s, d};
    }
  }
  return best;
}

int RoadNetwork::RoadByName(const std::string& name) const {
  for (const Road& r : roads_)
    if (r.name == name) return r.id;
  return -1;
}

double RoadNetwork::SuccessFromS(int road) const {
  const Road& r = roads_[road];
  return r.success_from_s >= 0 ? r.success_from_s : RoadLength(road) - 5.0;
}

std::vector<int> RoadNetwork::ShortestRoute(int from_road, int to_road) const {
  // Dijkstra over roads; the cost of a road is its length.
  const int n = num_roads();
  std::vector<double> dist(n, std::numeric_limits<double>::max());
  std::vector<int> prev(n, -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  dist[from_road] = RoadLength(from_road);
  queue.push({dist[from_road], from_road});
  while (!queue.empty()) {
    auto [d, r] = queue.top();
    queue.pop();
    if (d > dist[r]) continue;
    if (r == to_road) break;
    for (int next : out_roads_[roads_[r].to]) {
      const double nd = d + RoadLength(next);
      if (nd < dist[next]) {
        dist[next] = nd;
        prev[next] = r;
        queue.push({nd, next});
      }
    }
  }
  if (dist[to_road] == std::numeric_limits<double>::max()) return {};
  std::vector<int> route;
  for (int r = to_road; r != -1; r = prev[r]) route.push_back(r);
  std::reverse(route.begin(), route.end());
  return route;
}

std::vector<LaneSpec> ParallelStraight(Vec2 start, Vec2 end, int n, LineType center,
                                       LineType separator, bool edge_and_curb,
                                       double first_offset) {
  const Vec2 dir = (end - start) * (1.0 / (end - start).Norm());
  const Vec2 right = {dir.y, -dir.x};
  std::vector<LaneSpec> lanes;
  for (int i = 0; i < n; ++i) {
    const Vec2 off = right * (first_offset + i * kLaneWidth);
    LaneSpec spec;
    spec.shape = LaneShape::Straight(start + off, end + off);
    spec.left = i == 0 ? center : separator;
    const bool outer = i == n - 1;
    spec.right = outer ? (edge_and_curb ? LineType::kContinuousWhite : LineType::kNone) : separator;
    spec.curb_right = outer && edge_and_curb;
    lanes.push_back(spec);
  }
  return lanes;
}

std::vector<LaneSpec> ConcentricArcs(Vec2 center, double radius0, double start_angle, double sweep,
                                     int n, LineType center_line, LineType separator, LineType edge,
                                     bool curb) {
  const double step = sweep > 0 ? kLaneWidth : -kLaneWidth;
  std::vector<LaneSpec> lanes;
  for (int i = 0; i < n; ++i) {
    LaneSpec spec;
    spec.shape = LaneShape::Arc(center, radius0 + i * step, start_angle, sweep);
    spec.left = i == 0 ? center_line : separator;
    spec.right = i == n - 1 ? edge : separator;
    spec.curb_right = i == n - 1 && curb;
    lanes.push_back(spec);
  }
  return lanes;
}

}  // namespace copo::sim
