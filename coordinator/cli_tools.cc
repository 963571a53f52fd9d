// `copo settings`, `copo keygen` and `copo replay`: small commands, registered and run here.
#include <cstdio>
#include <memory>

#include "common/config/trial_file.h"
#include "common/config/trial_settings.h"
#include "common/nn/blas_bench.h"
#include "common/transport/keys.h"
#include "coordinator/cli.h"
#include "learner/replay.h"
#include "learner/server.h"

namespace copo::coordinator {
namespace {

Status RunKeygen(const std::string& dir, const std::vector<std::string>& clients) {
  if (Status s = transport::GenerateKeysDir(dir, clients); !s.ok()) return s;
  std::printf(
      "wrote CURVE keys to %s: learner.key/.pub and %zu client pair(s), authorised in %s/%s\n"
      "copy learner.pub and a client's .key/.pub to each worker machine; keep learner.key on the "
      "learner\n",
      dir.c_str(), clients.size(), dir.c_str(), transport::kAuthorisedDir);
  return Status::Ok();
}

Status RunReplay(const std::string& stream, const std::string& trial_path,
                 const std::string& compare) {
  auto trial = config::ReadStoredTrial(trial_path);
  if (!trial.ok()) return trial.status();
  // The live learner's BLAS threading (learner_main.cc), or the sums come out otherwise.
  nn::SetBlasThreads(1);
  auto r = learner::Replay(trial.value(), stream, [](int64_t it, const auto& s) {
    std::printf("iteration %lld: %d samples, kl %.5f, policy loss %.4f, lcf mu %.2f deg\n",
                static_cast<long long>(it), s.samples, s.kl, s.policy_loss, s.lcf_mu * 90);
  });
  if (!r.ok()) return r.status();
  std::printf(
      "replayed %lld iterations, %lld env steps, %lld fragment messages dropped; batch hash "
      "%016llx, policy hash %016llx\n",
      static_cast<long long>(r->iterations), static_cast<long long>(r->env_steps),
      static_cast<long long>(r->dropped), static_cast<unsigned long long>(r->batch_hash),
      static_cast<unsigned long long>(r->policy_hash));
  if (compare.empty()) return Status::Ok();
  auto ckpt = learner::ReadLatestCheckpoint(compare);
  if (!ckpt.ok()) return ckpt.status();
  auto algo = learner::Algorithm::Create(ckpt->algorithm(), ckpt->obs_dim(), ckpt->extra_dim());
  if (!algo.ok()) return algo.status();
  if (Status s = algo.value()->Load(ckpt.value()); !s.ok()) return s;
  const uint64_t live = learner::PolicyHash(*algo.value());
  if (live != r->policy_hash)
    return Status::Invalid("the replay's policy differs from " + compare + "'s checkpoint");
  std::printf("the replay ends with exactly the learner's policy (%016llx)\n",
              static_cast<unsigned long long>(live));
  return Status::Ok();
}

}  // namespace

Command AddSettingsCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "settings",
      "every setting of a trial (for --set, --config, sweep grids): path, type, default");
  return {cmd, [] {
            std::fputs(config::DescribeSettings().c_str(), stdout);
            return Status::Ok();
          }};
}

Command AddKeygenCommand(CLI::App& app) {
  struct Parsed {
    std::string out;
    std::vector<std::string> clients = {"worker"};
  };
  auto p = std::make_shared<Parsed>();
  CLI::App* cmd = app.add_subcommand("keygen", "CURVE keys for training across machines");
  cmd->add_option("--out", p->out, "keys directory to create")->required();
  cmd->add_option("--client", p->clients, "client key pairs to make and authorise");
  return {cmd, [p] { return RunKeygen(p->out, p->clients); }};
}

Command AddReplayCommand(CLI::App& app) {
  struct Parsed {
    std::string trial, stream, compare;
  };
  auto p = std::make_shared<Parsed>();
  CLI::App* cmd = app.add_subcommand("replay", "feed a recorded fragment stream to a learner");
  cmd->add_option("stream", p->stream, "stream file (copo train --record)")->required();
  cmd->add_option("--trial", p->trial, "the trial's params.txtpb")->required();
  cmd->add_option("--compare", p->compare,
                  "a results folder: check the replay ends with its latest checkpoint's policy");
  return {cmd, [p] { return RunReplay(p->stream, p->trial, p->compare); }};
}

}  // namespace copo::coordinator
