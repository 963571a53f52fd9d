// copo_microbench: Google Benchmark timings of the hot paths, one at a time (docs/
// benchmarks.md): the lidar cast, one simulator step, a policy network's forward pass, and
// the fragment codec (a worker's span to the wire and back), and as the machine's reference
// OpenBLAS's sgemm, so that figures from two machines can be compared.
//   copo_microbench [--benchmark_filter=REGEX] [--benchmark_format=json] ...
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "common/nn/blas_bench.h"
#include "common/nn/mlp.h"
#include "common/rng.h"
#include "learner/algorithm.h"
#include "learner/fragment_codec.h"
#include "learner/synthetic_batch.h"
#include "proto/messages.pb.h"
#include "rollout_worker/policy.h"
#include "sim/env.h"
#include "sim/lidar.h"

namespace {

using copo::Rng;

// The Roundabout's observation size: the networks' input in the paper's main scenario.
int RoundaboutObsDim() {
  static const int dim = [] {
    copo::proto::EnvConfig config;
    config.set_scenario("roundabout");
    auto env = copo::sim::MultiAgentEnv::Create(config);
    return env.ok() ? env.value()->obs_dim() : 91;
  }();
  return dim;
}

// The cars around one ego within the lidar's 50 m, as in a busy Roundabout.
std::vector<copo::sim::Box2> Traffic(int cars, uint64_t seed) {
  Rng rng(seed);
  std::vector<copo::sim::Box2> boxes;
  boxes.push_back({{0, 0}, 0, 2.25, 0.95});  // the ego, skipped
  for (int i = 0; i < cars; ++i) {
    const double r = rng.Uniform(5, 60), a = rng.Uniform(0, 2 * M_PI);
    boxes.push_back({{r * std::cos(a), r * std::sin(a)}, rng.Uniform(0, 2 * M_PI), 2.25, 0.95});
  }
  return boxes;
}

void BM_Lidar(benchmark::State& state) {
  const auto boxes = Traffic(static_cast<int>(state.range(0)), 7);
  std::vector<float> out(72);
  for (auto _ : state) {
    copo::sim::CastLidar({0, 0}, 0.3, 50.0, boxes, out, /*skip=*/0);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * 72);  // beams
}
BENCHMARK(BM_Lidar)->Arg(10)->Arg(40)->ArgName("cars");

// One env.Step with the heuristic driver's actions (its own time is left out).
void BM_SimStep(benchmark::State& state, const char* scenario) {
  copo::proto::EnvConfig config;
  config.set_scenario(scenario);
  auto env = copo::sim::MultiAgentEnv::Create(config);
  if (!env.ok()) {
    state.SkipWithError(env.status().message().c_str());
    return;
  }
  copo::worker::HeuristicPolicy policy(*env.value());
  uint64_t seed = 1;
  env.value()->Reset(seed);
  std::vector<float> actions;
  int64_t agent_steps = 0;
  for (auto _ : state) {
    state.PauseTiming();
    if (env.value()->done()) env.value()->Reset(++seed);
    actions.assign(env.value()->agent_ids().size() * 2, 0.0f);
    policy.Act(*env.value(), actions);
    state.ResumeTiming();
    agent_steps += static_cast<int64_t>(env.value()->Step(actions).ids.size());
  }
  state.SetItemsProcessed(agent_steps);  // agent steps
  state.counters["agents"] =
      benchmark::Counter(static_cast<double>(agent_steps), benchmark::Counter::kAvgIterations);
}
BENCHMARK_CAPTURE(BM_SimStep, roundabout, "roundabout")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SimStep, intersection, "intersection")->Unit(benchmark::kMillisecond);

