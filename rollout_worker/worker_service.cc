#include "rollout_worker/worker_service.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>

#include "common/logging/log.h"
#include "learner/batch_assembler.h"
#include "learner/fragment_codec.h"
#include "rollout_worker/sampler.h"

namespace copo::worker {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// One environment stream of the trial and how far it has sampled.
struct Stream {
  int index;
  std::unique_ptr<Sampler> sampler;
};

}  // namespace

Status RunWorker(transport::Context& ctx, const WorkerOptions& opt) {
  const proto::TrialConfig& trial = opt.trial;
  const std::string id = "worker-" + std::to_string(opt.index);
  const learner::BatchPlan plan(trial);
  auto algo = learner::Algorithm::Create(trial.algorithm(), trial.obs_dim(), trial.extra_dim());
  if (!algo.ok()) return algo.status();
  std::vector<Stream> streams;
  for (int s : plan.StreamsOf(opt.index, trial.workers())) {
    auto env = sim::MultiAgentEnv::Create(trial.env());
    if (!env.ok()) return env.status();
    if (trial.obs_dim() != 0 && env.value()->obs_dim() != trial.obs_dim())
      return Status::Refused(id + ": observation size " + std::to_string(env.value()->obs_dim()) +
                             ", the learner expects " + std::to_string(trial.obs_dim()));
    streams.push_back({s, std::make_unique<Sampler>(std::move(env.value()), algo.value().get(),
                                                    SamplerConfigOf(trial, s))});
  }
  if (streams.empty())
    logging::Info("%s: the trial's %d streams are all taken by other workers; idle", id.c_str(),
                  plan.streams());

  auto push = transport::Channel::Connect(ctx, transport::SocketKind::kPush, opt.fragments_endpoint,
                                          opt.security);
  if (!push.ok()) return push.status();
  auto sub = transport::Channel::Connect(ctx, transport::SocketKind::kSub, opt.weights_endpoint,
                                         opt.security);
  if (!sub.ok()) return sub.status();

  // Where the streams are: they have sampled every span of `done_version` in `generation`.
  bool placed = false;
  uint64_t generation = 0;
  int64_t done_version = -1;
  auto last_heard = Clock::now();
  auto last_beat = Clock::now() - std::chrono::seconds(10);  // the first goes out at once
  auto last_hello = Clock::now() - std::chrono::seconds(10);
  proto::Envelope in, pending;
  bool has_pending = false;
  int64_t env_steps = 0;

  bool heard = false;  // from the learner, since the start or its last silence
  auto send_hello = [&](const char* why) {
    if (Since(last_hello) < 1.0) return;
    logging::Info("%s: asking the learner for a fresh start of the streams: %s", id.c_str(), why);
    proto::Envelope hello;
    hello.mutable_hello()->set_role("worker");
    hello.mutable_hello()->set_id(id);
    hello.mutable_hello()->set_pid(static_cast<int>(::getpid()));
    hello.mutable_hello()->set_obs_dim(trial.obs_dim());
    hello.mutable_hello()->set_extra_dim(trial.extra_dim());
    hello.mutable_hello()->set_scenario(trial.env().scenario());
    (void)push.value()->Send(hello);
    last_hello = Clock::now();
  };

  while (true) {
    transport::Received got = transport::Received::kMessage;
    if (has_pending) {
      in = std::move(pending);
      has_pending = false;
    } else {
      got = sub.value()->Receive(&in, 200);
    }
    if (Since(last_beat) > 1.0) {
      proto::Envelope beat;
      beat.mutable_heartbeat()->set_role("worker");
      beat.mutable_heartbeat()->set_id(id);
      beat.mutable_heartbeat()->set_env_steps(env_steps);
      beat.mutable_heartbeat()->set_pid(static_cast<int>(::getpid()));
      (void)push.value()->Send(beat);
      last_beat = Clock::now();
    }
    if (got != transport::Received::kMessage) {
      if (heard && Since(last_heard) > 10) {
        logging::Warn("%s: nothing from the learner for 10 s; waiting (giving up after %.0f s)",
                      id.c_str(), opt.learner_timeout_s);
        heard = false;
      }
      if (Since(last_heard) > opt.learner_timeout_s)
        return Status::Unavailable(id + ": no word from the learner at " + opt.weights_endpoint +
                                   " for " +
                                   std::to_string(static_cast<int>(opt.learner_timeout_s)) + " s");
      continue;
    }
    last_heard = Clock::now();
    if (!heard) {
      logging::Info("%s: connected: the learner at %s is publishing", id.c_str(),
                    opt.weights_endpoint.c_str());
      heard = true;
    }
    if (in.has_control() && in.control().kind() == proto::Control::STOP) {
      logging::Info("%s: the learner said stop; %lld env steps sampled", id.c_str(),
                    static_cast<long long>(env_steps));
      return Status::Ok();
    }
    if (!in.has_weights() || streams.empty()) continue;
    const proto::Weights& w = in.weights();
    const int64_t version = w.policy_version();
    if (placed && w.generation() == generation && version <= done_version) continue;  // done
    if (w.window_start()) {
      if (placed)
        logging::Info("%s: weights version %lld starts a window%s: the streams begin new episodes",
                      id.c_str(), static_cast<long long>(version),
                      w.generation() != generation ? " after the learner went back" : "");
      // Every stream starts over from the checkpoint's version: new episodes, seeds from
      // (trial seed, stream, version) only.
      if (w.agents() > 0)
        for (Stream& s : streams) s.sampler->SetAgents(w.agents());
      for (Stream& s : streams)
        s.sampler->Restart(learner::StreamSeed(trial.algorithm().seed(), s.index, version, 1));
    } else if (!placed || w.generation() != generation || version != done_version + 1) {
      // New here, or versions went by without us: our streams cannot go on exactly.
      send_hello(!placed                        ? "new here"
                 : w.generation() != generation ? "the learner went back"
                                                : "weights versions went by");
      continue;
    } else if (w.agents() > 0) {
      for (Stream& s : streams) s.sampler->SetAgents(w.agents());
    }
    if (Status s = algo.value()->LoadWeights(w); !s.ok())
      return Status::Refused(id + ": the learner's weights do not fit this worker: " + s.message());
    if (!placed) {
      std::string list;
      for (const Stream& s : streams) list.append(" ").append(std::to_string(s.index));
      logging::Info("%s: streams%s, from weights version %lld", id.c_str(), list.c_str(),
                    static_cast<long long>(version));
    }
    placed = true;
    const auto version_start = Clock::now();
    const int64_t steps_before = env_steps;
    generation = w.generation();

    bool abandoned = false;
    for (Stream& s : streams) {
      s.sampler->Reseed(learner::StreamSeed(trial.algorithm().seed(), s.index, version, 0));
      for (int k = 0; k < plan.Spans(s.index) && !abandoned; ++k) {
        SampleResult r = s.sampler->Sample(plan.SpanSteps(s.index, k));
        env_steps += r.env_steps;
        proto::Envelope out;
        proto::FragmentBatch* f = out.mutable_fragments();
        learner::BatchToProto(r.batch, f);
        f->set_policy_version(version);
        f->set_generation(generation);
        f->set_worker_id(id);
        f->set_stream(s.index);
        f->set_seq(k);
        f->set_env_steps(r.env_steps);
        for (auto& e : r.episodes) *f->add_episodes() = std::move(e);
        *f->mutable_agents_ended() = r.agents_ended;
        if (Status st = push.value()->Send(out); !st.ok()) {
          // A span the learner never gets would hold its batch up for good: give the
          // streams up, and the next weights make this worker ask for a rollback.
          logging::Warn("%s: could not send fragments: %s", id.c_str(), st.message().c_str());
          abandoned = true;
        }
        // A new generation means the learner went back: this version's work is void.
        proto::Envelope next;
        while (sub.value()->Receive(&next, 0) == transport::Received::kMessage) {
          last_heard = Clock::now();
          if (next.has_control() && next.control().kind() == proto::Control::STOP) {
            logging::Info("%s: the learner said stop; %lld env steps sampled", id.c_str(),
                          static_cast<long long>(env_steps));
            return Status::Ok();
          }
          if (!next.has_weights()) continue;
          if (next.weights().generation() != generation) abandoned = true;
          pending = std::move(next);
          has_pending = true;
        }
      }
    }
    // A half-sampled version leaves the streams mid-span: only a window start helps.
    if (abandoned) {
      placed = false;
      logging::Info(
          "%s: weights version %lld abandoned half-sampled (the learner went back, or a send "
          "failed)",
          id.c_str(), static_cast<long long>(version));
    } else {
      done_version = version;
      logging::Info("%s: weights version %lld: %lld env steps sampled in %.2f s", id.c_str(),
                    static_cast<long long>(version),
                    static_cast<long long>(env_steps - steps_before), Since(version_start));
    }
  }
}

}  // namespace copo::worker
