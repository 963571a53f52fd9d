#include "common/nn/blas_bench.h"

#include <chrono>
#include <cstdlib>

#include "common/nn/mlp.h"

extern "C" void openblas_set_num_threads(int);
extern "C" int openblas_get_num_threads(void);
extern "C" char* openblas_get_corename(void);

namespace copo::nn {

void SetBlasThreads(int threads) { openblas_set_num_threads(threads); }

int BlasThreads() { return openblas_get_num_threads(); }

std::string BlasCoreName() {
  const char* name = openblas_get_corename();
  return name != nullptr ? std::string(name) : std::string("unknown");
}

bool PinnedBelowAvx512() {
  if (std::getenv("OPENBLAS_CORETYPE") == nullptr) return false;
#if defined(__x86_64__)
  const std::string core = BlasCoreName();
  return (core == "Haswell" || core == "Zen") && __builtin_cpu_supports("avx512f") &&
         __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq") &&
         __builtin_cpu_supports("avx512vl");
#else
  return false;
#endif
}

double MeasureSgemmGflops(int m, int n, int k, int threads, double seconds) {
  const int old_threads = BlasThreads();
  SetBlasThreads(threads);
  // Fixed, non-trivial values: the timing must not depend on denormals or zeros.
  const MatrixF a = MatrixF::Constant(m, k, 0.5f) + MatrixF::Identity(m, k);
  const MatrixF b = MatrixF::Constant(k, n, 0.25f) + MatrixF::Identity(k, n);
  MatrixF c(m, n);
  // The same Eigen product the networks use, which EIGEN_USE_BLAS sends to sgemm.
  c.noalias() = a * b;
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  int64_t reps = 0;
  double elapsed = 0.0;
  do {
    c.noalias() = a * b;
    ++reps;
    elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  } while (elapsed < seconds);
  SetBlasThreads(old_threads);
  return 2.0 * m * n * k * static_cast<double>(reps) / elapsed * 1e-9;
}

}  // namespace copo::nn
