// copo-worker: a rollout worker process. Started by `copo train` on one box, or by a
// cluster's scheduler with the learner's address.
// Exit codes are common/status.h's ExitCode: 0 on the learner's STOP, 3 when the worker
// does not fit the trial (do not restart it), 6 when the learner went quiet (restart it).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>

#include "common/config/trial_file.h"
#include "common/nn/blas_bench.h"
#include "rollout_worker/worker_service.h"

namespace {
int Fail(const copo::Status& s) {
  std::fprintf(stderr, "copo-worker: error: %s\n", s.message().c_str());
  return copo::ExitCode(s);
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"copo-worker: steps the simulator with the shared policy, streams fragments"};
  std::string trial_path, endpoints_path, fragments, weights, keys;
  int index = 0;
  app.add_option("--trial", trial_path, "trial file (params.txtpb)")->required();
  app.add_option("--endpoints", endpoints_path, "the learner's endpoints file");
  app.add_option("--fragments", fragments, "the learner's fragment endpoint (tcp://HOST:PORT)");
  app.add_option("--weights", weights, "the learner's weights endpoint (tcp://HOST:PORT)");
  app.add_option("--index", index, "this worker's number")->check(CLI::NonNegativeNumber);
  app.add_option("--keys", keys, "CURVE keys directory (needed beyond loopback)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "copo-worker: error: %s (see --help)\n", e.what());
    return copo::ExitCode(copo::Status::Invalid(""));
  }
  auto trial = copo::config::ReadStoredTrial(trial_path);
  if (!trial.ok()) return Fail(trial.status());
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
  std::printf("copo-worker %d: %s, fragments to %s, weights from %s\n", index,
              trial->env().scenario().c_str(), fragments.c_str(), weights.c_str());
  std::fflush(stdout);
  copo::nn::SetBlasThreads(1);  // one core per worker process
  copo::transport::Context ctx;
  if (const copo::Status s = copo::worker::RunWorker(ctx, opt); !s.ok()) return Fail(s);
  return 0;
}
