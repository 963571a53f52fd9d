// OpenBLAS controls and a reference sgemm figure, so benchmarks can print the machine's
// own GEMM throughput next to the network's (STYLE 12).
#pragma once

#include <string>

namespace copo::nn {

// Threads OpenBLAS uses for every later call in this process.
void SetBlasThreads(int threads);
int BlasThreads();

// Sets the thread count for its lifetime and restores the previous one.
class ScopedBlasThreads {
 public:
  explicit ScopedBlasThreads(int threads) : previous_(BlasThreads()) { SetBlasThreads(threads); }
  ~ScopedBlasThreads() { SetBlasThreads(previous_); }
  ScopedBlasThreads(const ScopedBlasThreads&) = delete;
  ScopedBlasThreads& operator=(const ScopedBlasThreads&) = delete;

 private:
  int previous_;
};

// OpenBLAS's name for the CPU kernel it picked (e.g. "Haswell", "SkylakeX").
std::string BlasCoreName();

// True when OPENBLAS_CORETYPE holds this process to an AVX2 kernel (Haswell, Zen) on an
// x86-64 CPU with AVX-512 F, BW, DQ and VL, whose AVX-512 kernel OpenBLAS would pick itself.
bool PinnedBelowAvx512();

// GFLOP/s (2 m n k per product) of C (m x n) = A (m x k) * B (k x n) in float on
// `threads` threads, timed for about `seconds` after one warm-up product. Restores the
// previous thread count.
double MeasureSgemmGflops(int m, int n, int k, int threads, double seconds);

}  // namespace copo::nn
