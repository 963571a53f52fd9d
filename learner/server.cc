#include "learner/server.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <thread>
#include <unordered_map>
#include <unordered_set>

#include "common/config/trial_file.h"
#include "common/config/trial_settings.h"
#include "common/hash.h"
#include "common/logging/log.h"
#include "common/tfevents.h"
#include "common/transport/stream_file.h"
#include "learner/batch_assembler.h"
#include "learner/checkpoint.h"
#include "learner/fragment_codec.h"
#include "learner/results_files.h"
#include "learner/training_success.h"

namespace copo::learner {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// The parts of an algorithm that hold a non-finite number, as a phrase; empty when none.
std::string NonFinite(const Algorithm& algo) {
  auto bad = [](std::span<const float> p) {
    int64_t n = 0;
    for (float v : p) n += !std::isfinite(v);
    return n;
  };
  std::string what;
  auto add = [&](const char* name, std::span<const float> p) {
    if (const int64_t n = bad(p))
      what += (what.empty() ? "" : ", ") + std::string(name) + " (" + std::to_string(n) + " of " +
              std::to_string(p.size()) + " parameters)";
  };
  add("the policy", algo.policy().params());
  const char* critics[] = {"the individual critic", "the neighbourhood critic",
                           "the global critic"};
  for (int k = 0; k < 3; ++k)
    if (const nn::Mlp* c = algo.critic(k)) add(critics[k], c->params());
  if (!std::isfinite(algo.lcf().p) || !std::isfinite(algo.lcf().q))
    what += (what.empty() ? "" : ", ") + std::string("the LCF distribution");
  return what;
}

// The losses of an update that are not finite, as a phrase; empty when none.
std::string NonFinite(const UpdateStats& s) {
  std::string what;
  const std::pair<const char*, double> losses[] = {{"policy loss", s.policy_loss},
                                                   {"KL", s.kl},
                                                   {"entropy", s.entropy},
                                                   {"individual value loss", s.value_loss[0]},
                                                   {"neighbourhood value loss", s.value_loss[1]},
                                                   {"global value loss", s.value_loss[2]}};
  for (const auto& [name, v] : losses)
    if (!std::isfinite(v)) what += (what.empty() ? "" : ", ") + std::string(name);
  return what;
}

// A worker's Hello sends the batch back to the checkpoint: one identity gets that at most
// once in this many seconds, so that a flood of them cannot hold the trial there.
constexpr double kRollbackSpacingS = 5.0;
constexpr size_t kMaxTrackedWorkers = 1024;  // ids beyond are made up by a flood

// Iterations behind success_rate: about the span of the 20-episode window when episodes
// run their full 1000 steps over 2 streams of 512 steps a batch.
constexpr size_t kSuccessWindowIterations = 10;

double UnixTime() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

uint64_t FreshGeneration() {
  std::random_device rd;
  return (static_cast<uint64_t>(rd()) << 32) ^ rd() ^
         static_cast<uint64_t>(Clock::now().time_since_epoch().count());
}

}  // namespace

struct LearnerServer::Impl {
  proto::TrialConfig trial;
  ServerOptions options;
  std::unique_ptr<Algorithm> algo;
  std::unique_ptr<BatchAssembler> assembler;
  std::unique_ptr<transport::Channel> pull, pub;
  std::unique_ptr<transport::StreamWriter> recorder;
  int64_t iteration = 0, env_steps = 0, version = 0;
  uint64_t generation = 0;
  int64_t stale = 0, refused = 0, dropped = 0, rollbacks = 0;
  double time_offset = 0;  // training time before a resume
  // success_rate_smoothed of the last row: what picks checkpoints/best.
  double last_success = std::numeric_limits<double>::quiet_NaN();
  std::deque<proto::EpisodeMetrics> episodes;
  std::deque<proto::EpisodeMetrics> agent_endings;  // per iteration, the success window
  int64_t episodes_total = 0;
  std::string trial_id, experiment_id, config_json;
  std::unique_ptr<EventsWriter> events;  // TensorBoard
  std::unordered_set<std::string> refused_workers;
  std::unordered_map<std::string, Clock::time_point> last_rollback;  // per worker identity
  int64_t hellos_deferred = 0;
  std::string last_drop;  // why the latest span was dropped
  // The workers heard from, by id: for the log's arrivals and losses.
  struct Peer {
    Clock::time_point last_heard;
    int pid = 0;
    bool lost = false;
  };
  std::unordered_map<std::string, Peer> peers;
  // One per reason a message is dropped: the first few in full, then now and then.
  logging::Throttle hello_drops, stale_drops, span_drops, deferred_hellos;
  proto::Checkpoint window;  // the latest checkpoint: where a rollback goes
  std::ofstream progress, results;

