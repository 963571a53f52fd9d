#include "learner/replay.h"

#include "common/hash.h"
#include "common/transport/stream_file.h"
#include "learner/fragment_codec.h"

namespace copo::learner {

uint64_t PolicyHash(const Algorithm& algo) {
  Fnv1a h;
  const auto params = algo.policy().params();
  h.Bytes(params.data(), params.size() * sizeof(float));
  h.Add(algo.lcf().p);
  h.Add(algo.lcf().q);
  return h.digest();
}

StatusOr<ReplayResult> Replay(const proto::TrialConfig& trial, const std::string& stream_path,
                              const std::function<void(int64_t, const UpdateStats&)>& on_update) {
  auto algo = Algorithm::Create(trial.algorithm(), trial.obs_dim(), trial.extra_dim());
  if (!algo.ok()) return algo.status();
  auto reader = transport::StreamReader::Open(stream_path);
  if (!reader.ok()) return reader.status();
  ReplayResult result;
  TrainBatch batch;
  int steps = 0;
  proto::Envelope env;
  while (true) {
    auto more = reader.value()->Next(&env);
    if (!more.ok()) return more.status();
    if (!more.value()) break;
    if (!env.has_fragments()) continue;
    const proto::FragmentBatch& f = env.fragments();
    if (f.obs_dim() != trial.obs_dim() || f.extra_dim() != trial.extra_dim())
      return Status::Invalid(stream_path + ": fragments of observation size " +
                             std::to_string(f.obs_dim()) + ", the trial has " +
                             std::to_string(trial.obs_dim()));
    AppendProto(f, &batch);
    steps += f.env_steps();
    if (steps < trial.train_batch_env_steps()) continue;
    auto stats = algo.value()->Update(batch);
    if (!stats.ok()) return stats.status();
    ++result.iterations;
    result.env_steps += steps;
    if (on_update) on_update(result.iterations, stats.value());
    batch = TrainBatch();
    steps = 0;
  }
  result.policy_hash = PolicyHash(*algo.value());
  return result;
}

}  // namespace copo::learner
