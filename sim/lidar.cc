#include "sim/lidar.h"

#include <algorithm>
#include <cmath>

namespace copo::sim {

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
  for (int b = 0; b < static_cast<int>(boxes.size()); ++b) {
    if (b == skip) continue;
    const Box2& box = boxes[b];
    const Vec2 to = box.center - origin;
    const double reach = range + box.half_length + box.half_width;
    if (to.x * to.x + to.y * to.y > reach * reach) continue;
    // Angular interval of the box's corners around the direction to its centre.
    const double centre_angle = std::atan2(to.y, to.x);
    const Vec2 ax = Heading(box.heading) * box.half_length;
    const Vec2 ay = Heading(box.heading + M_PI / 2) * box.half_width;
    double lo = 0, hi = 0;
    bool inside = true;
    const Vec2 corners[4] = {to + ax + ay, to + ax - ay, to - ax + ay, to - ax - ay};
    for (const Vec2& c : corners) {
      const double off = WrapAngle(std::atan2(c.y, c.x) - centre_angle);
      lo = std::min(lo, off);
      hi = std::max(hi, off);
    }
    // A box around the origin (overlapping the ego vehicle) covers every beam.
    inside = std::fabs(to.Rotated(-box.heading).x) <= box.half_length &&
             std::fabs(to.Rotated(-box.heading).y) <= box.half_width;
    int k_lo, k_hi;
    if (inside || hi - lo >= M_PI) {
      k_lo = 0;
      k_hi = beams - 1;
    } else {
      const double rel = centre_angle - heading;
      k_lo = static_cast<int>(std::ceil((rel + lo) / step));
      k_hi = static_cast<int>(std::floor((rel + hi) / step));
    }
    for (int k = k_lo; k <= k_hi; ++k) {
      const int beam = ((k % beams) + beams) % beams;
      const double t = RayBoxDistance(origin, Heading(heading + beam * step), box);
      if (t >= 0 && t < range) out[beam] = std::min(out[beam], static_cast<float>(t / range));
    }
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