  fs::path out() const { return fs::path(trial.out_dir()); }

  Status Publish() {
    proto::Envelope env;
    algo->SaveWeights(version, env.mutable_weights());
    env.mutable_weights()->set_generation(generation);
    env.mutable_weights()->set_window_start(iteration == window.iteration());
    if (algo->traits().curriculum)
      // CL's schedule (docs/spec.md 2.4): the share of agents for episodes that start now.
      env.mutable_weights()->set_agents(
          CurriculumAgents(trial.env().num_agents(), env_steps, trial.total_env_steps()));
    return pub->Send(env);
  }

  Status Checkpoint(double time_s) {
    proto::Checkpoint ckpt;
    algo->Save(&ckpt);
    ckpt.set_iteration(iteration);
    ckpt.set_env_steps(env_steps);
    ckpt.set_policy_version(version);
    ckpt.set_scenario(trial.env().scenario());
    ckpt.set_time_s(time_s);
    for (const auto& e : episodes) *ckpt.add_recent_episodes() = e;
    for (const auto& e : agent_endings) *ckpt.add_recent_agent_endings() = e;
    ckpt.set_episodes_total(episodes_total);
    // The best checkpoint by success_rate_smoothed (measure M3's) stays, whatever
    // keep_checkpoints prunes.
    const double rated =
        CountsForMeasures(algo->traits().curriculum, env_steps, trial.total_env_steps())
            ? last_success
            : std::numeric_limits<double>::quiet_NaN();
    const bool best = CarryBestCheckpoint(window, rated, iteration, &ckpt);
    // The record holds everything up to a checkpoint before the checkpoint exists.
    if (recorder)
      if (Status s = recorder->Sync(); !s.ok()) return s;
    if (Status s = WriteCheckpoint(trial.out_dir(), ckpt); !s.ok()) return s;
    if (best)
      if (Status s = MarkBestCheckpoint(trial.out_dir(), iteration); !s.ok()) return s;
    window = std::move(ckpt);
    logging::Info("checkpoint of iteration %lld written (%lld env steps%s)",
                  static_cast<long long>(iteration), static_cast<long long>(env_steps),
                  best ? ", the best so far" : "");
    if (Status s = PruneCheckpoints(trial.out_dir(), trial.keep_checkpoints()); !s.ok())
      logging::Warn("%s", s.message().c_str());  // the checkpoint is safe
    return Status::Ok();
  }

  // Back to a checkpoint: the weights and optimiser state, the counters, the metrics
  // window, and the rows written after it.
  Status Restore(const proto::Checkpoint& ckpt) {
    if (Status s = algo->Load(ckpt); !s.ok())
      return Status::Invalid("cannot resume from " + trial.out_dir() + ": " + s.message());
    if (const std::string bad = NonFinite(*algo); !bad.empty())
      return Status::Corrupt("the checkpoint of iteration " + std::to_string(ckpt.iteration()) +
                             " in " + trial.out_dir() + " holds non-finite numbers in " + bad);
    iteration = ckpt.iteration();
    env_steps = ckpt.env_steps();
    version = ckpt.policy_version();
    time_offset = ckpt.time_s();
    episodes.assign(ckpt.recent_episodes().begin(), ckpt.recent_episodes().end());
    agent_endings.assign(ckpt.recent_agent_endings().begin(), ckpt.recent_agent_endings().end());
    episodes_total = ckpt.episodes_total();
    last_success = std::numeric_limits<double>::quiet_NaN();
    if (&ckpt != &window) window = ckpt;
    progress.close();
    results.close();
    if (Status s = CutRows((out() / "progress.csv").string(), true, iteration); !s.ok()) return s;
    if (Status s = CutRows((out() / "result.json").string(), false, iteration); !s.ok()) return s;
    return OpenResults();
  }

