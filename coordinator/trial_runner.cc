#include "coordinator/trial_runner.h"

#include <google/protobuf/util/json_util.h>
#include <google/protobuf/util/message_differencer.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "common/config/trial_file.h"
#include "coordinator/process.h"
#include "learner/algorithm.h"
#include "learner/server.h"
#include "render/render.h"
#include "rollout_worker/episode_runner.h"
#include "rollout_worker/policy.h"
#include "sim/env.h"
#include "sim/episode_log.h"

namespace copo::coordinator {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// The last row of progress.csv as column -> text.
std::vector<std::pair<std::string, std::string>> LastProgressRow(const std::string& path) {
  std::ifstream f(path);
  std::string header, line, last;
  std::getline(f, header);
  while (std::getline(f, line))
    if (!line.empty()) last = line;
  std::vector<std::pair<std::string, std::string>> row;
  if (last.empty()) return row;
  std::stringstream hs(header), ls(last);
  std::string h, v;
  while (std::getline(hs, h, ',')) {
    if (!std::getline(ls, v, ',')) v.clear();
    row.push_back({h, v});
  }
  return row;
}

std::string Field(const std::vector<std::pair<std::string, std::string>>& row, const char* name) {
  for (const auto& [k, v] : row)
    if (k == name) return v;
  return "";
}

std::string Duration(double s) {
  char buf[32];
  if (s < 120)
    std::snprintf(buf, sizeof(buf), "%.0fs", s);
  else if (s < 7200)
    std::snprintf(buf, sizeof(buf), "%.0fm", s / 60);
  else
    std::snprintf(buf, sizeof(buf), "%.1fh", s / 3600);
  return buf;
}

Status DrawFinalEpisode(const proto::TrialConfig& trial, const std::string& png) {
  auto ckpt = learner::ReadLatestCheckpoint(trial.out_dir());
  if (!ckpt.ok()) return ckpt.status();
  auto env = sim::MultiAgentEnv::Create(trial.env());
  if (!env.ok()) return env.status();
  auto policy = worker::LearnedPolicy::FromCheckpoint(ckpt.value(), *env.value());
  if (!policy.ok()) return policy.status();
  sim::EpisodeRecorder recorder;
  worker::EpisodeHooks hooks;
  hooks.after_reset = [&](const sim::MultiAgentEnv& e) { recorder.Begin(e); };
  hooks.after_step = [&](const sim::MultiAgentEnv& e) { recorder.Record(e); };
  const uint64_t seed = 1000000 + trial.algorithm().seed();
  const worker::EpisodeResult r = worker::RunEpisode(*env.value(), *policy.value(), seed, hooks);
  render::RenderOptions ro;
  ro.seed = seed;
  ro.note = trial.algorithm().name() + " after " + std::to_string(ckpt->env_steps()) + " env steps";
  if (Status s = render::RenderTrajectories(env.value()->map(), env.value()->vehicle_params(),
                                            recorder.Take(), ro, png);
      !s.ok())
    return s;
  std::printf("one test episode of the trained population: success rate %.3f, %d agents -> %s\n",
              r.success_rate(), r.agents, png.c_str());
  return Status::Ok();
}

}  // namespace

