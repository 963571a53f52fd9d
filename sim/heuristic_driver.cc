#include "sim/heuristic_driver.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace copo::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPathStep = 1.0;                    // m between path samples
constexpr double kPathLength = 40.0;                 // m of route ahead that the driver plans over
constexpr double kPlanStep = 2.0;                    // m between the points of a shared plan
constexpr double kEngineAccel = 4 * 800.0 / 1100.0;  // docs/spec.md 1.2, m/s^2 at full throttle

// Below this radius a lane is not followed when its road offers another (see above).
constexpr double kMinTurnRadius = 4.5;

}  // namespace

HeuristicDriver::HeuristicDriver(const MultiAgentEnv& env, HeuristicParams params)
    : p_(params), net_(&env.map().net) {
  // A lane is blocked when a booth stands on its centre line, or when it bends tighter
  // than the car can turn (MetaDrive's U-turn lane 0, radius 1.75 m; the raycast vehicle
  // needs about 3.7 m) while its road has a wider lane.
  lane_blocked_.assign(net_->num_lanes(), 0);
  for (const Lane& lane : net_->lanes()) {
    const bool alone = net_->road(lane.road).lanes.size() == 1;
    if (!alone && lane.shape.is_arc() && lane.shape.radius() < kMinTurnRadius)
      lane_blocked_[lane.id] = 1;
    for (const StaticBox& b : env.map().booths) {
      const Box2 box{b.center, b.heading, b.length / 2, b.width / 2};
      for (double s = 0; s <= lane.shape.length(); s += 1.0) {
        const Box2 probe{lane.shape.Position(s, 0), lane.shape.HeadingAt(s), 0.1, 0.1};
        if (BoxesOverlap(box, probe)) lane_blocked_[lane.id] = 1;
      }
    }
  }
}

bool HeuristicDriver::LaneUsable(const Vehicle& v, int k, int lane) const {
  if (lane_blocked_[lane]) return false;
  if (k + 1 >= static_cast<int>(v.route.size())) return true;
  const LaneShape& sh = net_->lane(lane).shape;
  for (int n : net_->lane(lane).next) {
    const Lane& next = net_->lane(n);
    // A sharp kink into the successor (outer lanes of a narrowing taper) makes the car's
    // corner sweep over the edge: such lanes are left early.
    const double kink = std::fabs(WrapAngle(next.shape.HeadingAt(0) - sh.HeadingAt(sh.length())));
    if (next.road == v.route[k + 1] && kink < Deg(15) && LaneUsable(v, k + 1, n)) return true;
  }
  return false;
}

int HeuristicDriver::ChooseLane(const MultiAgentEnv& env, const Vehicle& v) const {
  const int k = v.route_index;
  const Road& road = net_->road(v.route[k]);
  const int n = static_cast<int>(road.lanes.size());
  // The reference lane may lie off the route (MetaDrive's rule): then the nearest one.
  const int cur = net_->lane(v.ref_lane).road == road.id
                      ? net_->lane(v.ref_lane).index
                      : net_->lane(net_->NearestLaneOfRoad(road.id, v.state.pos).lane).index;
  // A lane change is possible only across a broken line.
  auto crossable = [&](int from, int to) {
    const Lane& a = net_->lane(road.lanes[from]);
    return !IsContinuous(to < from ? a.left : a.right);
  };
  // Is the neighbouring lane free around us (-8 m .. +10 m along it)?
  auto safe = [&](int lane_index) {
    const LaneShape& sh = net_->lane(road.lanes[lane_index]).shape;
    double s0, d0;
    sh.LocalCoordinates(v.state.pos, &s0, &d0);
    for (const Vehicle& o : env.vehicles()) {
      if (o.id == v.id) continue;
      double s, d;
      sh.LocalCoordinates(o.state.pos, &s, &d);
      if (std::fabs(d) < 2.5 && s - s0 > -8 && s - s0 < 10) return false;
    }
    return true;
  };
  std::vector<int> usable;
  for (int i = 0; i < n; ++i)
    if (LaneUsable(v, k, road.lanes[i])) usable.push_back(i);
  if (usable.empty()) return cur;
  if (std::find(usable.begin(), usable.end(), cur) == usable.end()) {
    // Move one lane towards the nearest usable lane.
    int best = usable[0];
    for (int i : usable)
      if (std::abs(i - cur) < std::abs(best - cur)) best = i;
    const int next = cur + (best > cur ? 1 : -1);
    return crossable(cur, next) && safe(next) ? next : cur;
  }
  // MOBIL-style: change when a usable neighbour lane offers a clearly longer free gap.
  double dummy;
  BuildPath(v, road.lanes[cur], kPathLength, &path_);
  const double gap_here = LeaderGap(env, v, path_, &dummy);
  if (gap_here > 30) return cur;
  int best = cur;
  double best_gap = gap_here + p_.lane_change_gain;
  for (int next : {cur - 1, cur + 1}) {
    if (next < 0 || next >= n || !crossable(cur, next)) continue;
    if (std::find(usable.begin(), usable.end(), next) == usable.end() || !safe(next)) continue;
    BuildPath(v, road.lanes[next], kPathLength, &path_);
    const double g = LeaderGap(env, v, path_, &dummy);
    if (g > best_gap) {
      best = next;
      best_gap = g;
    }
  }
  return best;
}

