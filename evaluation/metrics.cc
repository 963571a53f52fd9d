#include "evaluation/metrics.h"

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <fstream>

#include "common/nn/blas_bench.h"

namespace copo::evaluation {
namespace {

// printf into a string; the attribute lets the compiler check every format against its
// arguments.
[[gnu::format(printf, 1, 2)]] std::string Format(const char* fmt, ...) {
  char buf[1024];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buf, sizeof(buf), fmt, args);
  va_end(args);
  return buf;
}

std::string JsonString(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      out += Format("\\u%04x", c);
    } else {
      out += c;
    }
  }
  return out + "\"";
}

}  // namespace

EpisodeCounts CountLog(const sim::EpisodeLog& log,
                       const std::function<bool(sim::AgentId)>& is_heuristic) {
  const sim::EpisodeSummary sum = sim::Summarize(log);
  EpisodeCounts c;
  c.length = log.num_steps;
  c.agents = sum.agents;
  c.successes = sum.success;
  c.crash_vehicle = sum.crash_vehicle;
  c.crash_object = sum.crash_object;
  c.out_of_road = sum.out_of_road;
  c.horizon = sum.horizon;
  c.unfinished = sum.unfinished;
  c.learned_agents = c.agents;
  c.learned_successes = c.successes;
  if (is_heuristic) {
    c.learned_agents = c.learned_successes = 0;
    for (const sim::AgentTrack& t : sim::BuildTracks(log)) {
      if (is_heuristic(t.id)) continue;
      ++c.learned_agents;
      c.learned_successes += t.end == sim::Event::kSuccess;
    }
  }
  return c;
}

EpisodeScore Score(const EpisodeCounts& counts) {
  EpisodeScore s;
  s.counts = counts;
  s.success_rate = counts.agents > 0 ? static_cast<double>(counts.successes) / counts.agents : 0;
  s.efficiency = counts.length > 0
                     ? static_cast<double>(counts.successes - counts.failures()) / counts.length
                     : 0;
  s.safety = counts.failures();
  s.learned_success_rate =
      counts.learned_agents > 0
          ? static_cast<double>(counts.learned_successes) / counts.learned_agents
          : 0;
  return s;
}

Stat MeanStd(const std::vector<double>& values) {
  Stat s;
  if (values.empty()) return s;
  for (double v : values) s.mean += v;
  s.mean /= values.size();
  for (double v : values) s.std += (v - s.mean) * (v - s.mean);
  s.std = std::sqrt(s.std / values.size());
  return s;
}

EvalSummary Summarise(const std::vector<EpisodeScore>& scores) {
  std::vector<double> success, efficiency, safety, length, agents, learned;
  EvalSummary sum;
  for (const EpisodeScore& s : scores) {
    success.push_back(s.success_rate);
    efficiency.push_back(s.efficiency);
    safety.push_back(s.safety);
    length.push_back(s.counts.length);
    agents.push_back(s.counts.agents);
    learned.push_back(s.learned_success_rate);
    sum.hash = sum.hash * 1099511628211ULL ^ s.hash;
  }
  sum.episodes = static_cast<int>(scores.size());
  sum.success_rate = MeanStd(success);
  sum.efficiency = MeanStd(efficiency);
  sum.safety = MeanStd(safety);
  sum.length = MeanStd(length);
  sum.agents = MeanStd(agents);
  sum.learned_success_rate = MeanStd(learned);
  return sum;
}

std::string EpisodeText(const EpisodeScore& s) {
  const EpisodeCounts& c = s.counts;
  return Format(
      "episode %d (seed %llu): success %.3f  efficiency %.4f  safety %.0f  length %d  agents %d"
      "  [crash_vehicle %d crash_object %d out_of_road %d horizon %d]  hash %016llx",
      s.episode, static_cast<unsigned long long>(s.seed), s.success_rate, s.efficiency, s.safety,
      c.length, c.agents, c.crash_vehicle, c.crash_object, c.out_of_road, c.horizon,
      static_cast<unsigned long long>(s.hash));
}

std::string SummaryText(const EvalLabel& label, const EvalSummary& sum) {
  const std::string learned =
      label.test.find("heuristic_fraction") == std::string::npos
          ? ""
          : Format(", learned vehicles' success rate %.3f +- %.3f", sum.learned_success_rate.mean,
                   sum.learned_success_rate.std);
  return Format(
      "%s / %s%s%s over %d episodes: success rate %.3f +- %.3f, efficiency %.4f +- %.4f, "
      "safety %.2f +- %.2f, length %.0f, agents %.1f%s, hash %016llx",
      label.scenario.c_str(), label.policy.c_str(), label.test.empty() ? "" : " / ",
      label.test.c_str(), sum.episodes, sum.success_rate.mean, sum.success_rate.std,
      sum.efficiency.mean, sum.efficiency.std, sum.safety.mean, sum.safety.std, sum.length.mean,
      sum.agents.mean, learned.c_str(), static_cast<unsigned long long>(sum.hash));
}