StatusOr<proto::TrialConfig> ResolveTrial(const TrainOptions& opt) {
  if (opt.out.empty()) return Status::Invalid("--out is required");
  if (opt.workers < 1 || opt.workers > 64) return Status::Invalid("--workers must be in 1 .. 64");
  if (opt.steps < 1) return Status::Invalid("--steps must be positive");
  proto::TrialConfig trial;
  trial.mutable_env()->set_scenario(opt.scenario);
  trial.mutable_env()->set_num_agents(opt.agents);
  if (opt.episode_steps > 0) {
    trial.mutable_env()->set_max_episode_steps(opt.episode_steps);
    trial.mutable_env()->set_respawn_until_step(opt.episode_steps);
  }
  if (opt.batch_steps < 1) return Status::Invalid("--batch-steps must be positive");
  trial.set_train_batch_env_steps(opt.batch_steps);
  auto env = sim::MultiAgentEnv::Create(trial.env());
  if (!env.ok()) return env.status();
  *trial.mutable_env() = env.value()->config();  // with the scenario's defaults filled in
  proto::AlgorithmConfig* a = trial.mutable_algorithm();
  a->set_name(opt.algorithm);
  a->set_seed(opt.seed);
  a->set_threads(opt.learner_threads);
  if (auto t = learner::TraitsOf(opt.algorithm); !t.ok()) return t.status();
  trial.set_total_env_steps(opt.steps);
  trial.set_workers(opt.workers);
  trial.set_checkpoint_every(opt.checkpoint_every);
  trial.set_out_dir(fs::absolute(opt.out).lexically_normal().string());
  if (!opt.keys.empty()) trial.set_keys_dir(fs::absolute(opt.keys).lexically_normal().string());
  trial.set_obs_dim(env.value()->obs_dim());
  trial.set_extra_dim(learner::CriticExtraDim(*a, env.value()->obs_dim()));
  if (trial.extra_dim() < 0) return Status::Invalid("unknown mfpo_critic " + a->mfpo_critic());
  return trial;
}

