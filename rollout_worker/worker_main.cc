// copo-worker: a rollout worker process. Started by `copo train` on one box, or by a
// cluster's scheduler with the learner's address.
// Exit codes are common/status.h's ExitCode: 0 on the learner's STOP, 3 when the worker
// does not fit the trial (do not restart it), 6 when the learner went quiet (restart it).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>

#include "common/config/trial_file.h"
#include "common/logging/log.h"
#include "common/nn/blas_bench.h"
#include "rollout_worker/worker_service.h"

namespace {
int Fail(const copo::Status& s) {
  copo::logging::Refusal("copo-worker", s.message());
  return copo::ExitCode(s);
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"copo-worker: steps the simulator with the shared policy, streams fragments"};
  std::string trial_path, endpoints_path, fragments, weights, keys, log_level;
  int index = 0;
  bool no_console_log = false;
  app.add_option("--trial", trial_path, "trial file (params.txtpb)")->required();
  app.add_option("--endpoints", endpoints_path, "the learner's endpoints file");
  app.add_option("--fragments", fragments, "the learner's fragment endpoint (tcp://HOST:PORT)");
  app.add_option("--weights", weights, "the learner's weights endpoint (tcp://HOST:PORT)");
  app.add_option("--index", index, "this worker's number")->check(CLI::NonNegativeNumber);
  app.add_option("--keys", keys, "CURVE keys directory (needed beyond loopback)");
  app.add_option("--log-level", log_level,
                 "trace, debug, info, warn, error or off (default: COPO_LOG_LEVEL, else info)");
  app.add_flag("--no-console-log", no_console_log,
               "log to OUT/logs/worker_N.log only (set by copo train, which keeps stderr apart)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    copo::logging::Refusal("copo-worker", std::string(e.what()) + " (see --help)");
    return copo::ExitCode(copo::Status::Invalid(""));
  }
  const auto level = copo::logging::LevelFrom(log_level);
  if (!level.ok()) return Fail(level.status());
  copo::logging::Start("worker-" + std::to_string(index), level.value(), !no_console_log);
  auto trial = copo::config::ReadStoredTrial(trial_path);
  if (!trial.ok()) return Fail(trial.status());
  if (!trial->out_dir().empty())
    if (copo::Status s =
            copo::logging::AddFile(trial->out_dir() + "/logs", "worker_" + std::to_string(index));
        !s.ok())
      copo::logging::Warn("%s; logging to the console only", s.message().c_str());
  if (!endpoints_path.empty()) {
    std::ifstream f(endpoints_path);
    if (!f) return Fail(copo::Status::NotFound("cannot read the endpoints file " + endpoints_path));
    std::string key, value;
    while (f >> key >> value) (key == "fragments" ? fragments : weights) = value;
  }
  if (fragments.empty() || weights.empty())
    return Fail(copo::Status::Invalid("give --endpoints or both --fragments and --weights"));
  copo::worker::WorkerOptions opt;
  opt.trial = trial.value();
  opt.fragments_endpoint = fragments;
  opt.weights_endpoint = weights;
  opt.index = index;
  if (!keys.empty() || !trial->keys_dir().empty()) {
    auto sec = copo::config::ClientSecurity(keys.empty() ? trial->keys_dir() : keys);
    if (!sec.ok()) return Fail(sec.status());
    opt.security = sec.value();
  }
  copo::logging::Info(
      "copo-worker %d (pid %d): %s, connecting: fragments to %s, weights from %s%s; OpenBLAS "
      "core %s",
      index, static_cast<int>(::getpid()), trial->env().scenario().c_str(), fragments.c_str(),
      weights.c_str(), opt.security.curve ? " (CURVE)" : "", copo::nn::BlasCoreName().c_str());
  copo::nn::SetBlasThreads(1);  // one core per worker process
  copo::transport::Context ctx;
  if (const copo::Status s = copo::worker::RunWorker(ctx, opt); !s.ok()) return Fail(s);
  return 0;
}
