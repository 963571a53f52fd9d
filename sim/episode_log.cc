#include "sim/episode_log.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace copo::sim {

double EpisodeSummary::SuccessRate() const {
  const int ended = agents - unfinished;
  return ended > 0 ? static_cast<double>(success) / ended : 0.0;
}

EpisodeSummary Summarize(const EpisodeLog& log) {
  EpisodeSummary sum;
  for (const AgentTrack& t : BuildTracks(log)) {
    ++sum.agents;
    switch (t.end) {
      case Event::kSuccess:
        ++sum.success;
        break;
      case Event::kCrashVehicle:
        ++sum.crash_vehicle;
        break;
      case Event::kCrashObject:
        ++sum.crash_object;
        break;
      case Event::kOutOfRoad:
        ++sum.out_of_road;
        break;
      case Event::kHorizon:
        ++sum.horizon;
        break;
      case Event::kNone:
        ++sum.unfinished;
        break;
    }
  }
  return sum;
}

std::vector<AgentTrack> BuildTracks(const EpisodeLog& log) {
  std::vector<int> order(log.rows.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  // Stable: rows are already in step order, so each agent's rows stay in step order.
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return log.rows[a].id < log.rows[b].id; });
  std::vector<AgentTrack> tracks;
  for (int i : order) {
    const LogRow& r = log.rows[i];
    if (tracks.empty() || tracks.back().id != r.id) {
      tracks.emplace_back();
      tracks.back().id = r.id;
      tracks.back().first_step = r.step;
    }
    AgentTrack& t = tracks.back();
    t.rows.push_back(i);
    t.last_step = r.step;
    t.end = r.event;
  }
  return tracks;
}

void EpisodeRecorder::Begin(const MultiAgentEnv& env) {
  log_ = EpisodeLog();
  log_.scenario = env.map().name;
  // MetaDrive's delay_done counts the step the agent ended on (see MultiAgentEnv).
  log_.dead_steps = std::max(
      0, static_cast<int>(std::lround(env.config().dead_vehicle_time_s() / kStepSeconds)) - 1);
  log_.num_steps = env.episode_step();
  max_id_ = -1;
  for (const Vehicle& v : env.vehicles()) {
    const VehicleState& s = v.state;
    log_.rows.push_back(
        {env.episode_step(), v.id, s.pos.x, s.pos.y, s.heading, s.speed, v.event, true});
    max_id_ = std::max(max_id_, v.id);
  }
}

void EpisodeRecorder::Record(const MultiAgentEnv& env) {
  Record(env.last_step(), env.episode_step());
  for (const Vehicle& v : env.vehicles()) {
    if (v.id <= max_id_) continue;
    const VehicleState& s = v.state;
    log_.rows.push_back(
        {env.episode_step(), v.id, s.pos.x, s.pos.y, s.heading, s.speed, v.event, true});
    max_id_ = v.id;
  }
}

void EpisodeRecorder::Record(const StepBatch& batch, int step) {
  for (size_t a = 0; a < batch.ids.size(); ++a) {
    const AgentInfo& info = batch.info[a];
    log_.rows.push_back(
        {step, batch.ids[a], info.pos.x, info.pos.y, info.heading, info.speed, info.event, false});
    max_id_ = std::max(max_id_, batch.ids[a]);
  }
  log_.num_steps = std::max(log_.num_steps, step);
}

EpisodeLog EpisodeRecorder::Take() {
  EpisodeLog out = std::move(log_);
  log_ = EpisodeLog();
  max_id_ = -1;
  return out;
}

}  // namespace copo::sim
