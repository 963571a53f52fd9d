#include "coordinator/trial_runner.h"

#include <fcntl.h>
#include <google/protobuf/util/json_util.h>
#include <google/protobuf/util/message_differencer.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <thread>

#include "common/config/profiles.h"
#include "common/config/trial_file.h"
#include "common/config/trial_settings.h"
#include "common/logging/log.h"
#include "common/results_lock.h"
#include "common/transport/keys.h"
#include "coordinator/process.h"
#include "coordinator/shorthands.h"
#include "learner/algorithm.h"
#include "learner/checkpoint.h"
#include "learner/results_files.h"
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
  const std::vector<std::string> names = learner::CsvCells(header), cells = learner::CsvCells(last);
  for (size_t i = 0; i < names.size(); ++i)
    row.push_back({names[i], i < cells.size() ? cells[i] : ""});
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

// Files only a trial's learner writes: a folder holding any of them holds results.
bool HoldsResults(const fs::path& out) {
  std::error_code ec;
  for (const char* f : {"progress.csv", "result.json", "checkpoints"})
    if (fs::exists(out / f, ec)) return true;
  return false;
}

// Whether the learner ever wrote a checkpoint here (its checkpoint 0 comes first of all).
bool HasCheckpoint(const fs::path& out) {
  std::error_code ec;
  if (fs::exists(out / "checkpoints" / "latest", ec)) return true;
  for (fs::directory_iterator it(out / "checkpoints", ec), end; !ec && it != end; it.increment(ec))
    if (it->path().filename().string().rfind("checkpoint_", 0) == 0) return true;
  return false;
}

// What a run that never reached a checkpoint wrote (the logs stay), so that the same
// command, or --resume, starts the trial cleanly.
void ForgetUnstarted(const fs::path& out) {
  std::error_code ec;
  for (const char* f : {"params.txtpb", "params.json", "progress.csv", "result.json"})
    fs::remove(out / f, ec);
}

// Marks OUT/keys as made by a run of copo train, for the next run to replace.
constexpr const char* kRunKeysMark = ".made-by-copo-train";

// What the learner would refuse at its start, refused before the results folder is touched:
// a record file it cannot write or that another trial is writing, keys that let no worker in.
Status CheckBeforeWriting(const TrainOptions& opt, const proto::TrialConfig& trial) {
  std::error_code ec;
  if (!opt.record.empty()) {
    const fs::path record = fs::absolute(opt.record).lexically_normal();
    if (fs::is_directory(record, ec))
      return Status::Invalid("--record " + opt.record + " is a folder; give a file in it");
    if (!fs::is_directory(record.parent_path(), ec))
      return Status::NotFound("--record " + opt.record + ": the folder " +
                              record.parent_path().string() + " does not exist");
    // The writer's own lock (common/transport/stream_file.h): looked at, not kept.
    const int fd = ::open(record.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd >= 0) {
      const bool busy = ::flock(fd, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK;
      ::close(fd);
      if (busy)
        return Status::Busy("--record " + opt.record +
                            " is being written by another trial; record to another file");
    }
  }
  // The run's own keys go to OUT/keys (RunTrial): keys someone else put there stay.
  const fs::path run_keys = fs::path(trial.out_dir()) / "keys";
  if (trial.keys_dir().empty() && fs::exists(run_keys, ec) &&
      !fs::exists(run_keys / kRunKeysMark, ec))
    return Status::Invalid(run_keys.string() + " holds keys copo train did not make; give them " +
                           "with --keys " + run_keys.string() + ", or move them");
  const std::string& keys = trial.keys_dir();  // --keys, or the stored trial's
  if (!keys.empty()) {
    auto server = config::ServerSecurity(keys);
    if (!server.ok()) return server.status();
    if (server->authorised_clients.empty() && !trial.allow_any_client())
      return Status::Refused("no worker key is authorised in " + keys +
                             "/authorized: every worker would be refused (add their .pub files, "
                             "or set allow_any_client in the trial)");
    if (auto client = config::ClientSecurity(keys); !client.ok()) return client.status();
  }
  return Status::Ok();
}

// Exits of a learner that a restart may cure: a crash, a peer that went away, a signal.
bool Restartable(int code) {
  return code == exit_code::kCrash || code == exit_code::kUnavailable || code > 128;
}

// Exits of a worker that a restart cannot cure: bad input, refused (observation size,
// weights that do not fit), a file missing or corrupt, a folder held by another.
bool WorkerCannotRecover(int code) {
  return code == exit_code::kInvalid || code == exit_code::kRefused ||
         code == exit_code::kNotFound || code == exit_code::kCorrupt || code == exit_code::kBusy;
}

// The command that continues this trial: the folder holds the trial, so --out and --resume
// are all it needs (plus what is not part of the trial: the record, the picture).
std::string ResumeCommand(const TrainOptions& opt, const proto::TrialConfig& trial) {
  std::string c = "copo train --out " + ShellQuote(trial.out_dir()) + " --resume";
  if (!opt.record.empty()) c += " --record " + ShellQuote(opt.record);
  if (!opt.picture) c += " --no-picture";
  return c;
}

// "iteration 3, 768 of 3072 env steps" of the latest checkpoint, or why there is none.
std::string CheckpointPlace(const proto::TrialConfig& trial) {
  auto ckpt = learner::ReadLatestCheckpoint(trial.out_dir());
  if (!ckpt.ok()) return ckpt.status().message();
  return "iteration " + std::to_string(ckpt->iteration()) + ", " +
         std::to_string(ckpt->env_steps()) + " of " + std::to_string(trial.total_env_steps()) +
         " env steps";
}

}  // namespace