void HeuristicDriver::BuildPath(const Vehicle& v, int lane_id, double length,
                                std::vector<PathPoint>* path) const {
  path->clear();
  int k = v.route_index;
  const Lane* lane = &net_->lane(lane_id);
  double s, d;
  lane->shape.LocalCoordinates(v.state.pos, &s, &d);
  s = std::clamp(s, 0.0, lane->shape.length());
  double travelled = 0;
  while (travelled <= length) {
    if (s > lane->shape.length()) {
      // Continue on a usable successor in the next route road; spread agents over
      // equally good successors by id.
      if (k + 1 >= static_cast<int>(v.route.size())) break;
      std::vector<int> options;
      for (int n : lane->next)
        if (net_->lane(n).road == v.route[k + 1] && LaneUsable(v, k + 1, n)) options.push_back(n);
      if (options.empty()) break;
      const double overshoot = s - lane->shape.length();
      lane = &net_->lane(options[static_cast<size_t>(v.id) % options.size()]);
      ++k;
      double s_new, d_new;
      lane->shape.LocalCoordinates(path->empty() ? v.state.pos : path->back().pos, &s_new, &d_new);
      s = std::max(0.0, s_new) + overshoot;
    }
    path->push_back(
        {lane->shape.Position(s, 0), lane->shape.HeadingAt(s), travelled, lane->shape.Curvature()});
    s += kPathStep;
    travelled += kPathStep;
  }
  (void)d;
}

double HeuristicDriver::LeaderGap(const MultiAgentEnv& env, const Vehicle& self,
                                  const std::vector<PathPoint>& path, double* leader_speed) const {
  const VehicleParams& vp = env.vehicle_params();
  double best = kInf;
  *leader_speed = 0;
  for (const Vehicle& o : env.vehicles()) {
    if (o.id == self.id) continue;
    const Vec2 rel = o.state.pos - self.state.pos;
    if (rel.Dot(rel) > (kPathLength + 5) * (kPathLength + 5)) continue;
    // Only vehicles ahead lead; alongside, the one slightly ahead goes first (zipper merge).
    if (rel.Dot(Heading(self.state.heading)) < 0.5) continue;
    // The first path sample the other vehicle's box covers (with a small margin).
    for (const PathPoint& p : path) {
      if (p.s >= best) break;
      const Vec2 q = (p.pos - o.state.pos).Rotated(-o.state.heading);
      if (std::fabs(q.x) < vp.length / 2 + 0.3 && std::fabs(q.y) < vp.width / 2 + 0.9) {
        best = p.s;
        *leader_speed = o.dead ? 0.0 : o.state.speed * std::cos(o.state.heading - p.heading);
        break;
      }
    }
  }
  return best == kInf ? kInf : std::max(0.0, best - vp.length / 2);
}