  Status OpenResults() {
    const fs::path progress_path = out() / "progress.csv";
    std::error_code ec;
    const bool fresh = !fs::exists(progress_path) || fs::file_size(progress_path, ec) == 0;
    progress.open(progress_path, std::ios::app);
    results.open(out() / "result.json", std::ios::app);
    if (!progress || !results)
      return Status::IoError("cannot write the results in " + out().string());
    if (fresh) {
      const auto& cols = ProgressColumns();
      for (size_t i = 0; i < cols.size(); ++i) progress << (i ? "," : "") << cols[i];
      progress << '\n' << std::flush;
    }
    // An events file cannot be cut like the rows: a new one starts with a restart mark at
    // the first step to come, and TensorBoard drops the older files' points from there.
    events.reset();
    auto w = EventsWriter::Open(out().string());
    if (!w.ok()) return w.status();
    events = std::move(w.value());
    return events->Write(SessionStartEvent(UnixTime(), env_steps + 1));
  }

  // One TensorBoard scalar per numeric column that has a value; step: env steps, as
  // Tune's (timesteps_total), the x axis of CoPO's plots.
  Status WriteEvents(const proto::IterationMetrics& row) {
    using FD = google::protobuf::FieldDescriptor;
    const auto* d = row.GetDescriptor();
    const auto* r = row.GetReflection();
    std::vector<std::pair<std::string, float>> scalars;
    for (int i = 0; i < d->field_count(); ++i) {
      const auto* f = d->field(i);
      if (!r->HasField(row, f) || f->name() == "timestamp") continue;
      double v;
      switch (f->cpp_type()) {
        case FD::CPPTYPE_INT32:
          v = r->GetInt32(row, f);
          break;
        case FD::CPPTYPE_INT64:
          v = static_cast<double>(r->GetInt64(row, f));
          break;
        case FD::CPPTYPE_DOUBLE:
          v = r->GetDouble(row, f);
          break;
        default:
          continue;  // done, trial_id, experiment_id
      }
      if (std::isfinite(v)) scalars.emplace_back(f->name(), static_cast<float>(v));
    }
    return events->Write(ScalarsEvent(UnixTime(), row.env_steps(), scalars));
  }

