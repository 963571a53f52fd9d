#include "coordinator/bench_train.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "common/nn/blas_bench.h"
#include "coordinator/trial_runner.h"

namespace copo::coordinator {

Status RunBenchTrain(const BenchTrainOptions& opt) {
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / ("copo_bench_train_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  TrainOptions t;
  // Only the last checkpoint in a bench run (checkpoint_every's largest value).
  t.shorthands = {{"--env", "intersection"},
                  {"--algo", "copo"},
                  {"--steps", "16000"},
                  {"--workers", "2"},
                  {"--checkpoint-every", "100000"}};
  t.shorthands.insert(t.shorthands.end(), opt.shorthands.begin(), opt.shorthands.end());
  t.out = dir.string();
  t.progress = false;
  t.picture = false;
  auto trial = ResolveTrial(t);
  if (!trial.ok()) return trial.status();
  const std::string& scenario = trial->env().scenario();
  const std::string& algorithm = trial->algorithm().name();
  const int workers = trial->workers();
  const auto t0 = std::chrono::steady_clock::now();
  if (Status s = RunTrial(t); !s.ok()) return s;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // Per-iteration timings from progress.csv; the first iteration (start-up) is left out.
  std::ifstream f(dir / "progress.csv");
  std::string header, line;
  std::getline(f, header);
  std::vector<std::string> cols;
  {
    std::stringstream hs(header);
    std::string c;
    while (std::getline(hs, c, ',')) cols.push_back(c);
  }
  auto index = [&](const char* name) {
    for (size_t i = 0; i < cols.size(); ++i)
      if (cols[i] == name) return static_cast<int>(i);
    return -1;
  };
  const int i_steps = index("env_steps"), i_time = index("time_s"), i_sample = index("sample_s"),
            i_learn = index("learn_s"), i_transport = index("transport_s");
  double first_steps = 0, first_time = 0, last_steps = 0, last_time = 0, sample = 0, learn = 0,
         transport = 0;
  int rows = 0;
  while (std::getline(f, line)) {
    std::vector<std::string> v;
    std::stringstream ls(line);
    std::string x;
    while (std::getline(ls, x, ',')) v.push_back(x);
    if (static_cast<int>(v.size()) <= i_transport) continue;
    ++rows;
    last_steps = std::atof(v[i_steps].c_str());
    last_time = std::atof(v[i_time].c_str());
    if (rows == 1) {
      first_steps = last_steps;
      first_time = last_time;
      continue;
    }
    sample += std::atof(v[i_sample].c_str());
    learn += std::atof(v[i_learn].c_str());
    transport += std::atof(v[i_transport].c_str());
  }
  fs::remove_all(dir);
  if (rows < 2) return Status::Invalid("bench train needs at least 2 iterations; raise --steps");
  const double rate = (last_steps - first_steps) / (last_time - first_time);
  const double total = sample + learn + transport;
  const double gemm = nn::MeasureSgemmGflops(256, 512, 256, 1, 1.0);
  const double hours_1m = 1e6 / rate / 3600;
  if (opt.json) {
    std::printf(
        "{\"bench\":\"train\",\"scenario\":\"%s\",\"algorithm\":\"%s\",\"workers\":%d,"
        "\"env_steps\":%.0f,\"iterations\":%d,\"env_steps_per_s\":%.1f,\"wall_s\":%.1f,"
        "\"share_sampling\":%.4f,\"share_learning\":%.4f,\"share_transport\":%.4f,"
        "\"hours_per_1m_steps\":%.3f,\"sgemm_gflops_1t\":%.1f}\n",
        scenario.c_str(), algorithm.c_str(), workers, last_steps, rows, rate, wall, sample / total,
        learn / total, transport / total, hours_1m, gemm);
  } else {
    std::printf("bench train: %s on %s, %d workers, %.0f env steps in %d iterations (%.0f s)\n",
                algorithm.c_str(), scenario.c_str(), workers, last_steps, rows, wall);
    std::printf(
        "  end to end (after the first iteration): %.0f env steps/s = %.2f h per 1M steps\n", rate,
        hours_1m);
    std::printf("  time per iteration: sampling %.0f %%, learning %.0f %%, transport %.1f %%\n",
                100 * sample / total, 100 * learn / total, 100 * transport / total);
    std::printf("  reference: sgemm 256x256 by 256x512 float on 1 thread: %.1f GFLOP/s\n", gemm);
  }
  return Status::Ok();
}

}  // namespace copo::coordinator