namespace {

// Over `trial`: the settings profile, the settings file, the shorthands, then the
// assignments; then what the
// scenario decides (its defaults, the observation size, the critic extras), every field written
// out, and every range checked.
StatusOr<proto::TrialConfig> Settle(proto::TrialConfig trial, const TrainOptions& opt) {
  if (!opt.settings.empty())
    if (Status s = config::MergeProfile(opt.settings, &trial); !s.ok()) return s;
  if (!opt.config.empty())
    if (Status s = config::MergeSettingsFile(opt.config, &trial); !s.ok()) return s;
  if (Status s = ApplyShorthands(opt.shorthands, &trial); !s.ok()) return s;
  for (const std::string& a : opt.sets)
    if (Status s = config::SetField(&trial, a); !s.ok()) return s;
  if (Status s = config::ValidateTrial(trial); !s.ok()) return s;
  auto env = sim::MultiAgentEnv::Create(trial.env());
  if (!env.ok()) return env.status();
  *trial.mutable_env() = env.value()->config();  // with the scenario's defaults filled in
  if (auto t = learner::TraitsOf(trial.algorithm().name()); !t.ok()) return t.status();
  trial.set_obs_dim(env.value()->obs_dim());
  trial.set_extra_dim(learner::CriticExtraDim(trial.algorithm(), env.value()->obs_dim()));
  if (trial.extra_dim() < 0) return Status::Invalid("the MFPO critic input does not fit");
  // Written out whole, so that a default changed by a later version cannot change a
  // stored trial under a resume.
  config::SetDefaultsExplicitly(&trial);
  if (Status s = config::ValidateTrial(trial); !s.ok()) return s;
  return trial;
}

}  // namespace

StatusOr<proto::TrialConfig> ResolveTrial(const TrainOptions& opt) {
  if (opt.out.empty()) return Status::Invalid("--out is required");
  proto::TrialConfig trial;
  trial.set_out_dir(fs::absolute(opt.out).lexically_normal().string());
  if (!opt.keys.empty()) trial.set_keys_dir(fs::absolute(opt.keys).lexically_normal().string());
  return Settle(std::move(trial), opt);
}

