// copo-learner: the learner process. Started by `copo train` on one box, or by a
// cluster's scheduler (then it binds beyond loopback and needs CURVE keys).
// Exit codes are common/status.h's ExitCode: 0 only when the trial's env-step budget is
// spent, 7 when a signal stopped it before, 9 when its results folder is in use.
#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "common/config/trial_file.h"
#include "common/logging/log.h"
#include "common/nn/blas_bench.h"
#include "common/results_lock.h"
#include "learner/server.h"

namespace {
copo::learner::LearnerServer* g_server = nullptr;
void OnSignal(int) {
  if (g_server) g_server->Stop();
}
int Fail(const copo::Status& s) {
  copo::logging::Refusal("copo-learner", s.message());
  return copo::ExitCode(s);
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"copo-learner: pulls fragments, updates the shared policy, publishes weights"};
  std::string trial_path, bind, keys, record, log_level;
  bool resume = false, no_console_log = false;
  int lock_fd = -1;
  app.add_option("--trial", trial_path, "trial file (params.txtpb)")->required();
  app.add_option("--bind", bind, "address to bind, e.g. tcp://0.0.0.0 (default: the trial's)");
  app.add_option("--keys", keys, "CURVE keys directory (required beyond loopback)");
  std::string advertise;
  app.add_option("--advertise", advertise,
                 "the host name or address the workers reach this learner by, written into "
                 "OUT/learner.endpoints (default: the bound address; give it when binding "
                 "tcp://0.0.0.0)");
  app.add_option("--record", record, "tee accepted fragments to this stream file");
  app.add_flag("--resume", resume, "continue from the results folder's latest checkpoint");
  app.add_option("--lock-fd", lock_fd,
                 "an inherited descriptor holding the results folder's lock (set by copo train)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--log-level", log_level,
                 "trace, debug, info, warn, error or off (default: COPO_LOG_LEVEL, else info)");
  app.add_flag("--no-console-log", no_console_log,
               "log to OUT/logs/learner.log only (set by copo train, which keeps stderr apart)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    copo::logging::Refusal("copo-learner", std::string(e.what()) + " (see --help)");
    return copo::ExitCode(copo::Status::Invalid(""));
  }
  const auto level = copo::logging::LevelFrom(log_level);
  if (!level.ok()) return Fail(level.status());
  copo::logging::Start("learner", level.value(), !no_console_log);
  auto trial = copo::config::ReadStoredTrial(trial_path);
  if (!trial.ok()) return Fail(trial.status());
  if (trial->out_dir().empty())  // before the lock, which would land in the working folder
    return Fail(copo::Status::Invalid(trial_path + " has no out_dir (the results folder)"));
  // One trial at a time in a results folder (common/results_lock.h): under copo train
  // the supervisor holds the lock and hands it down; started by hand, we take it.
  copo::ResultsLock lock;
  {
    std::error_code ec;
    std::filesystem::create_directories(trial->out_dir(), ec);
    auto held = lock_fd >= 0 ? copo::ResultsLock::Adopt(lock_fd, trial->out_dir())
                             : copo::ResultsLock::Acquire(trial->out_dir(), copo::CommandLine());
    if (!held.ok()) return Fail(held.status());
    lock = std::move(held.value());
  }
  // The log file once the folder is ours: a learner refused as busy writes nothing into the
  // log of the trial that holds it.
  if (copo::Status s = copo::logging::AddFile(trial->out_dir() + "/logs", "learner"); !s.ok())
    copo::logging::Warn("%s; logging to the console only", s.message().c_str());
  copo::logging::Info(
      "settings: %s on %s, %d agents, %lld env steps in batches of %d, %d workers over %d "
      "rollout streams, fragments of %d steps, a checkpoint every %d iterations, seed %llu; "
      "results in %s",
      trial->algorithm().name().c_str(), trial->env().scenario().c_str(), trial->env().num_agents(),
      static_cast<long long>(trial->total_env_steps()), trial->train_batch_env_steps(),
      trial->workers(), trial->rollout_streams(), trial->fragment_env_steps(),
      trial->checkpoint_every(), static_cast<unsigned long long>(trial->algorithm().seed()),
      trial->out_dir().c_str());
  copo::logging::Debug("the whole trial: %s", trial->ShortDebugString().c_str());
  copo::learner::ServerOptions opt;
  opt.resume = resume;
  opt.bind_host = bind;
  opt.record_path = record;
  if (!keys.empty() || !trial->keys_dir().empty()) {
    auto sec = copo::config::ServerSecurity(keys.empty() ? trial->keys_dir() : keys);
    if (!sec.ok()) return Fail(sec.status());
    opt.security = sec.value();
    opt.security.allow_any_client = trial->allow_any_client();
    if (opt.security.authorised_clients.empty() && !opt.security.allow_any_client)
      return Fail(copo::Status::Refused(
          "no worker key is authorised in " + (keys.empty() ? trial->keys_dir() : keys) +
          "/authorized: every worker would be refused (add their .pub files, or set "
          "allow_any_client in the trial)"));
  }
  // The update splits its work over its own threads; BLAS threads on top would only
  // oversubscribe the cores.
  copo::nn::SetBlasThreads(1);
  copo::learner::KeepUpdateMemory();
  copo::transport::Context ctx;
  auto server = copo::learner::LearnerServer::Create(trial.value(), ctx, opt);
  if (!server.ok()) return Fail(server.status());
  g_server = server.value().get();
  std::signal(SIGTERM, OnSignal);
  std::signal(SIGINT, OnSignal);
  std::signal(SIGHUP, OnSignal);
  {
    // Where the workers find us: written after binding, renamed into place atomically.
    const std::string path = trial->out_dir() + "/learner.endpoints";
    // tcp://HOST:PORT with HOST as the workers know it.
    auto reachable = [&](const std::string& bound) {
      if (advertise.empty()) return bound;
      return "tcp://" + advertise + bound.substr(bound.rfind(':'));
    };
    std::ofstream(path + ".tmp") << "fragments " << reachable(server.value()->fragments_endpoint())
                                 << "\n"
                                 << "weights " << reachable(server.value()->weights_endpoint())
                                 << "\n";
    std::rename((path + ".tmp").c_str(), path.c_str());
  }
  copo::logging::Info(
      "copo-learner: %s on %s, %s; fragments at %s, weights at %s%s; OpenBLAS core %s",
      trial->algorithm().name().c_str(), trial->env().scenario().c_str(),
      resume ? "resuming" : "starting", server.value()->fragments_endpoint().c_str(),
      server.value()->weights_endpoint().c_str(), opt.security.curve ? " (CURVE)" : "",
      copo::nn::BlasCoreName().c_str());
  copo::Status s = server.value()->Run();
  copo::logging::Info(
      "copo-learner: done at iteration %lld, %lld env steps; %lld stale fragments, %lld "
      "dropped messages, %lld refused",
      static_cast<long long>(server.value()->iteration()),
      static_cast<long long>(server.value()->env_steps()),
      static_cast<long long>(server.value()->stale_fragments()),
      static_cast<long long>(server.value()->dropped_messages()),
      static_cast<long long>(server.value()->refused_fragments()));
  g_server = nullptr;
  // A stop before the budget is spent is not success: whoever started us must not take
  // the trial for done.
  if (s.ok() && server.value()->env_steps() < trial->total_env_steps())
    s = copo::Status::Interrupted("stopped by a signal at iteration " +
                                  std::to_string(server.value()->iteration()) + ", " +
                                  std::to_string(server.value()->env_steps()) + " of " +
                                  std::to_string(trial->total_env_steps()) + " env steps");
  if (!s.ok()) return Fail(s);
  return 0;
}