// The policy network of the paper's settings (2 x 256 tanh) on n observations: n = 40 is
// one env step's actions on a worker, 8192 a minibatch in the update.
void BM_MlpForward(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int obs_dim = RoundaboutObsDim();
  copo::nn::Mlp mlp({obs_dim, 256, 256, 4});
  Rng rng(3);
  mlp.Init(rng);
  copo::nn::MatrixF x(obs_dim, n);
  for (int i = 0; i < x.size(); ++i) x.data()[i] = static_cast<float>(rng.Uniform());
  copo::nn::Workspace ws;
  for (auto _ : state) benchmark::DoNotOptimize(mlp.Forward(x, &ws).data());
  state.SetItemsProcessed(state.iterations() * n);  // observations
  const double flops = 2.0 * n * (obs_dim * 256 + 256 * 256 + 256 * 4);
  state.counters["GFLOP"] = benchmark::Counter(
      flops * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kIsIterationInvariant);
}
BENCHMARK(BM_MlpForward)->Arg(1)->Arg(40)->Arg(8192)->ArgName("n");

// The machine's reference: OpenBLAS's sgemm on one thread, timed like the rest (CPU time),
// so that a figure here can be read against the machine's own speed.
void BM_ReferenceSgemm(benchmark::State& state) {
  Rng rng(11);
  copo::nn::MatrixF a(256, 256), b(256, 512), c(256, 512);
  for (int i = 0; i < a.size(); ++i) a.data()[i] = static_cast<float>(rng.Uniform());
  for (int i = 0; i < b.size(); ++i) b.data()[i] = static_cast<float>(rng.Uniform());
  for (auto _ : state) {
    c.noalias() = a * b;
    benchmark::DoNotOptimize(c.data());
  }
  state.counters["GFLOP"] =
      benchmark::Counter(2.0 * 256 * 256 * 512 * 1e-9,
                         benchmark::Counter::kIsRate | benchmark::Counter::kIsIterationInvariant);
}
BENCHMARK(BM_ReferenceSgemm)->Unit(benchmark::kMicrosecond);

// One fragment message of the default trial: a stream's span of 200 env steps with ~40 agents.
struct Span {
  copo::learner::TrainBatch batch;
  Span() {
    copo::proto::AlgorithmConfig config;
    config.set_name("ipo");  // independent PPO: the fragments of every algorithm but MFPO
    config.set_threads(1);
    auto algo = copo::learner::Algorithm::Create(config, RoundaboutObsDim(), 0);
    if (!algo.ok()) std::abort();  // the benchmark's own settings
    copo::learner::SyntheticBatchSpec spec;
    spec.fragments = 40;
    spec.length = 200;
    batch = copo::learner::MakeSyntheticBatch(*algo.value(), spec, 5);
  }
};

void BM_FragmentEncode(benchmark::State& state) {
  static const Span span;
  std::string wire;
  for (auto _ : state) {
    copo::proto::Envelope env;
    copo::learner::BatchToProto(span.batch, env.mutable_fragments());
    env.SerializeToString(&wire);
    benchmark::DoNotOptimize(wire.data());
  }
  state.SetItemsProcessed(state.iterations() * span.batch.size());  // transitions
  state.SetBytesProcessed(state.iterations() * static_cast<int64_t>(wire.size()));
}
BENCHMARK(BM_FragmentEncode)->Unit(benchmark::kMicrosecond);

void BM_FragmentDecode(benchmark::State& state) {
  static const Span span;
  copo::proto::Envelope env;
  copo::learner::BatchToProto(span.batch, env.mutable_fragments());
  const std::string wire = env.SerializeAsString();
  for (auto _ : state) {
    copo::proto::Envelope in;
    in.ParseFromString(wire);
    copo::learner::TrainBatch out;
    out.obs_dim = span.batch.obs_dim;
    copo::learner::AppendProto(in.fragments(), &out);
    benchmark::DoNotOptimize(out.obs.data());
  }
  state.SetItemsProcessed(state.iterations() * span.batch.size());
  state.SetBytesProcessed(state.iterations() * static_cast<int64_t>(wire.size()));
}
BENCHMARK(BM_FragmentDecode)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  copo::nn::SetBlasThreads(1);  // as in the workers and the learner
  benchmark::AddCustomContext("OpenBLAS core", copo::nn::BlasCoreName());
  benchmark::AddCustomContext("BLAS threads", "1");
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
