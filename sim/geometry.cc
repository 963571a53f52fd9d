#include "sim/geometry.h"

namespace copo::sim {

LaneShape LaneShape::Straight(Vec2 start, Vec2 end) {
  LaneShape l;
  l.start_ = start;
  const Vec2 v = end - start;
  l.length_ = v.Norm();
  l.dir_ = v * (1.0 / l.length_);
  return l;
}

LaneShape LaneShape::Arc(Vec2 center, double radius, double start_angle, double sweep) {
  LaneShape l;
  l.is_arc_ = true;
  l.center_ = center;
  l.radius_ = radius;
  l.start_angle_ = start_angle;
  l.sweep_ = sweep;
  l.length_ = radius * std::fabs(sweep);
  return l;
}

LaneShape LaneShape::ArcFrom(Vec2 start, double heading, double radius, double sweep) {
  const double side = sweep > 0 ? M_PI / 2 : -M_PI / 2;  // the centre lies on the turn's side
  return Arc(start + Heading(heading + side) * radius, radius, heading + side + M_PI, sweep);
}

Vec2 LaneShape::Position(double s, double d) const {
  if (!is_arc_) return start_ + dir_ * s + Vec2{-dir_.y, dir_.x} * d;
  const double sign = sweep_ > 0 ? 1.0 : -1.0;
  const double theta = start_angle_ + sign * s / radius_;
  // Left of a counter-clockwise arc points to the centre.
  return center_ + Heading(theta) * (radius_ - sign * d);
}

double LaneShape::HeadingAt(double s) const {
  if (!is_arc_) return std::atan2(dir_.y, dir_.x);
  const double sign = sweep_ > 0 ? 1.0 : -1.0;
  return WrapAngle(start_angle_ + sign * (s / radius_ + M_PI / 2));
}

void LaneShape::LocalCoordinates(Vec2 p, double* s, double* d) const {
  if (!is_arc_) {
    const Vec2 v = p - start_;
    *s = v.Dot(dir_);
    *d = dir_.Cross(v);
    return;
  }
  const double sign = sweep_ > 0 ? 1.0 : -1.0;
  const Vec2 v = p - center_;
  // Angle travelled from the start, measured so that points before the start or after
  // the end come out negative or beyond the sweep rather than wrapping around.
  const double half = std::fabs(sweep_) / 2;
  double along = sign * WrapAngle(std::atan2(v.y, v.x) - start_angle_);
  along = WrapAngle(along - half) + half;
  *s = along * radius_;
  *d = sign * (radius_ - v.Norm());
}

}  // namespace copo::sim