void HeuristicDriver::PlanAll(const MultiAgentEnv& env, std::span<const uint8_t> mask) {
  plans_.clear();
  const auto ids = env.agent_ids();
  for (size_t i = 0; i < ids.size(); ++i) {
    const Vehicle* v = env.FindVehicle(ids[i]);
    if (!v) continue;
    Plan plan;
    plan.id = v->id;
    plan.speed = std::max(v->state.speed, 0.0);
    plan.controlled = mask.empty() || mask[i];
    if (plan.controlled) {
      plan.lane = net_->road(v->route[v->route_index]).lanes[ChooseLane(env, *v)];
      BuildPath(*v, plan.lane, kPathLength, &path_);
      for (size_t k = 0; k < path_.size(); k += static_cast<size_t>(kPlanStep / kPathStep))
        plan.points.push_back(path_[k].pos);
    } else {
      // Someone else drives it: assume it keeps going straight for 3 s.
      const double reach = std::max(6.0, 3.0 * plan.speed);
      for (double s = 0; s <= reach; s += kPlanStep)
        plan.points.push_back(v->state.pos + Heading(v->state.heading) * s);
    }
    plans_.push_back(std::move(plan));
  }
  plans_step_ = env.episode_step();
  plans_env_ = &env;
  plans_epoch_ = static_cast<uint64_t>(env.agents_spawned());
}

const HeuristicDriver::Plan* HeuristicDriver::FindPlan(AgentId id) const {
  for (const Plan& p : plans_)
    if (p.id == id) return &p;
  return nullptr;
}

double HeuristicDriver::YieldDistance(const MultiAgentEnv& env, const Vehicle& self,
                                      const Plan& mine) const {
  constexpr double kConflict = 3.0;  // m between centres where two cars would touch
  double best = kInf;
  for (const Plan& other : plans_) {
    if (other.id == self.id || other.points.empty() || mine.points.empty()) continue;
    if ((other.points[0] - mine.points[0]).Norm() > 2 * kPathLength + 10) continue;
    // The first point of our path that comes near theirs.
    int hit_i = -1, hit_j = -1;
    for (int i = 0; i < static_cast<int>(mine.points.size()) && hit_i < 0; ++i)
      for (int j = 0; j < static_cast<int>(other.points.size()); ++j)
        if ((mine.points[i] - other.points[j]).Norm() < kConflict) {
          hit_i = i;
          hit_j = j;
          break;
        }
    if (hit_i < 0) continue;
    // They stand where our path goes: a leader for IDM, not a conflict to negotiate.
    if (hit_j == 0) continue;
    // Our own spot is on their path: we are in the way and must clear it.
    if (hit_i == 0) continue;
    const double s_mine = hit_i * kPlanStep, s_other = hit_j * kPlanStep;
    const double t_mine = s_mine / std::max(mine.speed, 2.0);
    const double t_other = s_other / std::max(other.speed, 2.0);
    const bool give_way =
        t_mine > t_other + 0.3 || (std::fabs(t_mine - t_other) <= 0.3 && self.id > other.id);
    if (give_way) best = std::min(best, s_mine);
  }
  return best;
}

