#include "evaluation/agent_table.h"

#include <cmath>
#include <cstdio>
#include <fstream>

namespace copo::evaluation {
namespace {

std::string RouteNames(const sim::RoadNetwork& net, const std::vector<int>& route) {
  std::string out;
  for (int road : route) out += (out.empty() ? "" : " ") + net.road(road).name;
  return out;
}

std::string LaneName(const sim::RoadNetwork& net, int lane) {
  if (lane < 0) return "";
  return net.road(net.lane(lane).road).name + "." + std::to_string(net.lane(lane).index);
}

}  // namespace

void AgentTable::Begin(const sim::MultiAgentEnv& env, int episode, uint64_t seed) {
  episode_ = episode;
  seed_ = seed;
  index_.clear();
  AddNewVehicles(env);
}

void AgentTable::AddNewVehicles(const sim::MultiAgentEnv& env) {
  const sim::RoadNetwork& net = env.map().net;
  for (const sim::Vehicle& v : env.vehicles()) {
    if (index_.count(v.id)) continue;
    AgentRecord r;
    r.episode = episode_;
    r.seed = seed_;
    r.id = v.id;
    r.spawn_step = env.episode_step();
    r.spawn_x = v.state.pos.x;
    r.spawn_y = v.state.pos.y;
    if (v.ref_lane >= 0) r.spawn_lane = net.lane(v.ref_lane).index;
    r.route = RouteNames(net, v.route);
    if (!v.route.empty()) r.end_road = net.road(v.route[v.route_index]).name;
    r.end_lane = LaneName(net, v.ref_lane);
    index_[v.id] = rows_.size();
    rows_.push_back(std::move(r));
  }
}

void AgentTable::Record(const sim::MultiAgentEnv& env) {
  const sim::RoadNetwork& net = env.map().net;
  const sim::StepBatch& b = env.last_step();
  for (size_t a = 0; a < b.ids.size(); ++a) {
    const auto it = index_.find(b.ids[a]);
    if (it == index_.end()) continue;
    AgentRecord& r = rows_[it->second];
    const sim::AgentInfo& info = b.info[a];
    if (const sim::Vehicle* v = env.FindVehicle(r.id); v != nullptr && v->hit_vehicle) {
      if (r.car_contact_steps++ == 0) r.first_contact_step = env.episode_step();
    }
    if (info.event == sim::Event::kNone) continue;
    r.end_step = env.episode_step();
    r.event = info.event;
    r.x = info.pos.x;
    r.y = info.pos.y;
    r.heading = info.heading;
    r.speed = info.speed;
    // A success leaves at once; its road and lane stay those of the step before.
    if (const sim::Vehicle* v = env.FindVehicle(r.id); v != nullptr && !v->route.empty()) {
      r.end_road = net.road(v->route[v->route_index]).name;
      r.end_lane = LaneName(net, v->ref_lane);
    }
    if (info.event == sim::Event::kCrashVehicle) {
      double best = INFINITY;
      for (const sim::Vehicle& o : env.vehicles()) {
        if (o.id == r.id) continue;
        const double d = std::hypot(o.state.pos.x - info.pos.x, o.state.pos.y - info.pos.y);
        if (d < best) best = d, r.partner = o.id;
      }
      if (r.partner >= 0) r.partner_distance = best;
    }
  }
  // Live agents' road and lane, for a success whose vehicle is gone when it is read.
  for (const sim::Vehicle& v : env.vehicles()) {
    const auto it = index_.find(v.id);
    if (it == index_.end() || v.dead || v.route.empty()) continue;
    rows_[it->second].end_road = net.road(v.route[v.route_index]).name;
    rows_[it->second].end_lane = LaneName(net, v.ref_lane);
  }
  AddNewVehicles(env);
}

Status AgentTable::WriteCsv(const std::string& path) const {
  std::ofstream out(path);
  if (!out) return Status::IoError("cannot write " + path);
  out << "episode,seed,agent,spawn_step,spawn_x,spawn_y,spawn_lane,route,end_step,event,x,y,"
         "heading,speed,end_road,end_lane,partner,partner_distance,car_contact_steps,"
         "first_contact_step\n";
  char buf[512];
  for (const AgentRecord& r : rows_) {
    std::snprintf(
        buf, sizeof(buf),
        "%d,%llu,%lld,%d,%.3f,%.3f,%d,%s,%d,%s,%.3f,%.3f,%.4f,%.3f,%s,%s,%lld,%.3f,%d,%d\n",
        r.episode, static_cast<unsigned long long>(r.seed), static_cast<long long>(r.id),
        r.spawn_step, r.spawn_x, r.spawn_y, r.spawn_lane, r.route.c_str(), r.end_step,
        sim::EventName(r.event), r.x, r.y, r.heading, r.speed, r.end_road.c_str(),
        r.end_lane.c_str(), static_cast<long long>(r.partner), r.partner_distance,
        r.car_contact_steps, r.first_contact_step);
    out << buf;
  }
  out.flush();
  if (!out) return Status::IoError("cannot write " + path);
  return Status::Ok();
}

}  // namespace copo::evaluation