Status RunTrial(const TrainOptions& opt) {
  auto resolved = ResolveTrial(opt);
  if (!resolved.ok()) return resolved.status();
  proto::TrialConfig trial = resolved.value();
  const fs::path out(trial.out_dir());
  const fs::path params = out / "params.txtpb";
  std::error_code ec;
  if (fs::exists(params)) {
    auto stored = config::ReadTrialFile(params.string());
    if (!stored.ok()) return stored.status();
    // The budget may grow on resume; everything else must match.
    proto::TrialConfig a = stored.value(), b = trial;
    a.clear_total_env_steps();
    b.clear_total_env_steps();
    if (!google::protobuf::util::MessageDifferencer::Equals(a, b))
      return Status::Invalid("results folder " + out.string() +
                             " holds another trial (its params.txtpb differs); use another --out");
    if (!opt.resume)
      return Status::Invalid(
          "results folder " + out.string() +
          " already has results; add --resume to continue, or use another --out");
  } else if (opt.resume) {
    return Status::NotFound("nothing to resume: " + params.string() + " is missing");
  }
  fs::create_directories(out / "logs", ec);
  if (ec) return Status::IoError("cannot create " + (out / "logs").string() + ": " + ec.message());
  if (Status s = config::WriteTrialFile(params.string(), trial); !s.ok()) return s;
  {
    std::string json;
    google::protobuf::util::JsonPrintOptions jopt;
    jopt.add_whitespace = true;
    jopt.preserve_proto_field_names = true;
    jopt.always_print_primitive_fields = true;
    (void)google::protobuf::util::MessageToJsonString(trial, &json, jopt);
    std::ofstream(out / "params.json") << json;
  }

  const std::string bin = ExecutableDir();
  const std::string endpoints = (out / "learner.endpoints").string();
  bool resume_learner = opt.resume && fs::exists(out / "checkpoints" / "latest");
  pid_t learner = -1;
  std::vector<pid_t> workers(trial.workers(), -1);
  int learner_restarts = 0, worker_restarts = 0;

  auto start_learner = [&]() -> Status {
    fs::remove(endpoints, ec);
    std::vector<std::string> argv = {bin + "/copo-learner", "--trial", params.string()};
    if (resume_learner) argv.push_back("--resume");
    if (!opt.record.empty()) argv.insert(argv.end(), {"--record", opt.record});
    auto pid = Spawn(argv, (out / "logs" / "learner.log").string());
    if (!pid.ok()) return pid.status();
    learner = pid.value();
    for (int waited = 0; !fs::exists(endpoints); waited += 50) {
      int code;
      if (Exited(learner, &code))
        return Status::Invalid("the learner stopped at start (exit " + std::to_string(code) +
                               "): " + Tail((out / "logs" / "learner.log").string(), 3));
      if (waited > 60000) return Status::IoError("the learner did not come up in 60 s");
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return Status::Ok();
  };
  auto start_worker = [&](int i) -> Status {
    auto pid = Spawn({bin + "/copo-worker", "--trial", params.string(), "--endpoints", endpoints,
                      "--index", std::to_string(i)},
                     (out / "logs" / ("worker_" + std::to_string(i) + ".log")).string());
    if (!pid.ok()) return pid.status();
    workers[i] = pid.value();
    return Status::Ok();
  };
  auto stop_workers = [&] {
    for (pid_t& w : workers)
      if (w > 0) {
        Stop(w);
        w = -1;
      }
  };

  if (Status s = start_learner(); !s.ok()) return s;
  for (int i = 0; i < trial.workers(); ++i)
    if (Status s = start_worker(i); !s.ok()) return s;

  const auto t0 = Clock::now();
  const bool tty = isatty(STDOUT_FILENO);
  double last_print = -100;
  Status result = Status::Ok();
  while (true) {
    int code;
    if (Exited(learner, &code)) {
      if (code == 0) break;
      // A crashed learner comes back from its last checkpoint; the workers follow it to
      // its new endpoints.
      if (++learner_restarts > 5) {
        result = Status::Invalid("the learner failed " + std::to_string(learner_restarts) +
                                 " times; see " + (out / "logs" / "learner.log").string());
        break;
      }
      std::fprintf(
          stderr, "\ncopo train: the learner exited (%d); restarting it from its last checkpoint\n",
          code);
      stop_workers();
      resume_learner = fs::exists(out / "checkpoints" / "latest");
      if (Status s = start_learner(); !s.ok()) {
        result = s;
        break;
      }
      for (int i = 0; i < trial.workers(); ++i)
        if (Status s = start_worker(i); !s.ok()) result = s;
      if (!result.ok()) break;
    }
    for (int i = 0; i < trial.workers(); ++i) {
      if (workers[i] > 0 && Exited(workers[i], &code)) {
        workers[i] = -1;
        if (code == 3) {
          // Refused (wrong observation size or schema): restarting would not help.
          result = Status::Invalid(
              "worker " + std::to_string(i) + " was refused: " +
              Tail((out / "logs" / ("worker_" + std::to_string(i) + ".log")).string(), 1));
          break;
        }
        if (code != 0 && ++worker_restarts <= 50) {
          std::fprintf(stderr, "\ncopo train: worker %d exited (%d); restarting it\n", i, code);
          if (Status s = start_worker(i); !s.ok()) result = s;
        }
      }
    }
    if (!result.ok()) break;
    const double now = std::chrono::duration<double>(Clock::now() - t0).count();
    if (opt.progress && now - last_print > (tty ? 0.5 : 10.0)) {
      const auto row = LastProgressRow((out / "progress.csv").string());
      if (!row.empty()) {
        const double steps = std::atof(Field(row, "env_steps").c_str());
        const double rate = std::atof(Field(row, "env_steps_per_s").c_str());
        const std::string sr = Field(row, "success_rate");
        const double eta = rate > 0 ? (trial.total_env_steps() - steps) / rate : 0;
        std::printf("%s%s%s iter %s  steps %.0f/%lld  success %s  %.0f steps/s  ETA %s   %s",
                    tty ? "\r" : "", opt.label.c_str(), opt.label.empty() ? "" : ":",
                    Field(row, "iteration").c_str(), steps,
                    static_cast<long long>(trial.total_env_steps()),
                    sr.empty() ? "-" : sr.substr(0, 5).c_str(), rate, Duration(eta).c_str(),
                    tty ? "" : "\n");
        std::fflush(stdout);
      }
      last_print = now;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  stop_workers();
  if (learner > 0) Stop(learner);
  if (opt.progress) std::printf("\n");
  if (!result.ok()) return result;
  std::printf("trial done: %s (learner restarts %d, worker restarts %d)\n", out.c_str(),
              learner_restarts, worker_restarts);
  if (opt.picture) return DrawFinalEpisode(trial, (out / "trajectories.png").string());
  return Status::Ok();
}

}  // namespace copo::coordinator