void HeuristicDriver::ActOne(const MultiAgentEnv& env, const Vehicle& v, float* action) {
  const VehicleParams& vp = env.vehicle_params();
  const ScenarioRules& rules = env.map().rules;
  if (plans_env_ != &env || plans_step_ != env.episode_step() ||
      plans_epoch_ != static_cast<uint64_t>(env.agents_spawned()) || !FindPlan(v.id))
    PlanAll(env, {});
  const Plan& plan = *FindPlan(v.id);
  const int lane =
      plan.lane >= 0 ? plan.lane : net_->road(v.route[v.route_index]).lanes[ChooseLane(env, v)];
  BuildPath(v, lane, kPathLength, &path_);
  if (path_.empty()) {
    action[0] = 0;
    action[1] = -1;
    return;
  }

  // Steering: the path's curvature a little ahead (feedforward) plus a Stanley-like
  // correction of heading and lateral error; pure pursuit would cut tight bends.
  const double speed = std::max(v.state.speed, 0.0);
  const PathPoint& here = path_.front();
  // Feedforward from just ahead: looking further unwinds the steering too early at the end
  // of tight bends (the U-turns, radius 3.5 m).
  const PathPoint& ahead =
      path_[std::min(path_.size() - 1, static_cast<size_t>(0.5 + speed * 0.15))];
  const Vec2 offset = (here.pos - v.state.pos).Rotated(-here.heading);
  // In bends tighter than 8 m (MetaDrive's U-turn lanes) the car keeps 0.4 m inside the
  // lane: its body sweeps wider than its centre, and the lanes end by the edge line.
  const double inside = std::fabs(here.curvature) > 1.0 / 8 ? (here.curvature > 0 ? 0.4 : -0.4) : 0;
  const double lateral = std::clamp(offset.y + inside, -1.5, 1.5);  // path left of us: positive
  const double wheelbase = vp.front_axle + vp.rear_axle;
  // The centre moves along heading + slip angle, not along the heading.
  const double beta = std::atan(vp.rear_axle / wheelbase * std::tan(v.state.steer * vp.max_steer));
  const double heading_error = WrapAngle(here.heading - v.state.heading - beta);
  const double delta = std::atan(wheelbase * ahead.curvature) + heading_error +
                       std::atan(2.0 * lateral / (speed + 1.0));
  action[0] = static_cast<float>(std::clamp(delta / vp.max_steer, -1.0, 1.0));

  // Desired speed: bends ahead, the toll stop, and the route's end.
  const bool toll_pending = v.toll_steps < rules.toll_min_steps;
  double v_des = p_.max_speed;
  int k = v.route_index;
  for (const PathPoint& p : path_) {
    double limit = p.curvature != 0 ? std::sqrt(p_.lateral_accel / std::fabs(p.curvature)) : kInf;
    (void)k;
    v_des = std::min(v_des, std::sqrt(limit * limit + 2 * p_.idm_decel * 0.5 * p.s));
  }
  if (!rules.toll_roads.empty() && toll_pending) {
    // Slow to the toll speed before the block, and stop before leaving it too early.
    for (const PathPoint& p : path_) {
      std::vector<LanePoint> here;
      net_->LanesAt(p.pos, &here);
      bool in_toll = false;
      for (const LanePoint& lp : here)
        for (int r : rules.toll_roads) in_toll |= net_->lane(lp.lane).road == r;
      if (in_toll) {
        v_des = std::min(v_des,
                         std::sqrt(p_.toll_speed * p_.toll_speed + 2 * p_.idm_decel * 0.5 * p.s));
      } else if (p.s > 0 && v_des <= p_.toll_speed + 1e-9) {
        // Past the block: stop there until the toll time is served.
        const double room = std::max(0.0, p.s - vp.length / 2 - 0.5);
        v_des = std::min(v_des, std::sqrt(2 * p_.idm_decel * 0.5 * room));
        break;
      }
    }
  }

  // IDM towards the leader on the path, or a virtual stopped leader when yielding or
  // when the lane ends before the car could change out of it.
  double leader_speed = 0;
  double gap = LeaderGap(env, v, path_, &leader_speed);
  if (!LaneUsable(v, v.route_index, lane)) {
    const LaneShape& sh = net_->lane(lane).shape;
    double s, d;
    sh.LocalCoordinates(v.state.pos, &s, &d);
    gap = std::min(gap, std::max(0.0, sh.length() - s - vp.length / 2 - 1.0));
  }
  int& waited = stopped_steps_[v.id];
  waited = v.state.speed < 0.1 ? waited + 1 : 0;
  // A car that has stood for 4 s stops giving way (a deadlock breaker); its IDM leader and
  // the emergency stop still hold it back from real obstacles.
  const double yield_at = waited < 40 ? YieldDistance(env, v, plan) : kInf;
  const bool yielding = yield_at < kInf;
  if (yielding) {
    // Stop short of the conflict point.
    gap = std::min(gap, std::max(0.0, yield_at - vp.length));
    leader_speed = 0;
  }
  decision_ = {lane, v_des, gap, yielding, false};
  const double a = p_.idm_accel, b = p_.idm_decel;
  double accel;
  if (v_des < 0.05) {
    accel = -b;
  } else {
    accel = a * (1 - std::pow(speed / v_des, 4));
  }
  if (gap < kInf) {
    const double s_star =
        p_.idm_min_gap + std::max(0.0, speed * p_.idm_headway +
                                           speed * (speed - leader_speed) / (2 * std::sqrt(a * b)));
    accel -= a * (s_star / std::max(gap, 0.1)) * (s_star / std::max(gap, 0.1));
  }

  // Emergency stop when a lidar hit lies in the corridor of the path just ahead (the path,
  // not the heading: in a tight turn the straight-ahead corridor is not where we go).
  const std::span<const float> ids_obs = env.observations();
  const auto ids = env.agent_ids();
  for (size_t i = 0; i < ids.size(); ++i) {
    if (ids[i] != v.id) continue;
    const float* lidar = ids_obs.data() + i * env.obs_dim() + env.lidar_offset();
    const int beams = env.config().lidar_beams();
    const double reach = vp.length / 2 + p_.emergency_distance + 0.4 * speed;
    for (int k = 0; k < beams && !decision_.emergency; ++k) {
      if (lidar[k] >= 1.0f) continue;
      const double r = lidar[k] * env.lidar_range();
      if (r > reach + vp.width) continue;
      const Vec2 hit =
          v.state.pos + Heading(v.state.heading - 2 * M_PI * k / beams) * r;  // beams run clockwise
      for (const PathPoint& p : path_) {
        if (p.s > reach) break;
        if ((hit - p.pos).Norm() < vp.width / 2 + 0.3 &&
            (hit - v.state.pos).Dot(Heading(p.heading)) > 0) {
          accel = -8.0;
          decision_.emergency = true;
          break;
        }
      }
    }
  }

  // Parking Lot deadlock: two cars nose to nose wait for each other forever. After 5 s the
  // one with the higher id backs up for 1.5 s, if there is room behind it.
  int& reversing = reverse_steps_[v.id];
  if (rules.allow_reverse && reversing == 0 && waited >= 50 && decision_.emergency) {
    for (const Vehicle& o : env.vehicles()) {
      const Vec2 rel = o.state.pos - v.state.pos;
      if (o.id < v.id && !o.dead && rel.Norm() < 8.0 && rel.Dot(Heading(v.state.heading)) > 0)
        reversing = 15;
    }
  }
  if (reversing > 0) {
    --reversing;
    waited = 0;
    double rear = kInf;
    for (size_t i = 0; i < ids.size(); ++i) {
      if (ids[i] != v.id) continue;
      const float* lidar = ids_obs.data() + i * env.obs_dim() + env.lidar_offset();
      const int beams = env.config().lidar_beams();
      for (int k = beams * 5 / 12; k <= beams * 7 / 12; ++k)
        rear = std::min(rear, lidar[k] * env.lidar_range());
    }
    action[0] = 0;
    action[1] = rear > vp.length / 2 + 2.0 ? -0.5f : 0.0f;
    return;
  }

  const double resist = 0.15 + 0.0004 * speed * speed;
  double throttle = accel >= 0 ? (accel + resist) / kEngineAccel : accel / vp.max_brake_decel;
  // Braking at a standstill would reverse where reversing is allowed: just stand.
  if (throttle < 0 && v.state.speed < 0.3 && rules.allow_reverse) throttle = 0;
  action[1] = static_cast<float>(std::clamp(throttle, -1.0, 1.0));
}

void HeuristicDriver::Act(const MultiAgentEnv& env, std::span<const uint8_t> mask,
                          std::span<float> actions) {
  PlanAll(env, mask);
  const auto ids = env.agent_ids();
  for (size_t i = 0; i < ids.size(); ++i) {
    if (!mask.empty() && !mask[i]) continue;
    const Vehicle* v = env.FindVehicle(ids[i]);
    if (v) ActOne(env, *v, &actions[2 * i]);
  }
}

}  // namespace copo::sim
