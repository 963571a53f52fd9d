#include "sim/env.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "common/config/setting_ranges.h"
#include "common/hash.h"
#include "common/strings.h"
#include "sim/collision.h"
#include "sim/lane_surfaces.h"
#include "sim/raycast_vehicle.h"

namespace copo::sim {
namespace {

constexpr int kSubsteps = 5;         // docs/spec.md 1.1
constexpr double kSubstepDt = 0.02;  // s
constexpr double kStepDt = kSubsteps * kSubstepDt;
constexpr double kSlotSpacing = 8.0;  // docs/spec.md 1.5
constexpr double kFirstSlot = 4.0;
constexpr double kLineWidth = 0.075;             // MetaDrive's lane-line ghost boxes
constexpr double kPgdrive2021LineWidth = 0.15;   // pgdrive's Block.LANE_LINE_WIDTH of 2021
constexpr double kLineSegment = 4.0;             // DrivableAreaProperty.LANE_SEGMENT_LENGTH
constexpr double kStripe = 1.5;                  // DrivableAreaProperty.STRIPE_LENGTH
constexpr double kLidarHeight = 1.2;             // Lidar.DEFAULT_HEIGHT
constexpr double kPgdrive2021LidarHeight = 0.5;  // pgdrive's Lidar.DEFAULT_HEIGHT until 2021-08-13
constexpr double kSidewalkPiece = 3.0;           // DrivableAreaProperty.SIDEWALK_LENGTH
constexpr int kNavFeatures = 10;
// MetaDrive 0.2.5's normalisers: (BaseMap.MAX_LANE_NUM 3 + 1) x MAX_LANE_WIDTH 4.5 for the
// side distances; BaseVehicle.MAX_STEERING; NAVI_POINT_DIST; the CURVE block's largest
// radius (60 m) and angle (135 deg) in utils/space.py.
constexpr double kMaxLaneWidth = 4.5;
constexpr double kSideNorm = (3 + 1) * kMaxLaneWidth;
constexpr double kMetaDriveMaxSteering = 60.0;
constexpr double kNaviPointDist = 50.0;
constexpr double kCurveRadiusMax = 60.0;
constexpr double kCurveAngleMaxDeg = 135.0;

float Unit(double x) { return static_cast<float>(std::clamp(x, 0.0, 1.0)); }

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

}  // namespace

const char* EventName(Event e) {
  switch (e) {
    case Event::kNone:
      return "none";
    case Event::kSuccess:
      return "success";
    case Event::kCrashVehicle:
      return "crash_vehicle";
    case Event::kCrashObject:
      return "crash_object";
    case Event::kOutOfRoad:
      return "out_of_road";
    case Event::kHorizon:
      return "horizon";
  }
  return "?";
}

void StepBatch::Clear() {
  ids.clear();
  obs.clear();
  reward.clear();
  terminated.clear();
  truncated.clear();
  info.clear();
}

MultiAgentEnv::~MultiAgentEnv() = default;

StatusOr<std::unique_ptr<MultiAgentEnv>> MultiAgentEnv::Create(const proto::EnvConfig& config) {
  MapOptions map_options;
  map_options.broken_merge_split_centre_line = config.broken_merge_split_centre_line();
  std::shared_ptr<const ScenarioMap> map = SharedScenario(config.scenario(), map_options);
  if (!map) return Status::Invalid(UnknownName("scenario", config.scenario(), ScenarioNames()));
  // What only the scenario decides, first (its capacity is the tighter bound on num_agents),
  // then the ranges of the schema (proto/env_config.proto).
  const int capacity = map->SpawnCapacity();
  const int agents = config.num_agents() == 0 ? map->default_agents : config.num_agents();
  if (config.num_agents() < 0)
    return Status::Invalid("num_agents = " + std::to_string(agents) +
                           " is out of range; allowed: 1 .. " + std::to_string(capacity));
  if (agents > capacity)
    return Status::Invalid("num_agents = " + std::to_string(agents) +
                           " exceeds the spawn capacity " + std::to_string(capacity) +
                           " of scenario '" + map->name + "'");
  if (Status s = config::CheckRanges(config); !s.ok()) return s;
  const double range =
      config.lidar_range_m() == 0 ? map->default_lidar_range : config.lidar_range_m();

  // pgdrive's line cut of 2021 makes a straight broken line one box: the centre line of
  // MetaDrive's master of 2022 would look unbroken, a mix of two worlds that never was.
  if (config.broken_merge_split_centre_line() && config.pgdrive_2021_line_cut())
    return Status::Invalid(
        "broken_merge_split_centre_line = true cannot hold with pgdrive_2021_line_cut = true: "
        "that cut draws a straight broken line as one box");
  // A car that drives on after its crash needs contacts that let it move.
  if (!config.crash_done() && config.dynamics() == proto::EnvConfig::KINEMATIC)
    return Status::Invalid(
        "crash_done = false needs dynamics RAYCAST: the kinematic car "
        "freezes at a crash (dynamics = KINEMATIC)");
  if (!config.crash_done() && config.freeze_on_contact())
    return Status::Invalid(
        "crash_done = false cannot hold with freeze_on_contact = true: a "
        "car freezes at its crash");

  std::unique_ptr<MultiAgentEnv> env(new MultiAgentEnv());
  env->config_ = config;
  env->config_.set_num_agents(agents);
  env->config_.set_lidar_range_m(range);
  env->map_ = std::move(map);
  env->num_agents_ = agents;
  env->lidar_range_ = range;
  env->dead_steps_ = static_cast<int>(std::lround(config.dead_vehicle_time_s() / kStepDt));
  const ScenarioMap::ObservationLayout& layout = env->map_->observation;
  env->lidar_offset_ = (layout.side_detector_beams > 0 ? layout.side_detector_beams : 2) + 6 +
                       (layout.lane_line_beams > 0 ? layout.lane_line_beams : 1) +
                       (layout.navigation ? kNavFeatures : 0);
  env->obs_dim_ = env->lidar_offset_ + config.lidar_beams() + env->map_->extra_obs;
  RaycastVehicleParams body;
  double lidar_height = kLidarHeight;
  if (config.pgdrive_2021_vehicle()) {
    body = Pgdrive2021Vehicle();
    // The same body for crashes, lines, lidar, the kinematic model and the heuristic driver.
    env->params_.length = 2 * body.half_length;
    env->params_.width = 2 * body.half_width;
    env->params_.height = 2 * body.half_height;
    env->params_.mass = body.mass;
    env->params_.engine_force_per_wheel = body.max_engine_force;
    lidar_height = kPgdrive2021LidarHeight;
  }
  body.bullet_2_83_rolling_friction = config.bullet_2_83_rolling_friction();
  env->mask_half_span_ = (env->params_.length + env->params_.width) / 2;
  // Lidar rays miss a chassis whose box bottom is above them (a car still falling after its
  // spawn).
  env->hidden_above_ = lidar_height - (body.box_z - body.half_height);
  // PGDriveEnvV2's speed_reward 0.5 until 2021-08-18 (commit 9360547a); the Tollgate's is 0.
  env->speed_reward_ = config.pgdrive_2021_rules() && env->map_->rules.speed_reward > 0
                           ? 0.5
                           : env->map_->rules.speed_reward;
  const VehicleParams& p = env->params_;
  env->collision_ = std::make_unique<CollisionWorld>(agents, p.length, p.width, p.height);
  if (config.dynamics() == proto::EnvConfig::RAYCAST) {
    env->physical_contacts_ = !config.freeze_on_contact();
    env->fleet_ = std::make_unique<RaycastFleet>(agents, body, env->physical_contacts_);
  }
  env->BuildStatics();
  if (!config.reference_lane_nearest() || !config.lane_surface_exact_arcs()) {
    // One detector cylinder per vehicle of MetaDrive's first episode: num_agents (its
    // agent manager reuses them after, sim/lane_surfaces.h).
    LaneSurfaceWorld::Options options;
    options.detectors = agents;
    options.detector_radius = range;
    options.line_width = config.pgdrive_2021_rules() ? kPgdrive2021LineWidth : kLineWidth;
    env->surfaces_ = std::make_unique<LaneSurfaceWorld>(*env->map_, options);
  }

  const RoadNetwork& net = env->map_->net;
  const ScenarioMap& m = *env->map_;
  // Spawn slots and respawn points (docs/spec.md 1.5).
  for (int i = 0; i < static_cast<int>(m.spawn_roads.size()); ++i) {
    const SpawnRoad& sr = m.spawn_roads[i];
    for (int lane = 0; lane < static_cast<int>(net.road(sr.road).lanes.size()); ++lane)
      for (int k = 0; k < sr.slots_per_lane; ++k) {
        if (k == 0) env->first_slots_.push_back(static_cast<int>(env->slots_.size()));
        env->slots_.push_back({i, lane, k});
      }
  }
  // Routes from every spawn road to each of its destinations, computed once.
  env->route_ids_.resize(m.spawn_roads.size());
  for (int i = 0; i < static_cast<int>(m.spawn_roads.size()); ++i) {
    const SpawnRoad& sr = m.spawn_roads[i];
    std::vector<int> dests = sr.destinations;
    dests.insert(dests.end(), sr.fallback_destinations.begin(), sr.fallback_destinations.end());
    for (int dest : dests) {
      std::vector<int> route = net.ShortestRoute(sr.road, dest);
      if (route.empty())
        return Status::Invalid("scenario '" + m.name + "': no route from road " +
                               net.road(sr.road).name + " to " + net.road(dest).name);
      env->route_ids_[i].push_back({dest, static_cast<int>(env->routes_.size())});
      env->routes_.push_back(std::move(route));
    }
  }
  // Navigation features per road (docs/spec.md 1.6).
  for (const Road& r : net.roads()) {
    RoadNav nav;
    const LaneShape& shape = net.lane(r.lanes[0]).shape;
    if (shape.is_arc()) {
      // MetaDrive's CircularLane.direction is +1 for its "clockwise" lanes, which turn
      // clockwise here (its frame is mirrored): encoded (dir + 1) / 2. The bend angle in
      // degrees is encoded (deg / 135 + 1) / 2, so a straight road reads 0.5 for both.
      nav.radius = static_cast<float>(shape.radius());
      nav.direction = shape.sweep() < 0 ? 1.0f : 0.0f;
      nav.angle = Unit((std::fabs(shape.sweep()) * 180 / M_PI / kCurveAngleMaxDeg + 1) / 2);
    }
    env->road_nav_.push_back(nav);
  }
  env->is_toll_road_.assign(net.num_roads(), 0);
  for (int r : m.rules.toll_roads) env->is_toll_road_[r] = 1;
  env->space_of_road_.assign(net.num_roads(), -1);
  for (int i = 0; i < static_cast<int>(m.spaces.size()); ++i)
    env->space_of_road_[m.spaces[i].road] = i;
  env->space_owner_.assign(m.spaces.size(), -1);
  env->Reset(0);
  return env;
}

void MultiAgentEnv::AddLineBoxes(const Lane& lane, double d, LineType type, bool limit,
                                 std::vector<Box2>* all, std::vector<Box2>* continuous) {
  // MetaDrive's lane-line ghost boxes (component/lane/abs_lane.py): continuous lines as
  // pieces of 4 m (chords on arcs, so a bend's line lies a little inside its arc), broken
  // lines as 1.5 m dashes every 3 m from the lane's start, the last one ending 1.5 m before
  // its end; all 0.075 m wide (pgdrive of 2021: 0.15 m). env.pgdrive_2021_line_cut cuts
  // them as pgdrive did until 2021-07-29.
  // The detectors see them all; a line that is a limit is also a body the vehicles touch.
  if (type == LineType::kNone) return;
  const double width = config_.pgdrive_2021_rules() ? kPgdrive2021LineWidth : kLineWidth;
  const bool is_continuous = IsContinuous(type);
  const LaneShape& sh = lane.shape;
  // A box of the given full length along `heading`.
  auto box = [&](Vec2 center, double heading, double length) {
    const Box2 b{center, heading, length / 2, width / 2};
    all->push_back(b);
    if (is_continuous) continuous->push_back(b);
    if (limit) collision_->AddStaticBox(BodyKind::kLine, center, heading, length, width, 0.1);
  };
  // The chord from s0 to s1, as long as its ends are apart (`stretch` 2: twice as long).
  auto chord = [&](double s0, double s1, double stretch = 1.0, const Vec2* center = nullptr) {
    const Vec2 a = sh.Position(s0, d), b = sh.Position(s1, d);
    const Vec2 ab = b - a;
    if (ab.Norm() <= 0) return;
    box(center ? *center : (a + b) * 0.5, std::atan2(ab.y, ab.x), stretch * ab.Norm());
  };
  if (config_.pgdrive_2021_line_cut()) {
    // pgdrive of mid 2021 (scene_creator/blocks/block.py Block._add_lane, at commit
    // 4a18f564): a straight lane's line, continuous or broken, is one box over the whole
    // lane, so the lane-line detector saw broken lines there as unbroken. On an arc a
    // continuous line is 4 m chords plus the remainder as a short last one; a broken line
    // is its 1.5 m dashes every 3 m, each box twice its dash's length (the BROKEN branch of
    // _add_lane_line2bullet takes the length as the half-extent) about the point 0.75 m into
    // the dash, end to end, and a last one from the last dash's start to 1.5 m past the end
    // (no shipped scenario has a lane-line detector and a broken line on an arc).
    if (!sh.is_arc()) {
      chord(0, sh.length());
    } else if (is_continuous) {
      const int pieces = static_cast<int>(sh.length() / kLineSegment);
      for (int i = 0; i < pieces; ++i) chord(i * kLineSegment, (i + 1) * kLineSegment);
      chord(pieces * kLineSegment, sh.length());
    } else {
      const int dashes = static_cast<int>(sh.length() / (2 * kStripe));
      for (int i = 0; i < dashes; ++i) {
        const Vec2 middle = sh.Position(2 * kStripe * i + kStripe / 2, d);
        chord(2 * kStripe * i, 2 * kStripe * i + kStripe, 2.0, &middle);
      }
      chord(2 * kStripe * dashes, sh.length() + kStripe, 2.0);
    }
    return;
  }
  if (is_continuous) {
    const int pieces = std::max(1, static_cast<int>(sh.length() / kLineSegment));
    for (int i = 0; i < pieces; ++i)
      chord(i * kLineSegment, i + 1 == pieces ? sh.length() : (i + 1) * kLineSegment);
  } else {
    const int dashes = static_cast<int>(sh.length() / (2 * kStripe));
    for (int i = 0; i < dashes; ++i)
      chord(2 * kStripe * i, i + 1 == dashes ? sh.length() - kStripe : 2 * kStripe * i + kStripe);
  }
}

void MultiAgentEnv::AddSidewalk(const Lane& lane, double d, double outward) {
  // MetaDrive's sidewalk (metadrive_lane.py construct_sidewalk): 3 m wide boxes on 3 m
  // chords of the edge line, pushed 2.1 m outwards, their length scaled on bends by
  // (1 - 0.6 / r) on the inside of a bend and (1 + 3 / r)(1 + 0.6 / r) on the outside.
  const LaneShape& sh = lane.shape;
  const int pieces = static_cast<int>(sh.length() / kSidewalkPiece);
  const bool inside = sh.is_arc() && (sh.sweep() > 0) == (outward > 0);
  const double r = sh.radius();
  const double factor = !sh.is_arc() ? 1.0
                        : inside     ? 1 - kCurbOffset / r
                                     : (1 + kCurbWidth / r) * (1 + kCurbOffset / r);
  for (int i = 0; i < pieces; ++i) {
    const Vec2 a = sh.Position(i * kSidewalkPiece, d);
    const Vec2 b = sh.Position(i + 1 == pieces ? sh.length() : (i + 1) * kSidewalkPiece, d);
    const Vec2 ab = b - a;
    const double len = ab.Norm();
    if (len < 0.1) continue;
    const Vec2 normal = Vec2{-ab.y, ab.x} * (outward / len);  // left of the chord when outward > 0
    const Vec2 middle = (a + b) * 0.5 + normal * (kCurbWidth / 2 + kCurbOffset);
    collision_->AddStaticBox(BodyKind::kCurb, middle, std::atan2(ab.y, ab.x), len * factor,
                             kCurbWidth, 0.2);
  }
}

void MultiAgentEnv::BuildStatics() {
  const RoadNetwork& net = map_->net;
  const ScenarioRules& rules = map_->rules;
  auto is_limit = [&](LineType t) {
    return (t == LineType::kContinuousYellow && rules.yellow_lines_are_limits) ||
           (t == LineType::kContinuousWhite && rules.white_lines_are_limits);
  };
  std::vector<Box2> all_lines, continuous_lines;  // what the line detectors see
  for (const Lane& lane : net.lanes()) {
    for (double side : {1.0, -1.0}) {
      const LineType t = side > 0 ? lane.left : lane.right;
      // A line between two lanes is in both lanes' specs. A broken one is built once, from
      // the lane MetaDrive builds it from: its dashes start at that lane's start, and a
      // westbound copy of the centre line would fill their gaps. (Continuous lines keep
      // both copies: they are also bodies, and one copy would move the goldens.)
      if (!IsContinuous(t) && !MetaDriveBuildsLine(net.road(lane.road), lane, side > 0)) continue;
      AddLineBoxes(lane, side * lane.width / 2, t, is_limit(t), &all_lines, &continuous_lines);
    }
    if (lane.curb_left) AddSidewalk(lane, lane.width / 2, 1.0);
    if (lane.curb_right) AddSidewalk(lane, -lane.width / 2, -1.0);
  }
  // A booth is MetaDrive's invisible wall, 5 m high from z = -2.5 (tollgate_building.py).
  for (const StaticBox& b : map_->booths) {
    collision_->AddStaticBox(BodyKind::kBooth, b.center, b.heading, b.length, b.width, 2.5);
    if (fleet_) fleet_->AddStaticBox(b.center, b.heading, b.length, b.width, 2.5);
  }
  continuous_grid_.Build(std::move(continuous_lines));
  all_lines_grid_.Build(std::move(all_lines));
}

int MultiAgentEnv::RouteId(int spawn_road_index, int destination_road) {
  for (auto [dest, id] : route_ids_[spawn_road_index])
    if (dest == destination_road) return id;
  return -1;
}

bool MultiAgentEnv::SlotFree(const Slot& slot) const {
  const SpawnRoad& sr = map_->spawn_roads[slot.road_index];
  // copo's rule: no respawn into a space that is held. MetaDrive 0.2.5 computes that filter
  // and draws from the unfiltered places (marl_parking_lot.py:171-196).
  if (CopoSpaces() && sr.space >= 0 && space_owner_[sr.space] != -1) return false;
  const LaneShape& sh = map_->net.lane(map_->net.road(sr.road).lanes[slot.lane]).shape;
  const double s = kFirstSlot + kSlotSpacing * slot.k;
  const Box2 box{sh.Position(s, 0), sh.HeadingAt(s), kSlotSpacing / 2, 1.5};
  for (const Vehicle& v : vehicles_) {
    const Box2 vb{v.state.pos, v.state.heading, params_.length / 2, params_.width / 2};
    if (BoxesOverlap(box, vb)) return false;
  }
  return true;
}

bool MultiAgentEnv::PickDestination(int spawn_road_index, int* dest) {
  const SpawnRoad& sr = map_->spawn_roads[spawn_road_index];
  // Uniform among the spawn road's destinations, skipping reserved parking spaces.
  std::vector<int> choices;
  for (int d : sr.destinations)
    if (space_of_road_[d] < 0 || space_owner_[space_of_road_[d]] == -1) choices.push_back(d);
  // copo's rule sends a road-end car that finds every space taken to another exit. pgdrive of
  // 2021 (_respawn_single_vehicle) spawned no road-end car then; MetaDrive 0.2.5 raises
  // (get_parking_space draws from no space), see Respawn.
  if (choices.empty() && CopoSpaces()) choices = sr.fallback_destinations;
  if (choices.empty()) return false;
  *dest = choices[rng_.Below(choices.size())];
  return true;
}

void MultiAgentEnv::SetDestination(Vehicle* v, int spawn_road_index, int dest) {
  v->route = routes_[RouteId(spawn_road_index, dest)];
  if (space_of_road_[dest] >= 0) {
    v->space = space_of_road_[dest];
    space_owner_[v->space] = v->id;
  }
}

bool MultiAgentEnv::SpawnAt(const Slot& slot, bool jitter, bool assign_destination) {
  if (static_cast<int>(vehicles_.size()) >= num_agents_ || free_slots_.empty()) return false;
  const SpawnRoad& sr = map_->spawn_roads[slot.road_index];
  if (CopoSpaces() && sr.space >= 0 && space_owner_[sr.space] != -1) return false;
  int dest = -1;
  if (assign_destination && !PickDestination(slot.road_index, &dest)) return false;

  const int lane_id = map_->net.road(sr.road).lanes[slot.lane];
  const LaneShape& sh = map_->net.lane(lane_id).shape;
  double s = kFirstSlot + kSlotSpacing * slot.k;
  double d = 0;
  if (jitter) {
    // MetaDrive 0.2.5: +-1 m along, +-0.25 m across. pgdrive of 2021
    // (SpawnManager._randomize_position_in_slot): anywhere the car fits in the 8 x 3 m slot,
    // +-2 m / +-0.75 m for its 4 x 1.5 m car.
    const bool fit = config_.pgdrive_2021_rules();
    const double along = fit ? std::max(0.0, (kSlotSpacing - params_.length) / 2) : 1.0;
    const double across = fit ? std::max(0.0, (3.0 - params_.width) / 2) : 0.25;
    s += rng_.Uniform(-along, along);
    d = rng_.Uniform(-across, across);
  }
  Vehicle v;
  v.id = next_id_++;
  v.slot = free_slots_.back();
  free_slots_.pop_back();
  v.spawn_road = slot.road_index;
  v.state.pos = sh.Position(s, d);
  v.state.heading = sh.HeadingAt(s);
  v.prev_pos = v.state.pos;
  v.prev_heading = v.state.heading;
  v.route = {sr.road};
  v.ref_lane = lane_id;
  v.ref_s = s;
  v.ref_d = d;
  if (sr.space >= 0) {
    v.spawn_space = sr.space;
    // copo's rule: a car waiting in a space holds it, so nobody is sent into it. MetaDrive
    // 0.2.5 and pgdrive of 2021 hold a space only as a destination (marl_parking_lot.py:50-59).
    if (CopoSpaces()) space_owner_[sr.space] = v.id;
  }
  if (assign_destination) SetDestination(&v, slot.road_index, dest);
  collision_->PlaceVehicle(v.slot, v.state.pos, v.state.heading);
  if (fleet_) fleet_->Spawn(v.slot, v.state.pos, v.state.heading, 0, /*drop=*/true);
  vehicles_.push_back(std::move(v));
  return true;
}

void MultiAgentEnv::ClearEpisode(uint64_t seed) {
  rng_.Seed(seed);
  collision_->RemoveAllVehicles();
  if (fleet_) fleet_->RemoveAll();
  vehicles_.clear();
  free_slots_.clear();
  for (int i = num_agents_ - 1; i >= 0; --i) free_slots_.push_back(i);
  std::fill(space_owner_.begin(), space_owner_.end(), -1);
  next_id_ = 0;
  step_ = 0;
  done_ = false;
  shared_toll_obs_count_ = 0;
  respawns_without_space_ = 0;
  timing_ = {};
  batch_.Clear();
}

void MultiAgentEnv::FinishReset() {
  RebuildBoxes();
  active_ids_.clear();
  active_index_.clear();
  active_obs_.assign(vehicles_.size() * obs_dim_, 0.0f);
  for (int i = 0; i < static_cast<int>(vehicles_.size()); ++i) {
    active_ids_.push_back(vehicles_[i].id);
    active_index_.push_back(i);
    Observe(i, &active_obs_[i * obs_dim_]);
  }
}

void MultiAgentEnv::Reset(uint64_t seed) {
  ClearEpisode(seed);
  // num_agents distinct slots, drawn uniformly (a partial Fisher-Yates shuffle); a slot
  // that cannot take a vehicle (a reserved parking space) is skipped.
  std::vector<int> order(slots_.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  for (size_t i = 0; i < order.size() && static_cast<int>(vehicles_.size()) < num_agents_; ++i) {
    const size_t j = i + rng_.Below(order.size() - i);
    std::swap(order[i], order[j]);
    SpawnAt(slots_[order[i]], /*jitter=*/true, /*assign_destination=*/false);
  }
  // Destinations once everyone stands (with copo's rule a car waiting in a parking space
  // already holds it, so arrivals only pick spaces nobody stands in). A car without one
  // (every space taken: not with the Parking Lot's 3 road ends and 8 spaces) is removed.
  for (size_t i = 0; i < vehicles_.size();) {
    int dest;
    if (PickDestination(vehicles_[i].spawn_road, &dest)) {
      SetDestination(&vehicles_[i], vehicles_[i].spawn_road, dest);
      ++i;
    } else {
      ReleaseVehicle(static_cast<int>(i));
      const int space = vehicles_[i].spawn_space;
      if (space >= 0 && space_owner_[space] == vehicles_[i].id) space_owner_[space] = -1;
      vehicles_.erase(vehicles_.begin() + i);
    }
  }
  FinishReset();
}

Status MultiAgentEnv::ResetWith(uint64_t seed, std::span<const PlacedVehicle> placed) {
  ClearEpisode(seed);
  const RoadNetwork& net = map_->net;
  if (static_cast<int>(placed.size()) > num_agents_)
    return Status::Invalid("more placed vehicles than num_agents");
  for (const PlacedVehicle& p : placed) {
    if (p.lane < 0 || p.lane >= net.num_lanes() || p.destination < 0 ||
        p.destination >= net.num_roads()) {
      ClearEpisode(seed);
      return Status::Invalid("placed vehicle: lane or destination out of range");
    }
    const Lane& lane = net.lane(p.lane);
    std::vector<int> route = net.ShortestRoute(lane.road, p.destination);
    if (route.empty()) {
      ClearEpisode(seed);
      return Status::Invalid("placed vehicle: destination not reachable from its lane");
    }
    Vehicle v;
    v.id = next_id_++;
    v.slot = free_slots_.back();
    free_slots_.pop_back();
    v.state.pos = lane.shape.Position(p.s, p.d);
    v.state.heading = WrapAngle(lane.shape.HeadingAt(std::clamp(p.s, 0.0, lane.shape.length())) +
                                p.heading_offset);
    v.state.speed = p.speed;
    v.prev_pos = v.state.pos;
    v.prev_heading = v.state.heading;
    v.route = std::move(route);
    v.ref_lane = p.lane;
    v.ref_s = p.s;
    v.ref_d = p.d;
    v.placed = true;
    if (space_of_road_[p.destination] >= 0) {
      v.space = space_of_road_[p.destination];
      space_owner_[v.space] = v.id;
    }
    collision_->PlaceVehicle(v.slot, v.state.pos, v.state.heading);
    if (fleet_) fleet_->Spawn(v.slot, v.state.pos, v.state.heading, p.speed, /*drop=*/false);
    vehicles_.push_back(std::move(v));
  }
  FinishReset();
  return Status::Ok();
}

void MultiAgentEnv::RebuildBoxes() {
  boxes_.clear();
  box_owner_.clear();
  mask_bodies_.clear();
  for (int i = 0; i < static_cast<int>(vehicles_.size()); ++i) {
    const Vehicle& v = vehicles_[i];
    // The detector mask finds every body, seen by the rays or not (lidar.py:137-152).
    mask_bodies_.push_back({v.state.pos, v.state.heading, params_.length / 2, params_.width / 2});
    // MetaDrive's lidar rays run 1.2 m above the road (pgdrive's of 2021 0.5 m): a vehicle
    // still falling onto its wheels after its spawn (box bottom above them) is not seen. It
    // keeps its slot.
    if (fleet_ && !v.dead && fleet_->active(v.slot) && fleet_->Height(v.slot) > hidden_above_)
      boxes_.push_back({{1e9, 1e9}, 0, 0, 0});
    else
      boxes_.push_back({v.state.pos, v.state.heading, params_.length / 2, params_.width / 2});
    box_owner_.push_back(i);
  }
  for (const StaticBox& b : map_->booths) {
    boxes_.push_back({b.center, b.heading, b.length / 2, b.width / 2});
    mask_bodies_.push_back(boxes_.back());
    box_owner_.push_back(-1);
  }
}

namespace {

// CircularLane.local_coordinates' longitudinal (circular_lane.py:62-70): the angle from
// the start wrapped to [-pi, pi) in MetaDrive's mirrored frame (math_utils.wrap_to_pi), so a
// point past the far side of a half circle (the U-turn) reads as before its start; a
// straight lane's is the plain projection.
void MetaDriveLocal(const LaneShape& sh, Vec2 p, double* s, double* d) {
  sh.LocalCoordinates(p, s, d);
  if (!sh.is_arc()) return;
  const Vec2 v = p - sh.center();
  const double x = -(std::atan2(v.y, v.x) - sh.start_angle()) + M_PI;
  const double wrapped = x - 2 * M_PI * std::floor(x / (2 * M_PI)) - M_PI;
  *s = (sh.sweep() < 0 ? 1.0 : -1.0) * wrapped * sh.radius();
}

}  // namespace

bool MultiAgentEnv::OnExactSurface(const Vehicle& v) const {
  return map_->net.OnSurface(v.state.pos, config_.pgdrive_2021_rules()
                                              ? std::optional<double>(v.state.heading)
                                              : std::nullopt);
}

double MultiAgentEnv::UpdateReference(Vehicle* v) {
  const RoadNetwork& net = map_->net;
  v->reward_sign = 1;
  if (!config_.reference_lane_nearest()) return UpdateReferenceByHits(v);
  if (config_.lane_surface_exact_arcs()) {
    v->on_lane = OnExactSurface(*v);
  } else {
    surfaces_->Hits(v->state.pos, &hits_);
    v->on_lane = false;
    for (int id : hits_) {
      const LaneShape& sh = net.lane(id).shape;
      double s, d;
      MetaDriveLocal(sh, v->state.pos, &s, &d);
      if (!config_.pgdrive_2021_rules() || std::cos(sh.HeadingAt(s) - v->state.heading) > 0)
        v->on_lane = true;
    }
  }
  LanePoint lp = net.NearestLaneOfRoad(v->route[v->route_index], v->state.pos);
  while (lp.s > net.lane(lp.lane).shape.length() &&
         v->route_index + 1 < static_cast<int>(v->route.size())) {
    ++v->route_index;
    lp = net.NearestLaneOfRoad(v->route[v->route_index], v->state.pos);
  }
  double prev_s, prev_d;
  net.lane(lp.lane).shape.LocalCoordinates(v->prev_pos, &prev_s, &prev_d);
  v->ref_lane = lp.lane;
  v->ref_s = lp.s;
  v->ref_d = lp.d;
  return lp.s - prev_s;
}

double MultiAgentEnv::UpdateReferenceByHits(Vehicle* v) {
  // BaseNavigation._get_current_lane and NodeNetworkNavigation.update_localization.
  const RoadNetwork& net = map_->net;
  const Vec2 pos = v->state.pos;
  surfaces_->Hits(pos, &hits_);
  // ray_localization: on_lane is any lane surface under the car (pgdrive of 2021: any that
  // passes the heading filter); candidates point within 90 deg of the car, in hit order.
  int first_road = -1, first_next = -1, first_any = -1;
  const int last = static_cast<int>(v->route.size()) - 1;
  const int current = v->route[v->route_index];
  const int next = v->route_index < last ? v->route[v->route_index + 1] : -1;
  bool passed = false;
  for (int id : hits_) {
    const Lane& lane = net.lane(id);
    double s, d;
    MetaDriveLocal(lane.shape, pos, &s, &d);
    if (std::cos(lane.shape.HeadingAt(s) - v->state.heading) <= 0) continue;
    passed = true;
    if (first_any < 0) first_any = id;
    if (first_road < 0 && lane.road == current) first_road = id;
    if (first_next < 0 && lane.road == next) first_next = id;
  }
  v->on_lane = config_.lane_surface_exact_arcs() ? OnExactSurface(*v)
               : config_.pgdrive_2021_rules()    ? passed
                                                 : !hits_.empty();
  // The current road's lane, else the next road's, else any; none: keep the last one.
  const int chosen = first_road >= 0 ? first_road : first_next >= 0 ? first_next : first_any;
  if (chosen >= 0) v->ref_lane = chosen;
  {
    const int nearest = net.NearestLaneOfRoad(current, pos).lane;
    ++reference_stats_.steps;
    if (v->ref_lane != nearest) {
      ++reference_stats_.differ;
      if (net.lane(v->ref_lane).road != current) ++reference_stats_.off_route;
      ++reference_stats_.picks[{current, v->ref_lane}];
    }
  }
  const Lane& lane = net.lane(v->ref_lane);
  MetaDriveLocal(lane.shape, pos, &v->ref_s, &v->ref_d);
  // _update_target_checkpoints: the lane starts at a later node of the route and the car is
  // less than CKPT_UPDATE_RANGE (5 m) along it.
  if (v->route_index < last && v->ref_s < 5.0) {
    const int from = net.road(lane.road).from;
    for (int j = v->route_index + 1; j <= last; ++j)
      if (net.road(v->route[j]).from == from) {
        v->route_index = j;
        break;
      }
  }
  // MetaDriveEnv.reward_function: progress on the reference lane when it is on the current
  // road, else on that road's lane 0, negated on a negative road when the scenario's
  // reward has that rule (pgdrive of 2021: the reference lane's road).
  const int road = v->route[v->route_index];
  int reward_lane = v->ref_lane;
  if (lane.road != road) {
    reward_lane = net.road(road).lanes[0];
    const int tested = config_.pgdrive_2021_rules() ? lane.road : road;
    if (config_.negative_road_reward_flip() && map_->rules.negative_road_reward_flip &&
        net.road(tested).negative)
      v->reward_sign = -1;
  }
  double s_now, s_last, d;
  MetaDriveLocal(net.lane(reward_lane).shape, pos, &s_now, &d);
  MetaDriveLocal(net.lane(reward_lane).shape, v->prev_pos, &s_last, &d);
  return v->reward_sign * (s_now - s_last);
}

void MultiAgentEnv::Observe(int vi, float* out) {
  // TollGateObservation.observe counts the calls made while in the toll block. MetaDrive
  // 0.2.5's agent manager gives every respawned agent agent0's observation object and
  // resets it then (propose_new_vehicle), so agent0 and all respawned agents share one
  // counter that restarts at each respawn; agents 1 .. n-1 of the reset keep their own.
  Vehicle& v = vehicles_[vi];
  if (map_->extra_obs >= 2 && is_toll_road_[v.route[v.route_index]])
    ++(SharesTollCounter(v) ? shared_toll_obs_count_ : v.toll_obs_count);
  ComputeObservation(vi, out);
}

bool MultiAgentEnv::SharesTollCounter(const Vehicle& v) const {
  return config_.toll_flag_shared_counter() && !v.placed && (v.id == 0 || v.id >= num_agents_);
}

bool MultiAgentEnv::BoothWithin(Vec2 p, double range) const {
  for (const StaticBox& b : map_->booths)
    if (BoxDistance(p, {b.center, b.heading, b.length / 2, b.width / 2}) <= range) return true;
  return false;
}

float* MultiAgentEnv::CastDetector(const BoxGrid& lines, const VehicleState& st, double range,
                                   int beams, float* out) const {
  // MetaDrive's SideDetector / LaneLineDetector: beam 0 to the right, then clockwise.
  lines.Near(st.pos, range, &near_lines_);
  CastLidar(st.pos, st.heading - M_PI / 2, range, near_lines_, std::span<float>(out, beams));
  return out + beams;
}

void MultiAgentEnv::ComputeObservation(int vi, float* out) const {
  const Vehicle& v = vehicles_[vi];
  const RoadNetwork& net = map_->net;
  const ScenarioMap::ObservationLayout& layout = map_->observation;
  // The route's current road (MetaDrive's current_ref_lanes) for the edges, heading and
  // navigation; the reference lane (vehicle.lane, possibly off the route) for the lateral.
  const Lane& lane = net.lane(v.ref_lane);
  const Road& road = net.road(v.route[v.route_index]);
  const VehicleState& st = v.state;
  float* o = out;

  // Ego state, exactly MetaDrive 0.2.5's (obs/state_obs.py StateObservation.vehicle_state).
  // MetaDrive's 2D frame is this one mirrored (y to the right of x, as its Panda3D world
  // has y to the left), so its "lateral" and "right-hand side" are -d and -y here.
  if (layout.side_detector_beams > 0) {
    // SideDetector: rays on continuous lines and road edges, beam 0 to the right, clockwise.
    o = CastDetector(continuous_grid_, st, layout.side_detector_range, layout.side_detector_beams,
                     o);
  } else {
    // The distances to the route road's left and right edges (lane 0's left side).
    const Lane& left_lane = net.lane(road.lanes.front());
    const Lane& right_lane = net.lane(road.lanes.back());
    double s0, d0, sn, dn;
    left_lane.shape.LocalCoordinates(st.pos, &s0, &d0);
    right_lane.shape.LocalCoordinates(st.pos, &sn, &dn);
    // PGDrive 2021 (pgdrive/obs/state_obs.py StateObservation.vehicle_state until MetaDrive's
    // commit 21ddbf71 of 2021-08-17), which the published populations were trained with:
    // (lanes of the route road + 1) x lane width instead of MetaDrive 0.2.5's
    // (MAX_LANE_NUM 3 + 1) x MAX_LANE_WIDTH 4.5.
    const double side_norm =
        config_.pgdrive_2021_state_encoding() ? (road.lanes.size() + 1) * lane.width : kSideNorm;
    *o++ = Unit((left_lane.width / 2 - d0) / side_norm);
    *o++ = Unit((right_lane.width / 2 + dn) / side_norm);
  }
  // BaseVehicle.heading_diff: cos(heading, the lane's lateral) / 2 + 0.5, the lateral
  // pointing right of the lane, at the vehicle's own projection on it.
  const LaneShape& ref_last = net.lane(road.lanes.back()).shape;  // current_ref_lanes[-1]
  double s_last, d_last;
  ref_last.LocalCoordinates(st.pos, &s_last, &d_last);
  const double heading_error = WrapAngle(st.heading - ref_last.HeadingAt(s_last));
  *o++ = Unit(0.5 - 0.5 * std::sin(heading_error));
  *o++ = Unit((std::fabs(st.speed) * 3.6 + 1) / (params_.max_speed * 3.6 + 1));
  // vehicle.steering holds the action in [-1, 1], divided by the class constant
  // MAX_STEERING = 60 (not the 40 deg wheel limit): MetaDrive's value stays near 0.5.
  // PGDrive 2021 divides by the vehicle's max_steering (40) instead.
  const double steer_norm = config_.pgdrive_2021_state_encoding() ? params_.max_steer * 180 / M_PI
                                                                  : kMetaDriveMaxSteering;
  *o++ = Unit((st.steer / steer_norm + 1) / 2);
  *o++ = Unit((v.prev_action[0] + 1) / 2);
  *o++ = Unit((v.prev_action[1] + 1) / 2);
  *o++ = Unit(v.yaw_rate);
  if (layout.lane_line_beams > 0) {
    // LaneLineDetector: the same on every line, broken ones included.
    o = CastDetector(all_lines_grid_, st, layout.lane_line_range, layout.lane_line_beams, o);
  } else {
    // PGDrive 2021 normalises by the lane width instead of MAX_LANE_WIDTH 4.5.
    const double lat_norm = config_.pgdrive_2021_state_encoding() ? lane.width : kMaxLaneWidth;
    *o++ = Unit((-v.ref_d * 2 / lat_norm + 1) / 2);
  }

  // Navigation (vehicle_navigation_module/base_navigation.py _get_info_for_checkpoint):
  // the ends of the current and the next route road, forward and right of the heading.
  // Both checkpoints sit on lane 0's end shifted right by half the *current* road's
  // width less half a lane, and both radii are normalised by the current road's lanes.
  if (layout.navigation) {
    const int last = static_cast<int>(v.route.size()) - 1;
    const double middle = (road.lanes.size() / 2.0 - 0.5) * lane.width;
    for (int c = 0; c < 2; ++c) {
      const int r = v.route[std::min(v.route_index + c, last)];
      const RoadNav& nav = road_nav_[r];
      const LaneShape& lane0 = net.lane(net.road(r).lanes[0]).shape;
      Vec2 rel = (lane0.Position(lane0.length(), -middle) - st.pos).Rotated(-st.heading);
      const double norm = rel.Norm();
      if (norm > kNaviPointDist) rel = rel * (kNaviPointDist / norm);
      o[0] = Unit((rel.x / kNaviPointDist + 1) / 2);
      o[1] = Unit((-rel.y / kNaviPointDist + 1) / 2);
      o[2] = nav.radius == 0
                 ? 0.0f
                 : Unit(nav.radius / (kCurveRadiusMax + road.lanes.size() * lane.width));
      o[3] = nav.direction;
      o[4] = nav.angle;
      o += 5;
    }
  }

  // Lidar; the ego's own box is skipped.
  const auto t0 = timing_enabled_ ? Clock::now() : Clock::time_point();
  CastLidar(st.pos, st.heading, lidar_range_, boxes_, std::span<float>(o, config_.lidar_beams()),
            vi);
  if (!config_.lidar_cast_every_beam() && BoothWithin(st.pos, lidar_range_)) {
    // MetaDrive casts only the beams of its detector mask; the others read 1.0 (sim/lidar.h).
    // It hides only beams that hit a booth, so it is computed only with one in range.
    beam_mask_.resize(config_.lidar_beams());
    LidarDetectorMask(st.pos, st.heading, lidar_range_, mask_half_span_,
                      config_.pgdrive_2021_rules() ? MaskCandidates::kCentreDistance
                                                   : MaskCandidates::kBroadPhase,
                      mask_bodies_, beam_mask_, vi);
    for (int k = 0; k < config_.lidar_beams(); ++k)
      if (!beam_mask_[k]) o[k] = 1.0f;
  }
  o += config_.lidar_beams();
  if (timing_enabled_) timing_.lidar_s += Seconds(t0, Clock::now());

  if (map_->extra_obs >= 2) {
    // TollGateObservation: in the toll block, and more than min_pass_steps spent there;
    // both 0 outside it.
    const bool in_toll = is_toll_road_[v.route[v.route_index]];
    const int count = SharesTollCounter(v) ? shared_toll_obs_count_ : v.toll_obs_count;
    o[0] = in_toll ? 1.0f : 0.0f;
    o[1] = in_toll && count > map_->rules.toll_min_steps ? 1.0f : 0.0f;
  }
}

void MultiAgentEnv::ReleaseVehicle(int vi) {
  Vehicle& v = vehicles_[vi];
  collision_->RemoveVehicle(v.slot);
  if (fleet_) fleet_->Remove(v.slot);
  free_slots_.push_back(v.slot);
}

const StepBatch& MultiAgentEnv::Step(std::span<const float> actions) {
  batch_.Clear();
  if (done_) return batch_;
  // The phases of MetaDrive's MultiAgentMetaDrive.step, in its order: the action and
  // physics (before_step, 5 substeps), scoring (done_function, reward_function), the final
  // observations, the ended agents (_after_vehicle_done), respawn, the next agent list.
  const auto t_start = Clock::now();
  ReleaseLeaving();
  TakeActions(actions);
  RunPhysics();
  const auto t_physics = Clock::now();
  ++step_;
  ScoreAgents();
  const auto t_events = Clock::now();
  ObserveActed();
  const auto t_obs = Clock::now();
  RemoveEnded();
  const bool spawned = Respawn();
  NextAgents(spawned);
  if (timing_enabled_) {
    const auto t_end = Clock::now();
    timing_.physics_s += Seconds(t_start, t_physics);
    timing_.observation_s += Seconds(t_events, t_obs);
    timing_.other_s += Seconds(t_physics, t_events) + Seconds(t_obs, t_end);
  }
  return batch_;
}

void MultiAgentEnv::TakeActions(std::span<const float> actions) {
  for (size_t a = 0; a < active_ids_.size(); ++a) {
    Vehicle& v = vehicles_[active_index_[a]];
    v.prev_pos = v.state.pos;
    v.prev_heading = v.state.heading;
    v.prev_action[0] = v.last_action[0];
    v.prev_action[1] = v.last_action[1];
    v.last_action[0] = std::clamp(actions[2 * a], -1.0f, 1.0f);
    v.last_action[1] = std::clamp(actions[2 * a + 1], -1.0f, 1.0f);
    v.hit_vehicle = v.hit_booth = v.hit_line = v.hit_curb = false;
  }
  // The raycast vehicles take the action once per env step (BaseVehicle._set_action).
  if (fleet_)
    for (size_t a = 0; a < active_ids_.size(); ++a) {
      const Vehicle& v = vehicles_[active_index_[a]];
      fleet_->SetControls(v.slot, v.last_action[0], v.last_action[1], map_->rules.allow_reverse);
    }
}

void MultiAgentEnv::RunPhysics() {
  auto touched = [](const Vehicle& v) {
    return v.hit_vehicle || v.hit_booth || v.hit_line || v.hit_curb;
  };
  // Contacts name collision slots; vehicles_ does not change during the substeps.
  vehicle_of_slot_.assign(num_agents_, -1);
  for (int i = 0; i < static_cast<int>(vehicles_.size()); ++i)
    vehicle_of_slot_[vehicles_[i].slot] = i;
  const size_t n = active_ids_.size();
  for (int sub = 0; sub < kSubsteps; ++sub) {
    const auto t0 = timing_enabled_ ? Clock::now() : Clock::time_point();
    if (fleet_) fleet_->Step(kSubstepDt);
    const auto t1 = timing_enabled_ ? Clock::now() : Clock::time_point();
    for (size_t a = 0; a < n; ++a) {
      Vehicle& v = vehicles_[active_index_[a]];
      // Without contact response a crashed vehicle stays where it crashed; with it, it
      // drives and bounces on to the end of the step (MetaDrive).
      if (!physical_contacts_ && touched(v)) continue;
      if (fleet_)
        v.state = fleet_->State(v.slot);
      else
        StepVehicle(params_, map_->rules.allow_reverse, v.last_action[0], v.last_action[1],
                    kSubstepDt, &v.state);
      collision_->PlaceVehicle(v.slot, v.state.pos, v.state.heading);
    }
    const auto t2 = timing_enabled_ ? Clock::now() : Clock::time_point();
    collision_->Detect(&contacts_);
    if (physical_contacts_) fleet_->Contacts(&fleet_contacts_);
    if (timing_enabled_) {
      timing_.bullet_dynamics_s += Seconds(t0, t1);
      timing_.bullet_contacts_s += Seconds(t2, Clock::now());
    }
    // Collision slots map back to vehicles.
    auto find = [&](int slot) -> Vehicle* {
      const int i = slot < 0 ? -1 : vehicle_of_slot_[slot];
      return i < 0 ? nullptr : &vehicles_[i];
    };
    // A crash is flagged at the first contact, on both sides (collision_callback.py).
    auto crash = [&](Vehicle* va, Vehicle* vb) {
      if (va && !va->dead) va->hit_vehicle = true;
      if (vb && !vb->dead) vb->hit_vehicle = true;
    };
    if (physical_contacts_)
      for (const FleetContact& c : fleet_contacts_) {
        if (c.other >= 0)
          crash(find(c.slot), find(c.other));
        else if (Vehicle* va = find(c.slot))
          va->hit_booth = true;
      }
    for (const Contact& c : contacts_) {
      Vehicle* va = find(c.vehicle);
      if (!va) continue;
      switch (c.other_kind) {
        // With contact response the Bullet world finds these (above).
        case BodyKind::kVehicle:
          if (!physical_contacts_) crash(va, find(c.other));
          break;
        case BodyKind::kBooth:
          if (!physical_contacts_) va->hit_booth = true;
          break;
        // Lines and sidewalks are tested once per env step, after its physics
        // (BaseVehicle._state_check in after_step); vehicles and booths at every substep
        // (Bullet's contact-added callback).
        case BodyKind::kLine:
          if (sub == kSubsteps - 1) va->hit_line = true;
          break;
        case BodyKind::kCurb:
          if (sub == kSubsteps - 1) va->hit_curb = true;
          break;
      }
    }
  }
  if (physical_contacts_) return;  // a vehicle that ended turns static at its finish
  for (size_t a = 0; a < n; ++a) {
    Vehicle& v = vehicles_[active_index_[a]];
    if (!touched(v)) continue;
    v.state.speed = 0;
    if (fleet_) fleet_->Remove(v.slot);  // frozen where it touched
  }
}

void MultiAgentEnv::ScoreAgents() {
  // Per-agent events and rewards (docs/spec.md 1.4, 1.7; metadrive_env.py done_function and
  // reward_function, with the MARL envs' overrides).
  const ScenarioRules& rules = map_->rules;
  const size_t n = active_ids_.size();
  const bool hard_cap = step_ >= config_.max_episode_steps();
  batch_.ids.resize(n);
  batch_.reward.resize(n);
  batch_.terminated.resize(n);
  batch_.truncated.resize(n);
  batch_.info.resize(n);
  const RoadNetwork& net = map_->net;
  for (size_t a = 0; a < n; ++a) {
    Vehicle& v = vehicles_[active_index_[a]];
    ++v.steps;
    // state_obs.py: arccos of the clipped cosine between the headings, per 0.1 s.
    v.yaw_rate =
        std::acos(std::clamp(std::cos(v.state.heading - v.prev_heading), 0.0, 1.0)) / kStepDt;
    const int road_before = v.route[v.route_index];
    const double progress = UpdateReference(&v);
    const int road_now = v.route[v.route_index];
    const bool in_toll = is_toll_road_[road_now];
    if (in_toll) ++v.toll_steps;
    // MetaDrive records the exit after the step and ends the agent in the next one.
    if (v.toll_exit_pending) v.toll_left_early = true;
    if (is_toll_road_[road_before] && !in_toll && v.toll_steps < rules.toll_min_steps) {
      if (config_.toll_exit_ends_next_step())
        v.toll_exit_pending = true;
      else
        v.toll_left_early = true;
    }

    const double v_kmh = std::fabs(v.state.speed) * 3.6;  // MetaDrive's speed: a magnitude
    const bool on_destination = v.route_index == static_cast<int>(v.route.size()) - 1;
    // arrive_destination: anywhere across the final road (its nearest lane), whichever lane
    // is the reference.
    const LanePoint at_end =
        on_destination ? net.NearestLaneOfRoad(road_now, v.state.pos) : LanePoint{};
    const bool success = on_destination && at_end.s >= net.SuccessFromS(road_now) &&
                         std::fabs(at_end.d) <= net.lane(at_end.lane).width / 2;
    const bool off_surface = rules.off_surface_is_limit && !v.on_lane;
    const bool out_of_road = v.hit_line || v.hit_curb || off_surface || v.toll_left_early;

    // MetaDrive's done_function sets every flag of the step and its reward_function pays
    // arrive_dest first (metadrive_env.py:144-195, 250-257); copo keeps one event per
    // agent: the success, then the failures in the order below (env.success_before_failure
    // false: the failures first).
    const bool failed = v.hit_vehicle || v.hit_booth || out_of_road;
    Event e = Event::kNone;
    if (success && (!failed || config_.success_before_failure()))
      e = Event::kSuccess;
    else if (v.hit_vehicle)
      e = Event::kCrashVehicle;
    else if (v.hit_booth)
      e = Event::kCrashObject;
    else if (out_of_road)
      e = Event::kOutOfRoad;
    else if (v.steps >= config_.horizon() || hard_cap)
      e = Event::kHorizon;

    // The -10 replaces the step reward for crashes with vehicles and for lines, sidewalks
    // and the surface; MetaDrive gives none for a toll booth (crash_building) or for
    // leaving the toll block too early, which keep the ordinary reward. With MetaDrive's
    // order the reward follows its chain whatever the event's name: out of road, then a
    // crash with a vehicle (a booth crash on a line pays -10 for the line).
    const bool road_penalty =
        out_of_road && (v.hit_line || v.hit_curb || off_surface || rules.toll_left_early_penalised);
    const bool penalised =
        config_.success_before_failure()
            ? road_penalty || v.hit_vehicle
            : e == Event::kCrashVehicle || (e == Event::kOutOfRoad && road_penalty);
    // crash_done false (multi_agent_metadrive.py:120-125): a crash alone, without a
    // success or the road left, does not end the agent; it keeps the crash's reward.
    if (!config_.crash_done() && (e == Event::kCrashVehicle || e == Event::kCrashObject))
      e = v.steps >= config_.horizon() || hard_cap ? Event::kHorizon : Event::kNone;
    double r;
    if (e == Event::kSuccess) {
      r = 10.0;
    } else if (penalised) {
      r = -10.0;
    } else {
      double drive = progress;
      // TollGate overspeed: vehicle.lane's speed limit, so only on a toll lane.
      if (in_toll && is_toll_road_[net.lane(v.ref_lane).road] && v_kmh > rules.toll_speed_kmh)
        drive = -rules.toll_speed_penalty * v_kmh / 80.0;
      r = drive + v.reward_sign * speed_reward_ * v_kmh / 80.0;
    }
    v.event = e;
    batch_.ids[a] = v.id;
    batch_.reward[a] = static_cast<float>(r);
    batch_.terminated[a] = e == Event::kSuccess || IsFailure(e);
    batch_.truncated[a] = e == Event::kHorizon;
    batch_.info[a] = {v.state.pos, v.state.heading, v.state.speed, e, v.steps};
  }
}

void MultiAgentEnv::ObserveActed() {
  // Final observations of the agents that acted, with every vehicle still in place.
  RebuildBoxes();
  const size_t n = active_ids_.size();
  batch_.obs.resize(n * obs_dim_);
  for (size_t a = 0; a < n; ++a) Observe(active_index_[a], &batch_.obs[a * obs_dim_]);
}

void MultiAgentEnv::RemoveEnded() {
  // Ended agents: successes leave at once, the others stay as obstacles.
  for (Vehicle& v : vehicles_) {
    if (v.dead && --v.dead_steps_left < 0) v.dead_steps_left = 0;
  }
  for (size_t a = 0; a < active_ids_.size(); ++a) {
    Vehicle& v = vehicles_[active_index_[a]];
    if (v.event == Event::kNone) continue;
    for (int* sp : {&v.space, &v.spawn_space})
      if (*sp >= 0 && space_owner_[*sp] == v.id) space_owner_[*sp] = -1;
    // Every ending but success leaves the vehicle in place (agent_manager.py finish):
    // MetaDrive counts delay_done down in each later step's before_step and removes the
    // vehicle when it reaches 0, so it is present for delay_done - 1 more steps' physics.
    if (v.event != Event::kSuccess) {
      v.dead = true;
      v.dead_steps_left = dead_steps_ - 1;
      // set_static: with contact response an obstacle where it came to rest, else frozen
      // out of the dynamics world.
      v.state.speed = 0;
      if (fleet_) {
        if (physical_contacts_)
          fleet_->MakeStatic(v.slot);
        else
          fleet_->Remove(v.slot);
      }
    }
  }
  // A dying vehicle whose time is over leaves now, or (MetaDrive) at the start of the next
  // step, still in place for this step's respawn.
  const bool leave_later = config_.dying_leaves_before_step();
  for (Vehicle& v : vehicles_)
    if (v.dead && v.dead_steps_left <= 0 && leave_later) v.leaving = true;
  DropVehicles([](const Vehicle& v) {
    return v.event == Event::kSuccess || (v.dead && v.dead_steps_left <= 0 && !v.leaving);
  });
}

void MultiAgentEnv::ReleaseLeaving() {
  DropVehicles([](const Vehicle& v) { return v.leaving; });
}

void MultiAgentEnv::DropVehicles(const std::function<bool(const Vehicle&)>& gone) {
  std::vector<int> new_index(vehicles_.size(), -1);
  std::vector<Vehicle> remaining;
  remaining.reserve(vehicles_.size());
  for (int i = 0; i < static_cast<int>(vehicles_.size()); ++i) {
    if (gone(vehicles_[i])) {
      ReleaseVehicle(i);
      continue;
    }
    new_index[i] = static_cast<int>(remaining.size());
    remaining.push_back(std::move(vehicles_[i]));
  }
  if (remaining.size() == vehicles_.size()) {
    vehicles_ = std::move(remaining);
    return;
  }
  // The vehicles that remain, in their order; the agents keep theirs (none of them is gone).
  vehicles_ = std::move(remaining);
  for (int& i : active_index_) i = new_index[i];
}

bool MultiAgentEnv::Respawn() {
  // At most one per step, at a free first slot (docs/spec.md 1.5; get_available_respawn_places
  // marks every free place used for the step).
  const bool hard_cap = step_ >= config_.max_episode_steps();
  if (!config_.respawn() || step_ >= config_.respawn_until_step() || hard_cap ||
      static_cast<int>(vehicles_.size()) >= num_agents_)
    return false;
  // MetaDrive 0.2.5 respawns at the slot centre (random_traffic false); pgdrive of 2021
  // jittered respawns too (random_traffic true).
  const bool jitter = config_.pgdrive_2021_rules();
  std::vector<int> order = first_slots_;
  bool counted_no_space = false;
  for (size_t i = 0; i < order.size(); ++i) {
    const size_t j = i + rng_.Below(order.size() - i);
    std::swap(order[i], order[j]);
    // pgdrive's respawn filter of 2021 never matched a parking space (it compared a
    // space's exit road with the spaces' entry roads): respawns came at road ends only.
    if (config_.pgdrive_2021_rules() && map_->spawn_roads[slots_[order[i]].road_index].space >= 0)
      continue;
    if (!SlotFree(slots_[order[i]])) continue;
    if (SpawnAt(slots_[order[i]], jitter, /*assign_destination=*/true)) {
      shared_toll_obs_count_ = 0;  // propose_new_vehicle resets agent0's observation
      return true;
    }
    // Only a road end with every space a destination gets here. pgdrive's filter of 2021
    // left it out of the draw; MetaDrive 0.2.5 draws it and raises in get_parking_space
    // (np_random.choice of nothing, marl_parking_lot.py:55, 195-200), which 8 live road-end
    // cars of 10 agents allow. We leave it out of the draw too, and count the step.
    if (!config_.pgdrive_2021_rules() && !CopoSpaces() && !counted_no_space) {
      ++respawns_without_space_;
      counted_no_space = true;
    }
  }
  return false;
}

void MultiAgentEnv::NextAgents(bool spawned) {
  // The agent list for the next step; continuing agents reuse their final observation.
  const size_t n = batch_.ids.size();
  std::vector<float> next_obs;
  std::vector<AgentId> next_ids;
  std::vector<int> next_index;
  size_t a = 0;
  for (int i = 0; i < static_cast<int>(vehicles_.size()); ++i) {
    const Vehicle& v = vehicles_[i];
    if (v.dead) continue;
    while (a < n && batch_.ids[a] != v.id) ++a;
    next_ids.push_back(v.id);
    next_index.push_back(i);
    if (a < n) {
      next_obs.insert(next_obs.end(), batch_.obs.begin() + a * obs_dim_,
                      batch_.obs.begin() + (a + 1) * obs_dim_);
    } else {
      if (spawned) {
        RebuildBoxes();
        spawned = false;
      }
      next_obs.resize(next_obs.size() + obs_dim_);
      Observe(i, &next_obs[next_obs.size() - obs_dim_]);
    }
  }
  active_ids_ = std::move(next_ids);
  active_index_ = std::move(next_index);
  active_obs_ = std::move(next_obs);
  // MultiAgentMetaDrive.step: the episode ends when no agent is left to act (a respawn of
  // this step counts), or at the hard cap (5 x horizon).
  const bool hard_cap = step_ >= config_.max_episode_steps();
  done_ = hard_cap || active_ids_.empty();
}

const Vehicle* MultiAgentEnv::FindVehicle(AgentId id) const {
  for (const Vehicle& v : vehicles_)
    if (v.id == id) return &v;
  return nullptr;
}

uint64_t HashStep(uint64_t h, const StepBatch& step) {
  Fnv1a f;
  f.Add(h);
  for (size_t i = 0; i < step.ids.size(); ++i) {
    f.Add(step.ids[i]);
    f.Add(step.info[i].pos.x);
    f.Add(step.info[i].pos.y);
    f.Add(step.info[i].heading);
    f.Add(step.reward[i]);
    f.Add(static_cast<uint8_t>(step.info[i].event));
  }
  return f.digest();
}

}  // namespace copo::sim