std::vector<std::string> SettingsThatDiffer(proto::TrialConfig was, proto::TrialConfig now) {
  // What may change on a resume: the budget (it may grow), and how the trial is run rather
  // than what it is (the batch does not depend on the number of workers).
  for (proto::TrialConfig* t : {&was, &now}) {
    t->clear_total_env_steps();
    t->clear_out_dir();
    t->clear_keys_dir();
    t->clear_workers();
    t->clear_keep_checkpoints();
    t->clear_learner_address();
    t->clear_learner_port();
    config::SetDefaultsExplicitly(t);
    // Settings that train alike are one trial (BY_ALGORITHM is the clipped change for CoPO).
    if (auto traits = learner::TraitsOf(t->algorithm().name()); traits.ok())
      *t->mutable_algorithm() = learner::ResolvedSettings(t->algorithm(), traits.value());
  }
  return config::DifferingFields(was, now);
}

StatusOr<proto::TrialConfig> ResolveResume(const TrainOptions& opt,
                                           const proto::TrialConfig& stored) {
  proto::TrialConfig trial = stored;
  // A moved folder is the same trial.
  trial.set_out_dir(fs::absolute(opt.out).lexically_normal().string());
  if (!opt.keys.empty()) trial.set_keys_dir(fs::absolute(opt.keys).lexically_normal().string());
  auto settled = Settle(std::move(trial), opt);
  if (!settled.ok()) return settled.status();
  const std::vector<std::string> differ = SettingsThatDiffer(stored, settled.value());
  if (!differ.empty()) {
    std::string names;
    for (const auto& d : differ) names += (names.empty() ? "" : ", ") + d;
    return Status::Invalid("--resume: " + names + (differ.size() == 1 ? " differs" : " differ") +
                           " from the trial in " + stored.out_dir() +
                           " (a resume continues that trial: only --steps, --workers and "
                           "--keep-checkpoints may change; --out and --resume alone are enough)");
  }
  return settled;
}