  // Tell the workers, a few times over: a SUB that is reconnecting may miss one.
  void TellStop() {
    proto::Envelope stop;
    stop.mutable_control()->set_kind(proto::Control::STOP);
    for (int i = 0; i < 3; ++i) {
      (void)pub->Send(stop);
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }

  // A worker cannot continue its streams exactly: every stream starts again from the
  // latest checkpoint, under a new generation, so the batch stays what it would have been.
  Status Rollback(const std::string& who) {
    const int64_t from = iteration;
    if (Status s = Restore(window); !s.ok()) return s;
    generation = FreshGeneration();
    assembler->Begin(version, generation);
    ++rollbacks;
    logging::Info(
        "%s lost its streams at iteration %lld; back to iteration %lld (the latest checkpoint), "
        "rollback %lld",
        who.c_str(), static_cast<long long>(from + 1), static_cast<long long>(iteration),
        static_cast<long long>(rollbacks));
    return Publish();
  }

  // Arrivals, returns and losses of workers, as their messages come or stop coming.
  void Heard(const std::string& id, int pid) {
    auto it = peers.find(id);
    if (it == peers.end()) {
      if (peers.size() >= kMaxTrackedWorkers) return;
      it = peers.emplace(id, Peer{}).first;
      it->second.pid = pid;
      if (pid > 0)
        logging::Info("%s arrived (pid %d)", id.c_str(), pid);
      else
        logging::Info("%s arrived", id.c_str());
    } else if (pid > 0 && it->second.pid > 0 && pid != it->second.pid) {
      logging::Info("%s lost: its process (pid %d) is gone; it is back as pid %d", id.c_str(),
                    it->second.pid, pid);
      it->second.pid = pid;
    } else if (it->second.lost) {
      logging::Info("%s is back after %.0f s of silence", id.c_str(), Since(it->second.last_heard));
    }
    if (pid > 0) it->second.pid = pid;
    it->second.lost = false;
    it->second.last_heard = Clock::now();
  }
  void LookForLostWorkers() {
    for (auto& [id, peer] : peers)
      if (!peer.lost && Since(peer.last_heard) > trial.worker_silence_limit_s()) {
        peer.lost = true;
        logging::Warn("%s lost: nothing heard from it for %g s", id.c_str(),
                      trial.worker_silence_limit_s());
      }
  }
};

LearnerServer::LearnerServer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
LearnerServer::~LearnerServer() = default;
const std::string& LearnerServer::fragments_endpoint() const { return impl_->pull->endpoint(); }
const std::string& LearnerServer::weights_endpoint() const { return impl_->pub->endpoint(); }
int64_t LearnerServer::iteration() const { return impl_->iteration; }
int64_t LearnerServer::env_steps() const { return impl_->env_steps; }
int64_t LearnerServer::stale_fragments() const { return impl_->stale; }
int64_t LearnerServer::refused_fragments() const { return impl_->refused + impl_->dropped; }
int64_t LearnerServer::dropped_messages() const { return impl_->pull->dropped(); }
int64_t LearnerServer::rollbacks() const { return impl_->rollbacks; }
const Algorithm& LearnerServer::algorithm() const { return *impl_->algo; }

StatusOr<std::unique_ptr<LearnerServer>> LearnerServer::Create(const proto::TrialConfig& trial,
                                                               transport::Context& ctx,
                                                               const ServerOptions& options) {
  if (trial.out_dir().empty()) return Status::Invalid("trial has no out_dir");
  if (trial.obs_dim() <= 0)
    return Status::Invalid("trial has no obs_dim (resolve it with copo train)");
  if (Status s = config::ValidateTrial(trial); !s.ok()) return s;
  auto impl = std::make_unique<Impl>();
  impl->trial = trial;
  impl->options = options;
  auto algo = Algorithm::Create(trial.algorithm(), trial.obs_dim(), trial.extra_dim());
  if (!algo.ok()) return algo.status();
  impl->algo = std::move(algo.value());
  impl->assembler = std::make_unique<BatchAssembler>(trial);
  impl->generation = FreshGeneration();
  impl->trial_id = TrialId(trial);
  char eid[33];
  std::snprintf(eid, sizeof eid, "%016llx%016llx",
                static_cast<unsigned long long>(FreshGeneration()),
                static_cast<unsigned long long>(FreshGeneration()));
  impl->experiment_id = eid;
  AppendJson(trial, true, &impl->config_json);

  const fs::path out(trial.out_dir());
  std::error_code ec;
  fs::create_directories(out, ec);
  if (!options.resume &&
      (fs::exists(out / "checkpoints" / "latest") ||
       (fs::exists(out / "progress.csv") && fs::file_size(out / "progress.csv", ec) > 0)))
    return Status::Invalid("results folder " + out.string() +
                           " already has results; resume it (--resume) or use another folder");

  // What may be refused (the address, the keys, a busy record) is tried before any result
  // is written, so that a refused start leaves the folder as it was.
  const std::string host = options.bind_host.empty() ? trial.learner_address() : options.bind_host;
  const std::string port0 = trial.learner_port() ? std::to_string(trial.learner_port()) : "*";
  const std::string port1 = trial.learner_port() ? std::to_string(trial.learner_port() + 1) : "*";
  transport::ChannelOptions copt;
  copt.max_frame_bytes = static_cast<std::size_t>(
      std::max<int64_t>(1, std::min(trial.max_message_bytes(), MaxFragmentMessageBytes(trial))));
  auto pull = transport::Channel::Bind(ctx, transport::SocketKind::kPull, host + ":" + port0,
                                       options.security, copt);
  if (!pull.ok()) return pull.status();
  transport::ChannelOptions wopt;  // weights may be large; the limit is for what comes in
  auto pub = transport::Channel::Bind(ctx, transport::SocketKind::kPub, host + ":" + port1,
                                      options.security, wopt);
  if (!pub.ok()) return pub.status();
  impl->pull = std::move(pull.value());
  impl->pub = std::move(pub.value());
  if (!options.record_path.empty()) {
    // A restart appends to its trial's record; a new trial starts it over, once it holds
    // the file's lock (a record another trial is writing is refused as busy).
    auto w = transport::StreamWriter::Open(options.record_path, /*fresh=*/!options.resume);
    if (!w.ok()) return w.status();
    impl->recorder = std::move(w.value());
  }
  if (options.resume) {
    auto ckpt = ReadLatestCheckpoint(trial.out_dir());
    if (!ckpt.ok()) return ckpt.status();
    if (Status s = impl->Restore(ckpt.value()); !s.ok()) return s;
    logging::Info("resuming from the checkpoint of iteration %lld (%lld of %lld env steps)",
                  static_cast<long long>(impl->iteration), static_cast<long long>(impl->env_steps),
                  static_cast<long long>(trial.total_env_steps()));
  } else {
    // Iteration 0 is a checkpoint too, so that a restart always has one to go back to.
    if (Status s = impl->OpenResults(); !s.ok()) return s;
    if (Status s = impl->Checkpoint(0); !s.ok()) return s;
  }
  return std::unique_ptr<LearnerServer>(new LearnerServer(std::move(impl)));
}

Status LearnerServer::Run() {
  Impl& m = *impl_;
  const auto start = Clock::now();
  auto elapsed = [&] { return m.time_offset + Since(start); };
  double transport_s = 0, wait_s = 0;
  auto iteration_start = Clock::now();
  auto last_publish = Clock::now();
  auto last_look = Clock::now();
  m.assembler->Begin(m.version, m.generation);
  if (Status s = m.Publish(); !s.ok()) return s;

  while (m.env_steps < m.trial.total_env_steps() && !stop_) {
    // Re-publish now and then: a worker that (re)joined has missed the last broadcast.
    if (Since(last_publish) > 1.0) {
      if (Status s = m.Publish(); !s.ok()) return s;
      last_publish = Clock::now();
    }
    if (Since(last_look) > 1.0) {
      m.LookForLostWorkers();
      last_look = Clock::now();
    }
    proto::Envelope env;
    auto t0 = Clock::now();
    transport::Received got = m.pull->Receive(&env, 0);
    if (got == transport::Received::kTimeout) {
      got = m.pull->Receive(&env, 100);
      wait_s += Since(t0);
      t0 = Clock::now();
    }
    if (got != transport::Received::kMessage) continue;
    if (env.has_heartbeat()) {
      if (env.heartbeat().role() == "worker" && !env.heartbeat().id().empty())
        m.Heard(env.heartbeat().id(), env.heartbeat().pid());
      continue;
    }
    if (env.has_hello()) {
      const proto::Hello& h = env.hello();
      if (h.role() != "worker" || h.obs_dim() != m.trial.obs_dim() ||
          h.extra_dim() != m.trial.extra_dim() || h.scenario() != m.trial.env().scenario()) {
        ++m.dropped;  // not one of this trial's workers: it may not send the trial back
        if (m.hello_drops.Pass())
          logging::Warn(
              "dropped a hello from %s: not a worker of this trial (role '%s', scenario '%s', "
              "obs_dim %d, extra_dim %d; the trial's: '%s', %d, %d); %lld messages dropped so "
              "far",
              h.id().c_str(), h.role().c_str(), h.scenario().c_str(), h.obs_dim(), h.extra_dim(),
              m.trial.env().scenario().c_str(), m.trial.obs_dim(), m.trial.extra_dim(),
              static_cast<long long>(m.dropped));
        continue;
      }
      m.Heard(h.id(), h.pid());
      // Nothing to redo at a window start: the broadcast restarts the streams anyway.
      if (m.iteration != m.window.iteration()) {
        if (m.last_rollback.size() > 4096) m.last_rollback.clear();  // ids made up by a flood
        Clock::time_point& last = m.last_rollback[h.id()];
        if (last != Clock::time_point() && Since(last) < kRollbackSpacingS) {
          ++m.hellos_deferred;
          if (m.deferred_hellos.Pass())
            logging::Warn(
                "%s asked to go back again within %.0f s; not yet (%lld such requests "
                "so far)",
                h.id().c_str(), kRollbackSpacingS, static_cast<long long>(m.hellos_deferred));
          if (Status s = m.Publish(); !s.ok()) return s;
          last_publish = Clock::now();
          continue;
        }
        last = Clock::now();
        if (Status s = m.Rollback(h.id()); !s.ok()) return s;
        transport_s = wait_s = 0;
        iteration_start = Clock::now();
      } else if (Status s = m.Publish(); !s.ok()) {
        return s;
      }
      last_publish = Clock::now();
      continue;
    }
    if (!env.has_fragments()) continue;
    const proto::FragmentBatch& f = env.fragments();
    if (!f.worker_id().empty()) m.Heard(f.worker_id(), 0);
    // The stream keeps what the assembler judged, so that replay judges it alike.
    if (m.recorder && f.policy_version() == m.version && f.generation() == m.generation)
      if (Status s = m.recorder->Write(env); !s.ok()) return s;
    std::string why;
    switch (m.assembler->Offer(f, &why)) {
      case BatchAssembler::Verdict::kAccepted:
        break;
      case BatchAssembler::Verdict::kStale: {
        ++m.stale;
        if (m.stale_drops.Pass())
          logging::Warn(
              "dropped a fragment from %s: stale (weights version %lld, the batch is of %lld); "
              "%lld stale so far",
              f.worker_id().c_str(), static_cast<long long>(f.policy_version()),
              static_cast<long long>(m.version), static_cast<long long>(m.stale));
        break;
      }
      case BatchAssembler::Verdict::kForeign:
        ++m.refused;
        if (m.refused_workers.insert(f.worker_id()).second)
          logging::Warn("refusing fragments from worker %s: %s (%lld refused so far)",
                        f.worker_id().c_str(), why.c_str(), static_cast<long long>(m.refused));
        break;
      default: {
        ++m.dropped;
        m.last_drop = why;
        if (m.span_drops.Pass())
          logging::Warn("dropped fragments from %s (%lld so far): %s", f.worker_id().c_str(),
                        static_cast<long long>(m.dropped), why.c_str());
        break;
      }
    }
    transport_s += Since(t0);
    if (!m.assembler->complete()) continue;

    // The update (docs/spec.md 2.2 / 2.3).
    BatchAssembler::Assembled a = m.assembler->Take();
    const double sample_s = Since(iteration_start);
    const auto t_learn = Clock::now();
    // A batch with nothing to train on, or an update that leaves a number non-finite, ends
    // the trial here (exit 8), before anything of it is written, published or checkpointed:
    // a trial must never end "done" with a policy that did not train.
    const std::string at = "iteration " + std::to_string(m.iteration + 1) + ": ";
    const std::string intact =
        "; the checkpoint of iteration " + std::to_string(m.window.iteration()) + " is intact";
    if (a.batch.size() == 0) {
      m.TellStop();
      return Status::Corrupt(at + "every span of the batch was dropped (the last: " + m.last_drop +
                             "); nothing to train on" + intact);
    }
    StatusOr<UpdateStats> stats = m.algo->Update(a.batch);
    const double learn_s = Since(t_learn);
    if (!stats.ok()) {
      m.TellStop();
      return Status::Corrupt(at + "the update refused its batch: " + stats.status().message() +
                             intact);
    }
    std::string non_finite = NonFinite(*m.algo);
    if (const std::string losses = NonFinite(stats.value()); !losses.empty())
      non_finite += (non_finite.empty() ? "" : "; ") + std::string("its ") + losses;
    if (!non_finite.empty()) {
      m.TellStop();
      return Status::Corrupt(at + "the update made " + non_finite + " non-finite" + intact);
    }
    m.env_steps += a.env_steps;
    ++m.iteration;
    ++m.version;
    const size_t finished = a.episodes.size();
    for (auto& e : a.episodes) m.episodes.push_back(std::move(e));
    // docs/spec.md 3.2: RLlib 1.2's CollectMetrics(min_history=metrics_smoothing_episodes)
    // summarises this iteration's episodes, topped up with the latest earlier ones.
    const double smoothed = SmoothedSuccess(m.episodes, finished, m.trial.smoothing_episodes());
    const size_t kept = static_cast<size_t>(
        std::max({1, m.trial.metrics_episodes(), m.trial.smoothing_episodes()}));
    while (m.episodes.size() > kept) m.episodes.pop_front();
    // The metrics columns below are over the last metrics_episodes of them.
    const auto recent =
        m.episodes.end() - std::min(static_cast<ptrdiff_t>(m.episodes.size()),
                                    static_cast<ptrdiff_t>(m.trial.metrics_episodes()));

    proto::IterationMetrics row;
    row.set_iteration(m.iteration);
    row.set_env_steps(m.env_steps);
    row.set_time_s(elapsed());
    row.set_env_steps_per_s(a.env_steps / std::max(1e-9, Since(iteration_start)));
    // Success over agents, whatever their episode: agents end all through a batch, whole
    // episodes (up to 1000 steps) seldom inside the first ones.
    m.agent_endings.push_back(a.agents_ended);
    while (m.agent_endings.size() > kSuccessWindowIterations) m.agent_endings.pop_front();
    int64_t ended = 0, succeeded = 0;
    for (const auto& e : m.agent_endings) {
      ended += e.agents();
      succeeded += e.successes();
    }
    row.set_agents_ended(static_cast<int>(ended));
    if (ended > 0) {
      row.set_success_rate(static_cast<double>(succeeded) / ended);
      row.set_success(row.success_rate());
    }
    if (std::isfinite(smoothed)) row.set_success_rate_smoothed(smoothed);
    if (recent != m.episodes.end()) {
      double eff = 0, safety = 0, reward = 0, length = 0;
      for (auto it = recent; it != m.episodes.end(); ++it) {
        const proto::EpisodeMetrics& e = *it;
        const int fails = e.crash_vehicle() + e.crash_object() + e.out_of_road();
        eff += e.steps() ? double(e.successes() - fails) / e.steps() : 0.0;  // docs/spec.md 3
        safety += fails;
        reward += e.agents() ? e.reward_sum() / e.agents() : 0.0;
        length += e.steps();
      }
      const double k = static_cast<double>(m.episodes.end() - recent);
      row.set_efficiency(eff / k);
      row.set_safety(safety / k);
      row.set_episode_reward(reward / k);
      row.set_episode_length(length / k);
      row.set_episode_reward_mean(row.episode_reward());
      row.set_episode_len_mean(row.episode_length());
    }
    row.set_episodes(static_cast<int>(m.episodes.end() - recent));
    row.set_lcf_mu_deg(m.algo->lcf().mu_degrees());
    row.set_lcf_sigma_deg(m.algo->lcf().sigma_degrees());
    if (stats.ok()) {
      row.set_kl(stats->kl);
      row.set_kl_coeff(stats->kl_coeff);
      row.set_policy_loss(stats->policy_loss);
      row.set_value_loss_individual(stats->value_loss[0]);
      row.set_value_loss_neighbour(stats->value_loss[1]);
      row.set_value_loss_global(stats->value_loss[2]);
      row.set_entropy(stats->entropy);
      row.set_lcf_grad_means(stats->lcf_grad_means);
      row.set_lcf_grad_covariance(stats->lcf_grad_covariance);
    }
    row.set_stale_fragments(m.stale);
    row.set_dropped_messages(m.pull->dropped() + m.refused + m.dropped);
    row.set_sample_s(std::max(0.0, sample_s - transport_s));
    row.set_learn_s(learn_s);
    row.set_transport_s(transport_s);
    row.set_agents(
        m.algo->traits().curriculum
            ? CurriculumAgents(m.trial.env().num_agents(), m.env_steps, m.trial.total_env_steps())
            : m.trial.env().num_agents());
    row.set_timesteps_total(m.env_steps);
    row.set_training_iteration(m.iteration);
    row.set_time_total_s(row.time_s());
    row.set_time_this_iter_s(Since(iteration_start));
    row.set_episodes_this_iter(static_cast<int>(a.episodes.size()));
    m.episodes_total += static_cast<int64_t>(a.episodes.size());
    row.set_episodes_total(m.episodes_total);
    row.set_timestamp(static_cast<int64_t>(UnixTime()));
    row.set_done(m.env_steps >= m.trial.total_env_steps());
    row.set_trial_id(m.trial_id);
    row.set_experiment_id(m.experiment_id);
    m.last_success = row.has_success_rate_smoothed() ? row.success_rate_smoothed()
                                                     : std::numeric_limits<double>::quiet_NaN();
    m.progress << CsvRow(row) << '\n' << std::flush;
    m.results << JsonRow(row, m.config_json) << '\n' << std::flush;
    if (!m.progress || !m.results)
      return Status::IoError("cannot write the results in " + m.trial.out_dir() + ": " +
                             std::strerror(errno));
    if (Status s = m.WriteEvents(row); !s.ok()) return s;
    logging::Info(
        "iteration %lld: %lld env steps (%lld of %lld), success %s, kl %.5f, policy loss %.4f, "
        "%.0f env steps/s, learning %.2f s, %lld stale, %lld dropped",
        static_cast<long long>(m.iteration), static_cast<long long>(a.env_steps),
        static_cast<long long>(m.env_steps), static_cast<long long>(m.trial.total_env_steps()),
        row.has_success_rate() ? std::to_string(row.success_rate()).substr(0, 5).c_str() : "-",
        row.kl(), row.policy_loss(), row.env_steps_per_s(), learn_s,
        static_cast<long long>(m.stale), static_cast<long long>(row.dropped_messages()));

    if (m.iteration % std::max(1, m.trial.checkpoint_every()) == 0 ||
        m.env_steps >= m.trial.total_env_steps())
      if (Status s = m.Checkpoint(elapsed()); !s.ok()) return s;
    m.assembler->Begin(m.version, m.generation);
    transport_s = wait_s = 0;
    iteration_start = Clock::now();
    if (Status s = m.Publish(); !s.ok()) return s;
    last_publish = Clock::now();
  }
  m.TellStop();
  if (m.recorder)
    if (Status s = m.recorder->Close(); !s.ok()) return s;
  if (m.env_steps < m.trial.total_env_steps())
    // No checkpoint mid-window: the streams could not restart from it as they ran.
    return Status::Interrupted("stopped at iteration " + std::to_string(m.iteration) +
                               "; a resume continues from the checkpoint of iteration " +
                               std::to_string(m.window.iteration()));
  return Status::Ok();
}

}  // namespace copo::learner
