#include "sim/lidar.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace copo::sim {
namespace {

// atan2 to within 1e-5 rad (a minimax polynomial on [0, 1] and octant folding): the beam
// interval of a box only needs to be conservative, so it is widened by kAngleSlack and
// every beam inside is then tested exactly. std::atan2 was a fifth of the Tollgate's step.
constexpr double kAngleSlack = 1e-3;
double FastAtan2(double y, double x) {
  const double ax = std::fabs(x), ay = std::fabs(y);
  const double mx = std::max(ax, ay), mn = std::min(ax, ay);
  if (mx == 0) return 0;
  const double a = mn / mx, s = a * a;
  double r =
      ((((-0.0134804 * s + 0.0574773) * s - 0.1212390) * s + 0.1956359) * s - 0.3329946) * s * a +
      0.9999956 * a;
  if (ay > ax) r = M_PI / 2 - r;
  if (x < 0) r = M_PI - r;
  return y < 0 ? -r : r;
}

// Python's float %: the result takes the sign of the divisor (-1e-20 % 360 is 360.0).
double PythonMod(double x, double m) {
  double r = std::fmod(x, m);
  if (r != 0 && (r < 0) != (m < 0)) r += m;
  return r;
}

}  // namespace

double BoxDistance(Vec2 p, const Box2& box) {
  const Vec2 local = (p - box.center).Rotated(-box.heading);
  return std::hypot(std::max(std::fabs(local.x) - box.half_length, 0.0),
                    std::max(std::fabs(local.y) - box.half_width, 0.0));
}

void LidarDetectorMask(Vec2 origin, double heading, double range, double half_span,
                       MaskCandidates candidates, std::span<const Box2> objects,
                       std::span<uint8_t> mask, int skip) {
  const int beams = static_cast<int>(mask.size());
  std::fill(mask.begin(), mask.end(), 0);
  const double delta = 360.0 / beams;  // Lidar.angle_delta, degrees
  const double half2 = half_span * half_span;
  const double reach = range + 2 * half_span;
  // numpy's mask[a : b + 1] = True, which clips b to the array.
  auto open = [&](int a, int b) {
    for (int k = std::max(a, 0); k <= std::min(b, beams - 1); ++k) mask[k] = 1;
  };
  for (int i = 0; i < static_cast<int>(objects.size()); ++i) {
    if (i == skip) continue;
    const Box2& box = objects[i];
    const Vec2 to = box.center - origin;
    const double dist2 = to.Dot(to);
    const double box_reach = range + box.half_length + box.half_width;
    const bool near = candidates == MaskCandidates::kBroadPhase
                          ? dist2 <= box_reach * box_reach && BoxDistance(origin, box) <= range
                          : dist2 <= reach * reach;
    if (!near) continue;
    if (dist2 < half2) {
      open(0, beams - 1);
      return;
    }
    const double span = std::asin(std::sqrt(half2 / dist2));
    // MetaDrive's frame is this one mirrored (y and headings negated), and its beam k looks
    // k x delta from the heading there: the object's angle from the heading in that frame is
    // atan2(-y, x) - (-heading). _mark_this_range: both ends mod 360, floor the low end's
    // index and ceil the high end's, inclusive, wrapping past 360.
    const double rel = std::atan2(-to.y, to.x) + heading;
    const double lo = PythonMod((rel - span) * (180.0 / M_PI), 360);
    const double hi = PythonMod((rel + span) * (180.0 / M_PI), 360);
    const int lo_index = static_cast<int>(std::floor(lo / delta));
    const int hi_index = static_cast<int>(std::ceil(hi / delta));
    if (hi < lo) {
      open(lo_index, beams - 1);
      open(0, hi_index);
    } else {
      open(lo_index, hi_index);
    }
  }
}

