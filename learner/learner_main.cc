// copo-learner: the learner process. Started by `copo train` on one box, or by a
// cluster's scheduler (then it binds beyond loopback and needs CURVE keys).
#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <fstream>

#include "common/config/trial_file.h"
#include "common/nn/blas_bench.h"
#include "learner/server.h"

namespace {
copo::learner::LearnerServer* g_server = nullptr;
void OnSignal(int) {
  if (g_server) g_server->Stop();
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"copo-learner: pulls fragments, updates the shared policy, publishes weights"};
  std::string trial_path, bind, keys, record;
  bool resume = false;
  app.add_option("--trial", trial_path, "trial file (params.txtpb)")->required();
  app.add_option("--bind", bind, "address to bind, e.g. tcp://0.0.0.0 (default: the trial's)");
  app.add_option("--keys", keys, "CURVE keys directory (required beyond loopback)");
  app.add_option("--record", record, "tee accepted fragments to this stream file");
  app.add_flag("--resume", resume, "continue from the results folder's latest checkpoint");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  auto fail = [](const std::string& msg) {
    std::fprintf(stderr, "copo-learner: error: %s\n", msg.c_str());
    return 2;
  };
  auto trial = copo::config::ReadTrialFile(trial_path);
  if (!trial.ok()) return fail(trial.status().message());
  copo::learner::ServerOptions opt;
  opt.resume = resume;
  opt.bind_host = bind;
  opt.record_path = record;
  if (!keys.empty() || !trial->keys_dir().empty()) {
    auto sec = copo::config::ServerSecurity(keys.empty() ? trial->keys_dir() : keys);
    if (!sec.ok()) return fail(sec.status().message());
    opt.security = sec.value();
  }
  // The update splits its work over its own threads; BLAS threads on top would only
  // oversubscribe the cores.
  copo::nn::SetBlasThreads(1);
  copo::transport::Context ctx;
  auto server = copo::learner::LearnerServer::Create(trial.value(), ctx, opt);
  if (!server.ok()) return fail(server.status().message());
  g_server = server.value().get();
  std::signal(SIGTERM, OnSignal);
  std::signal(SIGINT, OnSignal);
  {
    // Where the workers find us: written after binding, renamed into place atomically.
    const std::string path = trial->out_dir() + "/learner.endpoints";
    std::ofstream(path + ".tmp") << "fragments " << server.value()->fragments_endpoint() << "\n"
                                 << "weights " << server.value()->weights_endpoint() << "\n";
    std::rename((path + ".tmp").c_str(), path.c_str());
  }
  std::printf("copo-learner: %s on %s, %s; fragments at %s, weights at %s%s\n",
              trial->algorithm().name().c_str(), trial->env().scenario().c_str(),
              resume ? "resuming" : "starting", server.value()->fragments_endpoint().c_str(),
              server.value()->weights_endpoint().c_str(), opt.security.curve ? " (CURVE)" : "");
  std::fflush(stdout);
  const copo::Status s = server.value()->Run();
  std::printf(
      "copo-learner: done at iteration %lld, %lld env steps; %lld stale fragments, %lld "
      "dropped messages, %lld refused\n",
      static_cast<long long>(server.value()->iteration()),
      static_cast<long long>(server.value()->env_steps()),
      static_cast<long long>(server.value()->stale_fragments()),
      static_cast<long long>(server.value()->dropped_messages()),
      static_cast<long long>(server.value()->refused_fragments()));
  g_server = nullptr;
  if (!s.ok()) return fail(s.message());
  return 0;
}