std::string EpisodeJson(const EpisodeScore& s) {
  const EpisodeCounts& c = s.counts;
  return Format(
      "{\"episode\":%d,\"seed\":%llu,\"success_rate\":%.6f,\"efficiency\":%.6f,\"safety\":%.0f,"
      "\"length\":%d,\"agents\":%d,\"successes\":%d,\"crash_vehicle\":%d,\"crash_object\":%d,"
      "\"out_of_road\":%d,\"horizon\":%d,\"learned_agents\":%d,\"learned_successes\":%d,"
      "\"learned_success_rate\":%.6f,\"hash\":\"%016llx\"}",
      s.episode, static_cast<unsigned long long>(s.seed), s.success_rate, s.efficiency, s.safety,
      c.length, c.agents, c.successes, c.crash_vehicle, c.crash_object, c.out_of_road, c.horizon,
      c.learned_agents, c.learned_successes, s.learned_success_rate,
      static_cast<unsigned long long>(s.hash));
}

std::string SummaryJson(const EvalLabel& label, const EvalSummary& sum) {
  return "{\"summary\":true,\"scenario\":" + JsonString(label.scenario) +
         ",\"policy\":" + JsonString(label.policy) + ",\"test\":" + JsonString(label.test) +
         Format(
             ",\"episodes\":%d,\"success_rate_mean\":%.6f,\"success_rate_std\":%.6f,"
             "\"efficiency_mean\":%.6f,\"efficiency_std\":%.6f,\"safety_mean\":%.4f,"
             "\"safety_std\":%.4f,\"length_mean\":%.2f,\"agents_mean\":%.2f,"
             "\"learned_success_rate_mean\":%.6f,\"learned_success_rate_std\":%.6f,"
             "\"hash\":\"%016llx\"",
             sum.episodes, sum.success_rate.mean, sum.success_rate.std, sum.efficiency.mean,
             sum.efficiency.std, sum.safety.mean, sum.safety.std, sum.length.mean, sum.agents.mean,
             sum.learned_success_rate.mean, sum.learned_success_rate.std,
             static_cast<unsigned long long>(sum.hash)) +
         // The hash holds for this OpenBLAS kernel: the policy's sums round by it.
         ",\"blas_core\":" + JsonString(nn::BlasCoreName()) + "}";
}

Status WriteCsv(const std::string& path, const std::vector<EpisodeScore>& scores,
                const EvalSummary& sum) {
  std::ofstream f(path);
  if (!f) return Status::IoError("cannot write " + path);
  f << "episode,seed,success_rate,efficiency,safety,length,agents,successes,crash_vehicle,"
       "crash_object,out_of_road,horizon,learned_agents,learned_successes,learned_success_rate\n";
  for (const EpisodeScore& s : scores) {
    const EpisodeCounts& c = s.counts;
    f << Format("%d,%llu,%.6f,%.6f,%.0f,%d,%d,%d,%d,%d,%d,%d,%d,%d,%.6f\n", s.episode,
                static_cast<unsigned long long>(s.seed), s.success_rate, s.efficiency, s.safety,
                c.length, c.agents, c.successes, c.crash_vehicle, c.crash_object, c.out_of_road,
                c.horizon, c.learned_agents, c.learned_successes, s.learned_success_rate);
  }
  f << Format("mean,,%.6f,%.6f,%.4f,%.2f,%.2f,,,,,,,,%.6f\n", sum.success_rate.mean,
              sum.efficiency.mean, sum.safety.mean, sum.length.mean, sum.agents.mean,
              sum.learned_success_rate.mean);
  f << Format("std,,%.6f,%.6f,%.4f,%.2f,%.2f,,,,,,,,%.6f\n", sum.success_rate.std,
              sum.efficiency.std, sum.safety.std, sum.length.std, sum.agents.std,
              sum.learned_success_rate.std);
  f.close();
  if (!f) return Status::IoError("cannot write " + path);
  return Status::Ok();
}

Status WriteJson(const std::string& path, const EvalLabel& label,
                 const std::vector<EpisodeScore>& scores, const EvalSummary& sum) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp);
    if (!f) return Status::IoError("cannot write " + tmp);
    f << "{\"summary\":" << SummaryJson(label, sum) << ",\n\"episodes\":[\n";
    for (size_t i = 0; i < scores.size(); ++i)
      f << EpisodeJson(scores[i]) << (i + 1 < scores.size() ? ",\n" : "\n");
    f << "]}\n";
    if (!f) return Status::IoError("cannot write " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) return Status::IoError("cannot write " + path);
  return Status::Ok();
}

}  // namespace copo::evaluation
