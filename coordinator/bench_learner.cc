#include "coordinator/bench_learner.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "common/nn/blas_bench.h"
#include "learner/algorithm.h"
#include "learner/synthetic_batch.h"

namespace copo::coordinator {
namespace {

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

Status RunBenchLearner(const BenchLearnerOptions& opt) {
  struct Run {
    int threads;
    double seconds, gflops;
  };
  std::vector<Run> runs;
  double inference_us = 0;
  const int fragment_length = 200;  // docs/spec.md 2.2: fragments of 200 env steps
  nn::SetBlasThreads(1);  // our own threads split the work; BLAS threads would oversubscribe
  learner::KeepUpdateMemory();
  for (int threads : {1, 2}) {
    proto::AlgorithmConfig config;
    config.set_name(opt.algorithm);
    config.set_seed(1);
    config.set_threads(threads);
    auto created = learner::Algorithm::Create(config, opt.obs_dim);
    if (!created.ok()) return created.status();
    learner::Algorithm& algo = *created.value();
    learner::SyntheticBatchSpec spec;
    spec.length = fragment_length;
    spec.fragments = std::max(1, opt.transitions / fragment_length);
    spec.terminate_last = false;
    spec.lcf = std::nanf("");
    const learner::TrainBatch batch = learner::MakeSyntheticBatch(algo, spec, 3);
    // The second of two updates is timed: a learner runs one after another with the memory
    // of the last one kept (KeepUpdateMemory), so only its first update faults in pages.
    if (auto warm = algo.Update(batch); !warm.ok()) return warm.status();
    const double t0 = Now();
    auto stats = algo.Update(batch);
    const double seconds = Now() - t0;
    if (!stats.ok()) return stats.status();
    // The products the update ran, as it counts them (clipped samples left out of the LCF
    // step's g are not counted).
    runs.push_back({threads, seconds, stats->flops / seconds / 1e9});
    if (threads == 1) {
      // Policy inference for 40 agents, as a rollout worker does every env step.
      std::vector<float> obs(40 * opt.obs_dim, 0.5f), lcf(40, 0.0f);
      nn::MatrixF heads;
      const int reps = 2000;
      const double t1 = Now();
      for (int r = 0; r < reps; ++r) algo.PolicyHeads(obs, lcf, 40, &heads);
      inference_us = (Now() - t1) / reps * 1e6;
    }
  }
  // The machine's figure: sgemm for the hidden layer's shapes (minibatch 512, 256 units).
  const double gemm1 = nn::MeasureSgemmGflops(256, 512, 256, 1, 1.0);
  const double gemm2 = nn::MeasureSgemmGflops(256, 512, 256, 2, 1.0);
  nn::SetBlasThreads(1);
  const int n = std::max(1, opt.transitions / fragment_length) * fragment_length;
  const double speedup = runs[0].seconds / runs[1].seconds;
  if (opt.json) {
    std::printf(
        "{\"bench\":\"learner\",\"algorithm\":\"%s\",\"transitions\":%d,\"blas_core\":\"%s\","
        "\"seconds_1t\":%.3f,\"seconds_2t\":%.3f,\"samples_per_s_1t\":%.0f,"
        "\"samples_per_s_2t\":%.0f,\"gflops_1t\":%.1f,\"gflops_2t\":%.1f,"
        "\"sgemm_gflops_1t\":%.1f,\"sgemm_gflops_2t\":%.1f,\"fraction_of_sgemm_1t\":%.3f,"
        "\"speedup_2t\":%.2f,\"inference_40_agents_us\":%.1f}\n",
        opt.algorithm.c_str(), n, nn::BlasCoreName().c_str(), runs[0].seconds, runs[1].seconds,
        n / runs[0].seconds, n / runs[1].seconds, runs[0].gflops, runs[1].gflops, gemm1, gemm2,
        runs[0].gflops / gemm1, speedup, inference_us);
  } else {
    std::printf(
        "bench learner: %s, the second of two updates of %d transitions (obs %d, 256x256 tanh "
        "networks)\n",
        opt.algorithm.c_str(), n, opt.obs_dim);
    std::printf("  OpenBLAS core %s\n", nn::BlasCoreName().c_str());
    if (nn::PinnedBelowAvx512())
      std::printf(
          "  note: OPENBLAS_CORETYPE=%s pins an AVX2 kernel on a CPU with AVX-512; without "
          "the variable OpenBLAS picks its AVX-512 one (docs/benchmarks.md)\n",
          std::getenv("OPENBLAS_CORETYPE"));
    for (const Run& r : runs)
      std::printf("  %d thread%s: %6.2f s per update, %7.0f samples/s, %6.1f GFLOP/s\n", r.threads,
                  r.threads > 1 ? "s" : " ", r.seconds, n / r.seconds, r.gflops);
    std::printf(
        "  reference: sgemm 256x256 by 256x512 float: %.1f GFLOP/s on 1 thread, %.1f on 2\n", gemm1,
        gemm2);
    std::printf("  the update reaches %.0f %% of 1-thread sgemm; 2 threads are %.2fx faster\n",
                100 * runs[0].gflops / gemm1, speedup);
    std::printf("  policy inference, 40 agents: %.1f us per call\n", inference_us);
  }
  return Status::Ok();
}

}  // namespace copo::coordinator