Status RunTrial(const TrainOptions& opt) {
  if (opt.out.empty()) return Status::Invalid("--out is required");
  const fs::path out = fs::absolute(opt.out).lexically_normal();
  // On --resume the trial is the folder's: the command line may only add to the budget.
  StatusOr<proto::TrialConfig> resolved = Status::NotFound("");
  if (opt.resume && fs::exists(out / "params.txtpb")) {
    auto stored = config::ReadStoredTrial((out / "params.txtpb").string());
    if (!stored.ok()) return stored.status();
    resolved = ResolveResume(opt, stored.value());
  } else {
    resolved = ResolveTrial(opt);
  }
  if (!resolved.ok()) return resolved.status();
  proto::TrialConfig trial = resolved.value();
  const fs::path params = out / "params.txtpb";
  const fs::path learner_log = out / "logs" / "learner.log";
  const fs::path learner_stderr = out / "logs" / "learner.stderr";
  // The children log to their files only (no copy of every line in their .stderr), at this
  // process's level.
  const std::vector<std::string> log_args = {"--no-console-log", "--log-level",
                                             logging::LevelName(logging::CurrentLevel())};
  std::error_code ec;
  // What can be refused without the lock is refused before the folder is touched.
  if (!fs::exists(params, ec)) {
    if (opt.resume)
      return Status::NotFound("nothing to resume: " + params.string() + " is missing");
    if (HoldsResults(out))
      return Status::Invalid(
          "results folder " + out.string() +
          " holds results but no params.txtpb of a copo trial; use another --out");
  }
  if (Status s = CheckBeforeWriting(opt, trial); !s.ok()) return s;
  fs::create_directories(out, ec);
  if (ec) return Status::IoError("cannot create " + out.string() + ": " + ec.message());
  // One trial at a time in a folder (results_lock.h); held until this function returns.
  auto lock = ResultsLock::Acquire(out.string(), CommandLine());
  if (!lock.ok()) return lock.status();
  // A folder whose learner never wrote its checkpoint 0 (killed while starting, refused its
  // keys) holds no training: it starts afresh, under either command.
  const bool unstarted = fs::exists(params, ec) && !HasCheckpoint(out);
  if (unstarted) {
    logging::Info("copo train: %s holds no checkpoint: starting the trial afresh", out.c_str());
    ForgetUnstarted(out);
  } else if (fs::exists(params, ec)) {
    if (!opt.resume)
      return Status::Invalid(
          "results folder " + out.string() +
          " already has results; add --resume to continue, or use another --out");
    // A resume continues from the latest checkpoint or not at all: starting afresh would
    // quietly throw the trial away.
    if (auto ckpt = learner::ReadLatestCheckpoint(out.string()); !ckpt.ok())
      return ckpt.status().IsCorrupt()
                 ? Status::Corrupt("cannot resume: " + ckpt.status().message())
                 : Status::NotFound("cannot resume: " + ckpt.status().message());
  } else if (opt.resume) {
    return Status::NotFound("nothing to resume: " + params.string() + " is missing");
  } else if (HoldsResults(out)) {
    return Status::Invalid("results folder " + out.string() +
                           " holds results but no params.txtpb of a copo trial; use another --out");
  }
  fs::create_directories(out / "logs", ec);
  if (ec) return Status::IoError("cannot create " + (out / "logs").string() + ": " + ec.message());
  // This supervisor's own lines go to logs/copo.log; each child writes logs/<role>.log itself,
  // and what it prints outside its log (its last error, a crash) goes to logs/<role>.stderr.
  if (Status s = logging::AddFile((out / "logs").string(), "copo"); !s.ok())
    logging::Warn("%s; logging to the console only", s.message().c_str());
  logging::Info("copo train: %s on %s, %lld env steps, %d workers, results in %s%s",
                trial.algorithm().name().c_str(), trial.env().scenario().c_str(),
                static_cast<long long>(trial.total_env_steps()), trial.workers(), out.c_str(),
                opt.resume ? " (resuming)" : "");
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
  bool resume_learner = opt.resume && !unstarted;
  // Who may connect (deploy/README.md, "Security on one box"): the user's keys, or keys of this
  // run's own, made afresh in a folder only its owner can read, so that on a shared box no other
  // user's process can read the weights or push fragments, even over loopback.
  std::vector<std::string> keys_arg;
  const fs::path run_keys = out / "keys";
  struct KeysGuard {
    fs::path dir;
    ~KeysGuard() {
      std::error_code e;
      if (!dir.empty()) fs::remove_all(dir, e);
    }
  } keys_guard;
  if (opt.keys.empty() && trial.keys_dir().empty()) {
    fs::remove_all(run_keys, ec);  // a killed run's (CheckBeforeWriting saw the mark)
    if (Status s = transport::GenerateKeysDir(run_keys.string(), {"worker"}); !s.ok()) return s;
    std::ofstream(run_keys / kRunKeysMark)
        << "keys of one run of copo train, removed when it ends\n";
    keys_guard.dir = run_keys;
    keys_arg = {"--keys", run_keys.string()};
  }
  pid_t learner = -1;
  std::vector<pid_t> workers(trial.workers(), -1);
  int learner_restarts = 0, worker_restarts = 0;
  // From here a signal stops the children in order (the learner first: it tells the
  // workers to stop and keeps its last checkpoint) instead of killing this process.
  const StopSignals signals;
  auto stop_workers = [&] {
    for (pid_t& w : workers)
      if (w > 0) {
        Stop(w);
        w = -1;
      }
  };
  // The learner's exit code, or -1 when there was none to stop. It may be finishing an
  // update: it gets time for that before SIGKILL.
  auto stop_all = [&] {
    int code = -1;
    if (learner > 0) code = Stop(learner, 30000);
    learner = -1;
    stop_workers();
    return code;
  };
  // However this function returns, no child outlives it.
  struct Guard {
    std::function<void()> f;
    ~Guard() { f(); }
  } guard{[&] { stop_all(); }};

  // *start_code: the learner's exit status when it died before it came up, else -1.
  int start_code = -1;
  auto start_learner = [&]() -> Status {
    fs::remove(endpoints, ec);
    start_code = -1;
    std::vector<std::string> argv = {bin + "/copo-learner", "--trial", params.string(), "--lock-fd",
                                     std::to_string(lock->fd())};
    argv.insert(argv.end(), keys_arg.begin(), keys_arg.end());
    if (resume_learner) argv.push_back("--resume");
    if (!opt.record.empty()) argv.insert(argv.end(), {"--record", opt.record});
    argv.insert(argv.end(), log_args.begin(), log_args.end());
    auto pid = Spawn(argv, learner_stderr.string(), lock->fd());
    if (!pid.ok()) return pid.status();
    learner = pid.value();
    logging::Debug("copo train: started the learner (pid %d)", static_cast<int>(learner));
    for (int waited = 0; !fs::exists(endpoints); waited += 50) {
      if (StopSignal()) return Status::Ok();  // the main loop stops it
      int code;
      if (Exited(learner, &code)) {
        learner = -1;
        start_code = code;
        return StatusOfExit(code, "the learner stopped at start (" + ExitKind(code) +
                                      "): " + Tail(learner_stderr.string(), 3));
      }
      if (waited > 60000) return Status::Unavailable("the learner did not come up in 60 s");
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return Status::Ok();
  };
  auto worker_log = [&](int i) {
    return (out / "logs" / ("worker_" + std::to_string(i) + ".log")).string();
  };
  auto worker_stderr = [&](int i) {
    return (out / "logs" / ("worker_" + std::to_string(i) + ".stderr")).string();
  };
  // On a terminal the progress line is being rewritten: a log line starts below it.
  const bool tty = isatty(STDOUT_FILENO);
  auto below_progress = [&] {
    if (opt.progress && tty) {
      std::fputc('\n', stdout);
      std::fflush(stdout);
    }
  };
  auto start_worker = [&](int i) -> Status {
    std::vector<std::string> argv = {bin + "/copo-worker", "--trial", params.string(),
                                     "--endpoints", endpoints};
    argv.insert(argv.end(), keys_arg.begin(), keys_arg.end());
    argv.insert(argv.end(), log_args.begin(), log_args.end());
    argv.insert(argv.end(), {"--index", std::to_string(i)});  // last: scripts look for it there
    auto pid = Spawn(argv, worker_stderr(i));
    if (!pid.ok()) return pid.status();
    workers[i] = pid.value();
    logging::Debug("copo train: started worker %d (pid %d)", i, static_cast<int>(workers[i]));
    return Status::Ok();
  };
  // Rows no checkpoint backs go with a learner that starts from nothing: it writes them again.
  auto forget_rows = [&] {
    resume_learner = fs::exists(out / "checkpoints" / "latest");
    if (!resume_learner) {
      fs::remove(out / "progress.csv", ec);
      fs::remove(out / "result.json", ec);
    }
  };
  // A learner killed while it starts (a second kill during a restart) is restarted like one
  // killed later, from the same budget of restarts.
  auto start_all = [&]() -> Status {
    for (;;) {
      Status s = start_learner();
      if (s.ok()) break;
      if (start_code < 0 || !Restartable(start_code) || StopSignal()) return s;
      if (++learner_restarts > 5)
        return Status::Unavailable("the learner failed " + std::to_string(learner_restarts) +
                                   " times; see " + learner_log.string());
      below_progress();
      logging::Warn("copo train: the learner exited while starting (%s); starting it again",
                    ExitKind(start_code).c_str());
      forget_rows();
    }
    for (int i = 0; i < trial.workers() && !StopSignal(); ++i)
      if (Status s = start_worker(i); !s.ok()) return s;
    return Status::Ok();
  };
  // A learner failure that ends the trial: its kind, its log's last lines, and where the
  // trial could go on from once the cause is fixed.
  auto learner_failure = [&](int code, const std::string& what) {
    std::string msg = what + " (" + ExitKind(code) + "): " + Tail(learner_stderr.string(), 3);
    if (learner::ReadLatestCheckpoint(out.string()).ok())
      msg += "; its last checkpoint is at " + CheckpointPlace(trial) +
             "; resume with: " + ResumeCommand(opt, trial);
    return StatusOfExit(code, msg);
  };

  Status result = start_all();
  const auto t0 = Clock::now();
  double last_print = -100;
  bool done = false;
  while (result.ok() && !StopSignal()) {
    int code;
    if (Exited(learner, &code)) {
      learner = -1;
      if (code == exit_code::kOk) {
        // Success is the checkpoint holding the budget, not the exit code alone.
        auto ckpt = learner::ReadLatestCheckpoint(out.string());
        if (ckpt.ok() && ckpt->env_steps() >= trial.total_env_steps()) {
          done = true;
          break;
        }
        result = Status::Unavailable("the learner exited before its step budget: " +
                                     CheckpointPlace(trial) + "; see " + learner_log.string());
        break;
      }
      // Killed, or gone for a reason a restart may cure (1: a crash, 6: a peer went away):
      // it comes back from its last checkpoint, and the workers follow it to its new
      // endpoints. Anything else (bad config, refused, full disk, corrupt data, a stop
      // that was not ours) would only fail again.
      if (!Restartable(code)) {
        result = learner_failure(code, "the learner failed");
        break;
      }
      if (++learner_restarts > 5) {
        result = Status::Unavailable("the learner failed " + std::to_string(learner_restarts) +
                                     " times; see " + learner_log.string());
        break;
      }
      below_progress();
      logging::Warn("copo train: the learner exited (%s); restarting it from its last checkpoint",
                    ExitKind(code).c_str());
      stop_workers();
      forget_rows();
      result = start_all();
      continue;
    }
    for (int i = 0; i < trial.workers() && result.ok(); ++i) {
      if (workers[i] <= 0 || !Exited(workers[i], &code)) continue;
      workers[i] = -1;
      if (code == exit_code::kOk) continue;  // the learner's STOP: the learner is finishing
      if (WorkerCannotRecover(code)) {
        // The same worker would fail the same way.
        result = StatusOfExit(
            code, "worker " + std::to_string(i) + " was " +
                      (code == exit_code::kRefused ? "refused" : "stopped: " + ExitKind(code)) +
                      ": " + Tail(worker_stderr(i), 1));
      } else if (++worker_restarts > 50) {
        result = Status::Unavailable("workers failed " + std::to_string(worker_restarts) +
                                     " times; see " + worker_log(i));
      } else {
        // Killed, or the learner went quiet (6): a new one joins the learner.
        below_progress();
        logging::Warn("copo train: worker %d exited (%s); restarting it", i,
                      ExitKind(code).c_str());
        result = start_worker(i);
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
  const int sig = StopSignal();
  const int learner_code = stop_all();
  if (opt.progress) std::printf("\n");
  if (sig && !done) {
    auto ckpt = learner::ReadLatestCheckpoint(out.string());
    if (learner_code == 0 && ckpt.ok() && ckpt->env_steps() >= trial.total_env_steps()) {
      // The budget was spent as the signal came: the trial is done, only the picture is not.
      std::printf("trial done: %s (stopped by %s before the final picture)\n", out.c_str(),
                  SignalName(sig).c_str());
      return Status::Ok();
    }
    if (!ckpt.ok()) {
      // Stopped before the learner's first checkpoint: nothing can be resumed; what this run
      // wrote goes (logs stay), so that the same command starts it cleanly.
      ForgetUnstarted(out);
      return Status::Interrupted("interrupted by " + SignalName(sig) +
                                 " before the first checkpoint; nothing to resume: run the same "
                                 "copo train again without --resume");
    }
    return Status::Interrupted("interrupted by " + SignalName(sig) + " at " +
                               CheckpointPlace(trial) +
                               " (the last checkpoint); resume with: " + ResumeCommand(opt, trial));
  }
  if (!result.ok()) {
    // Refused before any checkpoint (bad keys, a busy record): the folder is left as it was.
    if (!HasCheckpoint(out)) ForgetUnstarted(out);
    return result;
  }
  std::printf("trial done: %s (learner restarts %d, worker restarts %d)\n", out.c_str(),
              learner_restarts, worker_restarts);
  if (opt.picture) return DrawFinalEpisode(trial, (out / "trajectories.png").string());
  return Status::Ok();
}

}  // namespace copo::coordinator