double RayBoxDistance(Vec2 origin, Vec2 dir, const Box2& box) {
  // Into the box frame, then the slab test on both axes.
  const Vec2 o = (origin - box.center).Rotated(-box.heading);
  const Vec2 d = dir.Rotated(-box.heading);
  double t_enter = -1e30, t_exit = 1e30;
  const double half[2] = {box.half_length, box.half_width};
  const double oo[2] = {o.x, o.y};
  const double dd[2] = {d.x, d.y};
  for (int axis = 0; axis < 2; ++axis) {
    if (std::fabs(dd[axis]) < 1e-12) {
      if (std::fabs(oo[axis]) > half[axis]) return -1;
      continue;
    }
    double t1 = (-half[axis] - oo[axis]) / dd[axis];
    double t2 = (half[axis] - oo[axis]) / dd[axis];
    if (t1 > t2) std::swap(t1, t2);
    t_enter = std::max(t_enter, t1);
    t_exit = std::min(t_exit, t2);
  }
  if (t_enter > t_exit || t_exit < 0) return -1;
  return std::max(t_enter, 0.0);
}

void CastLidar(Vec2 origin, double heading, double range, std::span<const Box2> boxes,
               std::span<float> out, int skip) {
  const int beams = static_cast<int>(out.size());
  const double step = 2 * M_PI / beams;
  std::fill(out.begin(), out.end(), 1.0f);
  // Beam directions by rotating one step at a time from the heading: no trig per beam.
  thread_local std::vector<Vec2> dirs;
  dirs.resize(beams);
  const Vec2 rot = Heading(step);
  dirs[0] = Heading(heading);
  for (int k = 1; k < beams; ++k)
    dirs[k] = {dirs[k - 1].x * rot.x - dirs[k - 1].y * rot.y,
               dirs[k - 1].x * rot.y + dirs[k - 1].y * rot.x};
  for (int b = 0; b < static_cast<int>(boxes.size()); ++b) {
    if (b == skip) continue;
    const Box2& box = boxes[b];
    const Vec2 to = box.center - origin;
    const double reach = range + box.half_length + box.half_width;
    const double dist2 = to.Dot(to);
    if (dist2 > reach * reach) continue;
    const Vec2 axis = Heading(box.heading);
    // The ray origin in the box frame.
    const double ox = -(to.x * axis.x + to.y * axis.y);
    const double oy = -(-to.x * axis.y + to.y * axis.x);
    const bool inside = std::fabs(ox) <= box.half_length && std::fabs(oy) <= box.half_width;
    int k_lo = 0, k_hi = beams - 1;
    if (!inside) {
      // Angular interval of the corners around the direction to the box centre.
      const double centre_angle = FastAtan2(to.y, to.x);
      const Vec2 ax = axis * box.half_length;
      const Vec2 ay = Vec2{-axis.y, axis.x} * box.half_width;
      double lo = 0, hi = 0;
      const Vec2 corners[4] = {to + ax + ay, to + ax - ay, to - ax + ay, to - ax - ay};
      for (const Vec2& c : corners) {
        const double off = WrapAngle(FastAtan2(c.y, c.x) - centre_angle);
        lo = std::min(lo, off);
        hi = std::max(hi, off);
      }
      lo -= kAngleSlack;
      hi += kAngleSlack;
      if (hi - lo < M_PI) {
        const double rel = WrapAngle(centre_angle - heading);
        k_lo = static_cast<int>(std::ceil((rel + lo) / step));
        k_hi = static_cast<int>(std::floor((rel + hi) / step));
      }
    }
    for (int k = k_lo; k <= k_hi; ++k) {
      const int beam = ((k % beams) + beams) % beams;
      const Vec2 d = dirs[beam];
      // Slab test in the box frame (see RayBoxDistance).
      const double dx = d.x * axis.x + d.y * axis.y;
      const double dy = -d.x * axis.y + d.y * axis.x;
      double t_enter = 0, t_exit = range;
      bool hit = true;
      const double o2[2] = {ox, oy}, d2[2] = {dx, dy}, h2[2] = {box.half_length, box.half_width};
      for (int a = 0; a < 2 && hit; ++a) {
        if (std::fabs(d2[a]) < 1e-12) {
          hit = std::fabs(o2[a]) <= h2[a];
          continue;
        }
        double t1 = (-h2[a] - o2[a]) / d2[a], t2 = (h2[a] - o2[a]) / d2[a];
        if (t1 > t2) std::swap(t1, t2);
        t_enter = std::max(t_enter, t1);
        t_exit = std::min(t_exit, t2);
        hit = t_enter <= t_exit;
      }
      if (hit && t_enter < range)
        out[beam] = std::min(out[beam], static_cast<float>(t_enter / range));
    }
  }
  // Cast counter-clockwise above; beam k clockwise is beam (beams - k) counter-clockwise.
  std::reverse(out.begin() + 1, out.end());
}

