// copo-worker: a rollout worker process. Started by `copo train` on one box, or by a
// cluster's scheduler with the learner's address.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>

#include "common/config/trial_file.h"
#include "common/nn/blas_bench.h"
#include "rollout_worker/worker_service.h"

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
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  auto trial = copo::config::ReadTrialFile(trial_path);
  if (!trial.ok()) {
    std::fprintf(stderr, "copo-worker: error: %s\n", trial.status().message().c_str());
    return 2;
  }
  if (!endpoints_path.empty()) {
    std::ifstream f(endpoints_path);
    std::string key, value;
    while (f >> key >> value) (key == "fragments" ? fragments : weights) = value;
  }
  if (fragments.empty() || weights.empty()) {
    std::fprintf(stderr,
                 "copo-worker: error: give --endpoints or both --fragments and --weights\n");
    return 2;
  }
  copo::worker::WorkerOptions opt;
  opt.trial = trial.value();
  opt.fragments_endpoint = fragments;
  opt.weights_endpoint = weights;
  opt.index = index;
  if (!keys.empty() || !trial->keys_dir().empty()) {
    auto sec = copo::config::ClientSecurity(keys.empty() ? trial->keys_dir() : keys);
    if (!sec.ok()) {
      std::fprintf(stderr, "copo-worker: error: %s\n", sec.status().message().c_str());
      return 2;
    }
    opt.security = sec.value();
  }
  std::printf("copo-worker %d: %s, fragments to %s, weights from %s\n", index,
              trial->env().scenario().c_str(), fragments.c_str(), weights.c_str());
  std::fflush(stdout);
  copo::nn::SetBlasThreads(1);  // one core per worker process
  copo::transport::Context ctx;
  const copo::Status s = copo::worker::RunWorker(ctx, opt);
  if (!s.ok()) {
    std::fprintf(stderr, "copo-worker: error: %s\n", s.message().c_str());
    return 3;
  }
  return 0;
}