void BoxGrid::Build(std::vector<Box2> boxes, double cell) {
  boxes_ = std::move(boxes);
  cell_ = cell;
  double x1 = 0, y1 = 0;
  x0_ = y0_ = 0;
  for (size_t i = 0; i < boxes_.size(); ++i) {
    const Box2& b = boxes_[i];
    const double r = b.half_length + b.half_width;
    if (i == 0) {
      x0_ = x1 = b.center.x;
      y0_ = y1 = b.center.y;
    }
    x0_ = std::min(x0_, b.center.x - r);
    y0_ = std::min(y0_, b.center.y - r);
    x1 = std::max(x1, b.center.x + r);
    y1 = std::max(y1, b.center.y + r);
  }
  nx_ = static_cast<int>((x1 - x0_) / cell_) + 1;
  ny_ = static_cast<int>((y1 - y0_) / cell_) + 1;
  cells_.assign(static_cast<size_t>(nx_) * ny_, {});
  for (size_t i = 0; i < boxes_.size(); ++i) {
    const Box2& b = boxes_[i];
    const double r = b.half_length + b.half_width;
    const int cx0 = static_cast<int>((b.center.x - r - x0_) / cell_);
    const int cx1 = static_cast<int>((b.center.x + r - x0_) / cell_);
    const int cy0 = static_cast<int>((b.center.y - r - y0_) / cell_);
    const int cy1 = static_cast<int>((b.center.y + r - y0_) / cell_);
    for (int cy = cy0; cy <= cy1; ++cy)
      for (int cx = cx0; cx <= cx1; ++cx)
        cells_[static_cast<size_t>(cy) * nx_ + cx].push_back(static_cast<int>(i));
  }
  seen_.assign(boxes_.size(), 0);
  stamp_ = 0;
}

void BoxGrid::Near(Vec2 p, double range, std::vector<Box2>* out) const {
  out->clear();
  if (boxes_.empty()) return;
  if (++stamp_ == 0) {  // wrapped: forget every old mark
    std::fill(seen_.begin(), seen_.end(), 0);
    stamp_ = 1;
  }
  const int cx0 = std::max(0, static_cast<int>(std::floor((p.x - range - x0_) / cell_)));
  const int cx1 = std::min(nx_ - 1, static_cast<int>(std::floor((p.x + range - x0_) / cell_)));
  const int cy0 = std::max(0, static_cast<int>(std::floor((p.y - range - y0_) / cell_)));
  const int cy1 = std::min(ny_ - 1, static_cast<int>(std::floor((p.y + range - y0_) / cell_)));
  for (int cy = cy0; cy <= cy1; ++cy)
    for (int cx = cx0; cx <= cx1; ++cx)
      for (int i : cells_[static_cast<size_t>(cy) * nx_ + cx]) {
        if (seen_[i] == stamp_) continue;
        seen_[i] = stamp_;
        out->push_back(boxes_[i]);
      }
}

bool BoxesOverlap(const Box2& a, const Box2& b) {
  const Vec2 axes[4] = {Heading(a.heading), Heading(a.heading + M_PI / 2), Heading(b.heading),
                        Heading(b.heading + M_PI / 2)};
  const Vec2 d = b.center - a.center;
  for (const Vec2& n : axes) {
    auto radius = [&](const Box2& box) {
      return box.half_length * std::fabs(Heading(box.heading).Dot(n)) +
             box.half_width * std::fabs(Heading(box.heading + M_PI / 2).Dot(n));
    };
    if (std::fabs(d.Dot(n)) > radius(a) + radius(b)) return false;
  }
  return true;
}

}  // namespace copo::sim
