// copo._copo: the C++ side of the Python package. The package's .py files build the
// PettingZoo-style dict API on `Env` (arrays in agent order) and re-export `VectorEnv`
// (fixed-shape arrays, the GIL released while stepping) and `Policy`.
#include <google/protobuf/descriptor.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include "common/nn/blas_bench.h"
#include "common/rng.h"
#include "learner/checkpoint.h"
#include "learner/npz_policy.h"
#include "python/src/frame.h"
#include "rollout_worker/policy.h"
#include "sim/env.h"
#include "sim/scenario.h"

namespace py = pybind11;

namespace copo::python {
namespace {

using FloatIn = py::array_t<float, py::array::c_style | py::array::forcecast>;
using google::protobuf::FieldDescriptor;

std::string Join(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// Status kinds as the Python exceptions a caller expects.
[[noreturn]] void Raise(const Status& s) {
  switch (s.code()) {
    case Status::Code::kNotFound:
      PyErr_SetString(PyExc_FileNotFoundError, s.message().c_str());
      throw py::error_already_set();
    case Status::Code::kIoError:
      PyErr_SetString(PyExc_OSError, s.message().c_str());
      throw py::error_already_set();
    default:
      throw py::value_error(s.message());
  }
}

std::string ShapeOf(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// ---- settings: keyword arguments onto proto::EnvConfig fields by name ----

// EnvConfig fields that only training reads (the rollout sampler's neighbourhood reward,
// rollout_worker/sampler.cc): an env here never looks at them, so they are refused.
bool TrainingOnly(const std::string& field) {
  return field == "neighbour_radius_m" || field == "neighbours_after_step";
}

// The fields a Python env takes: every EnvConfig field but the scenario and the above.
bool PythonSetting(const std::string& field) { return field != "scenario" && !TrainingOnly(field); }

std::vector<std::string> SettingNames() {
  std::vector<std::string> names;
  const auto* d = proto::EnvConfig::descriptor();
  for (int i = 0; i < d->field_count(); ++i)
    if (PythonSetting(d->field(i)->name())) names.push_back(d->field(i)->name());
  return names;
}

void CheckScenario(const std::string& scenario) {
  const std::vector<std::string> names = sim::ScenarioNames();
  if (std::find(names.begin(), names.end(), scenario) == names.end())
    throw py::value_error("unknown scenario '" + scenario + "'; valid: " + Join(names));
}

proto::EnvConfig MakeConfig(const std::string& scenario, const py::dict& settings) {
  CheckScenario(scenario);
  proto::EnvConfig c;
  c.set_scenario(scenario);
  const auto* d = c.GetDescriptor();
  const auto* r = c.GetReflection();
  for (const auto& [k, v] : settings) {
    const std::string key = py::str(k);
    const FieldDescriptor* f = d->FindFieldByName(key);
    if (f && TrainingOnly(key))
      throw py::value_error("setting '" + key +
                            "' does nothing in a Python env: only training reads it (CoPO's "
                            "neighbourhood reward); set it in a trial (env." +
                            key + ")");
    if (!f || key == "scenario")
      throw py::type_error("unknown setting '" + key + "'; valid: " + Join(SettingNames()));
    const bool is_bool = py::isinstance<py::bool_>(v);
    const bool is_int = py::isinstance<py::int_>(v) && !is_bool;
    switch (f->cpp_type()) {
      case FieldDescriptor::CPPTYPE_INT32: {
        if (!is_int) throw py::type_error("setting '" + key + "' takes an int");
        const long long x = v.cast<long long>();
        if (x < std::numeric_limits<int32_t>::min() || x > std::numeric_limits<int32_t>::max())
          throw py::value_error("setting '" + key + "' is out of range");
        r->SetInt32(&c, f, static_cast<int32_t>(x));
        break;
      }
      case FieldDescriptor::CPPTYPE_DOUBLE:
        if (!is_int && !py::isinstance<py::float_>(v))
          throw py::type_error("setting '" + key + "' takes a number");
        r->SetDouble(&c, f, v.cast<double>());
        break;
      case FieldDescriptor::CPPTYPE_BOOL:
        if (!is_bool) throw py::type_error("setting '" + key + "' takes True or False");
        r->SetBool(&c, f, v.cast<bool>());
        break;
      case FieldDescriptor::CPPTYPE_ENUM: {
        const auto* e = f->enum_type();
        std::vector<std::string> valid;
        for (int i = 0; i < e->value_count(); ++i) valid.push_back(Lower(e->value(i)->name()));
        const google::protobuf::EnumValueDescriptor* ev = nullptr;
        if (py::isinstance<py::str>(v)) {
          std::string name = v.cast<std::string>();
          for (char& ch : name)
            ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
          ev = e->FindValueByName(name);
        }
        if (!ev)
          throw py::value_error("setting '" + key + "' takes one of: " + Join(valid) + "; got " +
                                std::string(py::repr(v)));
        r->SetEnum(&c, f, ev);
        break;
      }
      case FieldDescriptor::CPPTYPE_STRING:
        if (!py::isinstance<py::str>(v)) throw py::type_error("setting '" + key + "' takes a str");
        r->SetString(&c, f, v.cast<std::string>());
        break;
      default:
        throw py::type_error("setting '" + key + "' cannot be set from Python");
    }
  }
  return c;
}

// Every setting's effective value (the defaults included), for repr and for users.
py::dict ConfigDict(const proto::EnvConfig& c) {
  py::dict out;
  const auto* d = c.GetDescriptor();
  const auto* r = c.GetReflection();
  for (int i = 0; i < d->field_count(); ++i) {
    const FieldDescriptor* f = d->field(i);
    if (TrainingOnly(f->name())) continue;
    const char* name = f->name().c_str();
    switch (f->cpp_type()) {
      case FieldDescriptor::CPPTYPE_INT32:
        out[name] = r->GetInt32(c, f);
        break;
      case FieldDescriptor::CPPTYPE_DOUBLE:
        out[name] = r->GetDouble(c, f);
        break;
      case FieldDescriptor::CPPTYPE_BOOL:
        out[name] = r->GetBool(c, f);
        break;
      case FieldDescriptor::CPPTYPE_ENUM:
        out[name] = Lower(r->GetEnum(c, f)->name());
        break;
      case FieldDescriptor::CPPTYPE_STRING:
        out[name] = r->GetString(c, f);
        break;
      default:
        break;
    }
  }
  return out;
}

std::unique_ptr<sim::MultiAgentEnv> CreateEnv(const proto::EnvConfig& config) {
  auto env = sim::MultiAgentEnv::Create(config);
  if (!env.ok()) Raise(env.status());
  return std::move(env.value());
}

template <typename T>
py::array_t<T> Array(std::vector<py::ssize_t> shape) {
  return py::array_t<T>(shape);
}

std::vector<std::string> EventNames() {
  std::vector<std::string> names;
  for (int e = 0; e <= static_cast<int>(sim::Event::kHorizon); ++e)
    names.push_back(sim::EventName(static_cast<sim::Event>(e)));
  return names;
}

// ---- Env: one MultiAgentEnv, arrays in the env's agent order ----

class Env {
 public:
  Env(const std::string& scenario, const py::dict& settings, bool zero_non_finite)
      : env_(CreateEnv(MakeConfig(scenario, settings))), zero_non_finite_(zero_non_finite) {}

  void Reset(uint64_t seed) {
    {
      py::gil_scoped_release release;
      env_->Reset(seed);
      log_.Begin(*env_);
    }
    seed_ = seed;
    reset_ = true;
  }

  py::array_t<int64_t> AgentIds() const {
    const auto ids = env_->agent_ids();
    auto out = Array<int64_t>({static_cast<py::ssize_t>(ids.size())});
    std::copy(ids.begin(), ids.end(), out.mutable_data());
    return out;
  }

  py::array_t<float> Observations() const {
    const auto obs = env_->observations();
    const int d = env_->obs_dim();
    auto out = Array<float>({static_cast<py::ssize_t>(obs.size() / d), d});
    std::copy(obs.begin(), obs.end(), out.mutable_data());
    return out;
  }

  // The step's outcome for the agents that acted, in the order of agent_ids() before it.
  py::dict Step(const FloatIn& actions) {
    if (!reset_) throw py::value_error("call reset() before step()");
    const py::ssize_t n = static_cast<py::ssize_t>(env_->agent_ids().size());
    if (actions.ndim() != 2 || actions.shape(0) != n || actions.shape(1) != 2)
      throw py::value_error("actions must have shape (" + std::to_string(n) +
                            ", 2), one (steer, throttle) per live agent, got " + ShapeOf(actions));
    // A non-finite action would reach the vehicle's state and every observation after it.
    actions_.assign(actions.data(), actions.data() + 2 * n);
    const auto live = env_->agent_ids();
    replaced_.clear();
    for (py::ssize_t a = 0; a < n; ++a) {
      float& x = actions_[2 * a];
      float& y = actions_[2 * a + 1];
      if (std::isfinite(x) && std::isfinite(y)) continue;
      if (!zero_non_finite_)
        throw py::value_error("the action of agent" + std::to_string(live[a]) +
                              " is not finite: (" + std::to_string(x) + ", " + std::to_string(y) +
                              ")");
      x = y = 0.0f;
      replaced_.push_back(live[a]);
    }
    non_finite_replaced_ += static_cast<int64_t>(replaced_.size());
    const sim::StepBatch* b;
    {
      py::gil_scoped_release release;
      b = &env_->Step(actions_);
      log_.Record(*env_);
    }
    const py::ssize_t m = static_cast<py::ssize_t>(b->ids.size());
    auto ids = Array<int64_t>({m});
    auto obs = Array<float>({m, env_->obs_dim()});
    auto reward = Array<float>({m});
    auto term = Array<bool>({m});
    auto trunc = Array<bool>({m});
    auto event = Array<int8_t>({m});
    auto steps = Array<int32_t>({m});
    auto pos = Array<double>({m, 2});
    auto heading = Array<double>({m});
    auto speed = Array<double>({m});
    std::copy(b->obs.begin(), b->obs.end(), obs.mutable_data());
    for (py::ssize_t a = 0; a < m; ++a) {
      const sim::AgentInfo& info = b->info[a];
      ids.mutable_data()[a] = b->ids[a];
      reward.mutable_data()[a] = b->reward[a];
      term.mutable_data()[a] = b->terminated[a] != 0;
      trunc.mutable_data()[a] = b->truncated[a] != 0;
      event.mutable_data()[a] = static_cast<int8_t>(info.event);
      steps.mutable_data()[a] = info.steps;
      pos.mutable_data()[2 * a] = info.pos.x;
      pos.mutable_data()[2 * a + 1] = info.pos.y;
      heading.mutable_data()[a] = info.heading;
      speed.mutable_data()[a] = info.speed;
    }
    py::dict out;
    out["ids"] = ids;
    out["obs"] = obs;
    out["reward"] = reward;
    out["terminated"] = term;
    out["truncated"] = trunc;
    out["event"] = event;
    out["steps"] = steps;
    out["pos"] = pos;
    out["heading"] = heading;
    out["speed"] = speed;
    py::list replaced;
    for (sim::AgentId id : replaced_) replaced.append(id);
    out["non_finite_replaced"] = replaced;
    return out;
  }

  py::array_t<uint8_t> Render(int long_side_px) const {
    if (!log_.started()) throw py::value_error("call reset() before render()");
    StatusOr<RgbImage> img = Status::Invalid("");
    {
      py::gil_scoped_release release;
      img = RenderRgb(*env_, log_.log(), long_side_px, seed_);
    }
    if (!img.ok()) Raise(img.status());
    auto out = Array<uint8_t>({img->height, img->width, 3});
    std::memcpy(out.mutable_data(), img->rgb.data(), img->rgb.size());
    return out;
  }

  const sim::MultiAgentEnv& env() const { return *env_; }
  int64_t non_finite_actions() const { return non_finite_replaced_; }

 private:
  std::unique_ptr<sim::MultiAgentEnv> env_;
  bool zero_non_finite_ = false;
  int64_t non_finite_replaced_ = 0;
  std::vector<float> actions_;
  std::vector<sim::AgentId> replaced_;
  LiveLog log_;
  uint64_t seed_ = 0;
  bool reset_ = false;
};

// ---- VectorEnv: num_envs envs on a pool of worker threads, EnvPool-style ----
//
// Arrays are (k, max_agents, ...) for the k envs a call returns, max_agents = the config's
// num_agents (the cap on live vehicles). Each env has one row ("slot") per agent while the
// agent lives. A new agent takes a free slot, preferring one not freed in this very step;
// when it must reuse one (a success removed and a respawn in the same step), the step's
// reward / terminated / truncated / final_obs in that slot are the old agent's, and obs,
// mask and agent_id the new one's, like a gymnasium vector env's autoreset.
//
// Work goes to the worker threads as tasks (reset or step one env); an env is idle, busy
// (a task queued or running) or ready (its result waits for recv). The threads never take
// the GIL, so they step envs while Python runs; every env is stepped by one thread at a
// time and depends on nothing else, so results do not depend on the number of threads.
class VectorEnv {
 public:
  VectorEnv(const std::string& scenario, int num_envs, int num_threads, int batch_size,
            bool zero_non_finite, bool render, const py::dict& settings)
      : zero_non_finite_(zero_non_finite), render_(render) {
    if (num_envs < 1) throw py::value_error("num_envs must be >= 1");
    if (num_threads < 1) throw py::value_error("num_threads must be >= 1");
    if (batch_size < 1 || batch_size > num_envs)
      throw py::value_error("batch_size must be in [1, num_envs] = [1, " +
                            std::to_string(num_envs) + "], got " + std::to_string(batch_size));
    const proto::EnvConfig config = MakeConfig(scenario, settings);
    for (int i = 0; i < num_envs; ++i) envs_.push_back(CreateEnv(config));
    batch_size_ = batch_size;
    base_seed_.resize(num_envs);
    for (int e = 0; e < num_envs; ++e) base_seed_[e] = static_cast<uint64_t>(e);
    max_agents_ = envs_[0]->num_agents();
    obs_dim_ = envs_[0]->obs_dim();
    const size_t m = max_agents_, d = obs_dim_;
    slots_.resize(num_envs);
    outs_.resize(num_envs);
    for (int e = 0; e < num_envs; ++e) {
      slots_[e].agent.assign(m, -1);
      slots_[e].actions_in.assign(2 * m, 0.0f);
      EnvOut& o = outs_[e];
      o.obs.assign(m * d, 0.0f);
      o.final_obs.assign(m * d, 0.0f);
      o.reward.assign(m, 0.0f);
      o.mask.assign(m, 0);
      o.acted.assign(m, 0);
      o.term.assign(m, 0);
      o.trunc.assign(m, 0);
      o.agent_id.assign(m, -1);
      o.event.assign(m, 0);
    }
    if (render_) logs_.resize(num_envs);
    episodes_.assign(num_envs, 0);
    seeds_.assign(num_envs, 0);
    seed_shown_.assign(num_envs, 0);
    was_reset_.assign(num_envs, 0);
    state_.assign(num_envs, kIdle);
    wanted_.assign(num_envs, 0);
    const int threads = std::min(num_threads, num_envs);
    for (int t = 0; t < threads; ++t) pool_.emplace_back([this] { WorkerLoop(); });
  }

  ~VectorEnv() {
    {
      std::lock_guard<std::mutex> lk(mu_);
      stop_ = true;
    }
    task_cv_.notify_all();
    for (std::thread& t : pool_) t.join();
  }

  VectorEnv(const VectorEnv&) = delete;
  VectorEnv& operator=(const VectorEnv&) = delete;

  int num_envs() const { return static_cast<int>(envs_.size()); }
  int num_threads() const { return static_cast<int>(pool_.size()); }
  int batch_size() const { return batch_size_; }
  int max_agents() const { return max_agents_; }
  int obs_dim() const { return obs_dim_; }
  int64_t non_finite_actions() const { return non_finite_replaced_; }
  int num_ready() {
    std::lock_guard<std::mutex> lk(mu_);
    return static_cast<int>(ready_.size());
  }
  const sim::MultiAgentEnv& env(int i) const { return *envs_.at(i); }
  py::array_t<uint64_t> Seeds() {
    auto out = Array<uint64_t>({num_envs()});
    std::lock_guard<std::mutex> lk(mu_);
    std::copy(seed_shown_.begin(), seed_shown_.end(), out.mutable_data());
    return out;
  }

  // Resets the listed envs (None: all) and returns (obs, info) in that order.
  py::tuple Reset(const py::object& seed, const py::object& env_id) {
    const std::vector<int> ids = EnvIds(env_id, "reset");
    const std::vector<std::optional<uint64_t>> seeds = SeedsFor(seed, ids);
    RequireIdle(ids, "reset");
    Enqueue(ids, /*reset=*/true, seeds);
    WaitFor(ids);
    return Collect(ids, /*with_step=*/false);
  }

  // Steps the listed envs (None: all) with actions (len(env_id), max_agents, 2).
  py::tuple Step(const FloatIn& actions, const py::object& env_id) {
    const std::vector<int> ids = EnvIds(env_id, "step");
    RequireIdle(ids, "step");
    TakeActions(actions, ids);
    Enqueue(ids, /*reset=*/false, {});
    WaitFor(ids);
    return Collect(ids, /*with_step=*/true);
  }

  void AsyncReset(const py::object& seed) {
    std::vector<int> ids(num_envs());
    for (int e = 0; e < num_envs(); ++e) ids[e] = e;
    const std::vector<std::optional<uint64_t>> seeds = SeedsFor(seed, ids);
    RequireIdle(ids, "async_reset");
    Enqueue(ids, /*reset=*/true, seeds);
  }

  void Send(const FloatIn& actions, const py::object& env_id) {
    const std::vector<int> ids = EnvIds(env_id, "send");
    RequireIdle(ids, "send");
    TakeActions(actions, ids);
    Enqueue(ids, /*reset=*/false, {});
  }

  // The first batch_size envs whose reset or step finished, in the order they finished.
  py::tuple Recv() {
    std::vector<int> ids;
    for (;;) {
      {
        std::lock_guard<std::mutex> lk(mu_);
        int coming = static_cast<int>(ready_.size());
        for (State s : state_) coming += s == kBusy;
        if (coming < batch_size_)
          throw py::value_error("recv() needs batch_size = " + std::to_string(batch_size_) +
                                " envs with results coming, " + std::to_string(coming) +
                                " have: send() or async_reset() first");
        if (static_cast<int>(ready_.size()) >= batch_size_) {
          ids.assign(ready_.begin(), ready_.begin() + batch_size_);
          ready_.erase(ready_.begin(), ready_.begin() + batch_size_);
          for (int e : ids) state_[e] = kIdle;
          break;
        }
      }
      py::gil_scoped_release release;
      std::unique_lock<std::mutex> lk(mu_);
      ready_cv_.wait(lk, [&] { return static_cast<int>(ready_.size()) >= batch_size_; });
    }
    return Collect(ids, /*with_step=*/true);
  }

  py::array_t<uint8_t> Render(int env_id, int long_side_px) {
    if (!render_)
      throw py::value_error("render() needs copo.VectorEnv(..., render_mode='rgb_array')");
    CheckEnvId(env_id);
    {
      std::lock_guard<std::mutex> lk(mu_);
      if (state_[env_id] == kBusy)
        throw py::value_error("render(): env " + std::to_string(env_id) +
                              " is still stepping; recv() it first");
    }
    if (!logs_[env_id].started()) throw py::value_error("call reset() before render()");
    StatusOr<RgbImage> img = Status::Invalid("");
    {
      py::gil_scoped_release release;
      img = RenderRgb(*envs_[env_id], logs_[env_id].log(), long_side_px, seeds_[env_id]);
    }
    if (!img.ok()) Raise(img.status());
    auto out = Array<uint8_t>({img->height, img->width, 3});
    std::memcpy(out.mutable_data(), img->rgb.data(), img->rgb.size());
    return out;
  }

 private:
  enum State : uint8_t { kIdle, kBusy, kReady };
  struct Slots {
    std::vector<sim::AgentId> agent;  // per slot, -1 when free
    std::unordered_map<sim::AgentId, int> of;
    std::vector<float> actions_in;  // per slot, as sent
    std::vector<float> actions;     // compact, in agent_ids() order
    std::vector<uint8_t> freed;     // slots whose agent ended in this step
  };
  // One env's latest result, written by a worker, read by the Python thread once ready.
  struct EnvOut {
    std::vector<float> obs, final_obs, reward;
    std::vector<uint8_t> mask, acted, term, trunc;
    std::vector<int64_t> agent_id;
    std::vector<int8_t> event;
    bool env_done = false;
    int32_t episode_step = 0;
  };
  struct Task {
    int env;
    bool reset;
    std::optional<uint64_t> seed;  // reset: the env's new base seed, or its next episode
  };

  void CheckEnvId(long long e) const {
    if (e < 0 || e >= num_envs())
      throw py::value_error("env_id " + std::to_string(e) + " is out of range [0, " +
                            std::to_string(num_envs()) + ")");
  }

  std::vector<int> EnvIds(const py::object& env_id, const char* what) const {
    std::vector<int> ids;
    if (env_id.is_none()) {
      for (int e = 0; e < num_envs(); ++e) ids.push_back(e);
      return ids;
    }
    const auto arr =
        py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(env_id);
    if (!arr || arr.ndim() > 1)
      throw py::value_error(std::string(what) +
                            "(): env_id must be an int or a 1-d sequence "
                            "of env indices");
    std::vector<uint8_t> seen(num_envs(), 0);
    for (py::ssize_t i = 0; i < arr.size(); ++i) {
      const long long e = arr.data()[i];
      CheckEnvId(e);
      if (seen[e]++)
        throw py::value_error(std::string(what) + "(): env " + std::to_string(e) +
                              " is listed twice in env_id");
      ids.push_back(static_cast<int>(e));
    }
    if (ids.empty()) throw py::value_error(std::string(what) + "(): env_id is empty");
    return ids;
  }

  // None: each env's next episode; an int s: env e's base seed s + e; a sequence: one base
  // seed per listed env. Env e's k-th episode from base b has seed b + k * num_envs.
  std::vector<std::optional<uint64_t>> SeedsFor(const py::object& seed,
                                                const std::vector<int>& ids) const {
    std::vector<std::optional<uint64_t>> out(ids.size());
    if (seed.is_none()) return out;
    auto check = [](long long s) {
      if (s < 0) throw py::value_error("seed must be >= 0, got " + std::to_string(s));
      return static_cast<uint64_t>(s);
    };
    if (py::isinstance<py::int_>(seed) && !py::isinstance<py::bool_>(seed)) {
      const uint64_t s = check(seed.cast<long long>());
      for (size_t i = 0; i < ids.size(); ++i) out[i] = s + static_cast<uint64_t>(ids[i]);
      return out;
    }
    const auto arr =
        py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(seed);
    if (!arr || arr.ndim() != 1 || arr.size() != static_cast<py::ssize_t>(ids.size()))
      throw py::value_error("seed must be None, an int, or one int per env reset (" +
                            std::to_string(ids.size()) + ")");
    for (size_t i = 0; i < ids.size(); ++i) out[i] = check(arr.data()[i]);
    return out;
  }

  void RequireIdle(const std::vector<int>& ids, const char* what) {
    std::lock_guard<std::mutex> lk(mu_);
    for (int e : ids)
      if (state_[e] != kIdle)
        throw py::value_error(
            std::string(what) + "(): env " + std::to_string(e) +
            (state_[e] == kBusy ? " is still stepping" : " has a result waiting") +
            "; recv() it first");
  }

  // Checks and copies the actions of the listed (idle) envs into their slots' buffers.
  void TakeActions(const FloatIn& actions, const std::vector<int>& ids) {
    const py::ssize_t k = static_cast<py::ssize_t>(ids.size()), m = max_agents_;
    if (actions.ndim() != 3 || actions.shape(0) != k || actions.shape(1) != m ||
        actions.shape(2) != 2)
      throw py::value_error("actions must have shape (len(env_id), max_agents, 2) = (" +
                            std::to_string(k) + ", " + std::to_string(m) + ", 2), got " +
                            ShapeOf(actions));
    for (int e : ids)
      if (!was_reset_[e]) throw py::value_error("call reset() before step()");
    const float* a = actions.data();
    int64_t replaced = 0;
    for (py::ssize_t i = 0; i < k; ++i) {
      Slots& s = slots_[ids[i]];
      const float* row = a + i * m * 2;
      for (py::ssize_t slot = 0; slot < m; ++slot) {
        float x = row[2 * slot], y = row[2 * slot + 1];
        if (s.agent[slot] >= 0 && !(std::isfinite(x) && std::isfinite(y))) {
          if (!zero_non_finite_)
            throw py::value_error("the action of agent" + std::to_string(s.agent[slot]) + " (env " +
                                  std::to_string(ids[i]) + ", slot " + std::to_string(slot) +
                                  ") is not finite: (" + std::to_string(x) + ", " +
                                  std::to_string(y) + ")");
          x = y = 0.0f;
          ++replaced;
        }
        s.actions_in[2 * slot] = x;
        s.actions_in[2 * slot + 1] = y;
      }
    }
    non_finite_replaced_ += replaced;
  }

  void Enqueue(const std::vector<int>& ids, bool reset,
               const std::vector<std::optional<uint64_t>>& seeds) {
    {
      std::lock_guard<std::mutex> lk(mu_);
      for (size_t i = 0; i < ids.size(); ++i) {
        state_[ids[i]] = kBusy;
        tasks_.push_back({ids[i], reset, reset ? seeds[i] : std::nullopt});
      }
    }
    task_cv_.notify_all();
  }

  // Waits (the GIL released) until every listed env is ready, then takes their results.
  void WaitFor(const std::vector<int>& ids) {
    {
      py::gil_scoped_release release;
      std::unique_lock<std::mutex> lk(mu_);
      for (int e : ids) wanted_[e] = 1;
      ready_cv_.wait(lk, [&] {
        for (int e : ids)
          if (state_[e] != kReady) return false;
        return true;
      });
    }
    // Taken with the GIL held, so no other Python thread sends to them before Collect.
    std::lock_guard<std::mutex> lk(mu_);
    for (int e : ids) {
      wanted_[e] = 0;
      state_[e] = kIdle;
      ready_.erase(std::find(ready_.begin(), ready_.end(), e));
    }
  }

  void WorkerLoop() {
    std::unique_lock<std::mutex> lk(mu_);
    for (;;) {
      task_cv_.wait(lk, [&] { return stop_ || !tasks_.empty(); });
      if (stop_) return;
      const Task t = tasks_.front();
      tasks_.pop_front();
      lk.unlock();
      if (t.reset) {
        if (t.seed) {
          base_seed_[t.env] = *t.seed;
          episodes_[t.env] = 0;
        } else if (was_reset_[t.env]) {
          ++episodes_[t.env];
        }
        was_reset_[t.env] = 1;
        ResetEnv(t.env);
        ClearStep(t.env);
        outs_[t.env].env_done = false;
        WriteAgents(t.env);
      } else {
        StepEnv(t.env);
      }
      lk.lock();
      seed_shown_[t.env] = seeds_[t.env];
      state_[t.env] = kReady;
      ready_.push_back(t.env);
      // Wake the Python thread only when what it waits for may be there: a recv() batch, or
      // an env a synchronous call waits for.
      if (wanted_[t.env] || static_cast<int>(ready_.size()) >= batch_size_) ready_cv_.notify_all();
    }
  }

  void ResetEnv(int e) {
    seeds_[e] =
        base_seed_[e] + static_cast<uint64_t>(episodes_[e]) * static_cast<uint64_t>(num_envs());
    envs_[e]->Reset(seeds_[e]);
    if (render_) logs_[e].Begin(*envs_[e]);
    Slots& s = slots_[e];
    std::fill(s.agent.begin(), s.agent.end(), -1);
    s.of.clear();
  }

  void ClearStep(int e) {
    EnvOut& o = outs_[e];
    std::fill(o.final_obs.begin(), o.final_obs.end(), 0.0f);
    std::fill(o.reward.begin(), o.reward.end(), 0.0f);
    std::fill(o.acted.begin(), o.acted.end(), 0);
    std::fill(o.term.begin(), o.term.end(), 0);
    std::fill(o.trunc.begin(), o.trunc.end(), 0);
    std::fill(o.event.begin(), o.event.end(), int8_t{0});
  }

  void StepEnv(int e) {
    sim::MultiAgentEnv& env = *envs_[e];
    Slots& s = slots_[e];
    EnvOut& o = outs_[e];
    const size_t m = max_agents_, d = obs_dim_;
    const auto ids = env.agent_ids();
    s.actions.resize(2 * ids.size());
    for (size_t i = 0; i < ids.size(); ++i) {
      const int k = s.of.at(ids[i]);
      s.actions[2 * i] = s.actions_in[2 * k];
      s.actions[2 * i + 1] = s.actions_in[2 * k + 1];
    }
    const sim::StepBatch& b = env.Step(s.actions);
    if (render_) logs_[e].Record(env);
    ClearStep(e);
    s.freed.assign(m, 0);
    for (size_t a = 0; a < b.ids.size(); ++a) {
      const int k = s.of.at(b.ids[a]);
      o.acted[k] = 1;
      o.reward[k] = b.reward[a];
      o.term[k] = b.terminated[a] != 0;
      o.trunc[k] = b.truncated[a] != 0;
      o.event[k] = static_cast<int8_t>(b.info[a].event);
      std::copy(b.obs.begin() + a * d, b.obs.begin() + (a + 1) * d, o.final_obs.begin() + k * d);
      if (b.terminated[a] || b.truncated[a]) {
        s.of.erase(b.ids[a]);
        s.agent[k] = -1;
        s.freed[k] = 1;
      }
    }
    o.env_done = env.done();
    if (env.done()) {
      ++episodes_[e];
      ResetEnv(e);
    }
    WriteAgents(e, env.done() ? nullptr : &s.freed);
  }

  // Slots for new agents, then the observation rows of every agent that acts next.
  void WriteAgents(int e, const std::vector<uint8_t>* freed = nullptr) {
    const sim::MultiAgentEnv& env = *envs_[e];
    Slots& s = slots_[e];
    EnvOut& o = outs_[e];
    const size_t d = obs_dim_;
    o.episode_step = env.episode_step();
    std::fill(o.obs.begin(), o.obs.end(), 0.0f);
    std::fill(o.mask.begin(), o.mask.end(), 0);
    std::fill(o.agent_id.begin(), o.agent_id.end(), int64_t{-1});
    const auto ids = env.agent_ids();
    const auto src = env.observations();
    for (size_t i = 0; i < ids.size(); ++i) {
      auto it = s.of.find(ids[i]);
      int k;
      if (it != s.of.end()) {
        k = it->second;
      } else {
        k = FreeSlot(s, freed);
        s.agent[k] = ids[i];
        s.of[ids[i]] = k;
      }
      o.mask[k] = 1;
      o.agent_id[k] = ids[i];
      std::copy(src.begin() + i * d, src.begin() + (i + 1) * d, o.obs.begin() + k * d);
    }
  }

  int FreeSlot(const Slots& s, const std::vector<uint8_t>* freed) const {
    int reuse = -1;
    for (int k = 0; k < max_agents_; ++k) {
      if (s.agent[k] != -1) continue;
      if (freed && (*freed)[k]) {
        if (reuse < 0) reuse = k;
        continue;
      }
      return k;
    }
    // The env never has more agents to act than num_agents, so a slot is always left.
    return reuse;
  }

  // The listed envs' results as arrays, in that order (GIL held; the envs are idle).
  py::tuple Collect(const std::vector<int>& ids, bool with_step) const {
    const py::ssize_t k = static_cast<py::ssize_t>(ids.size()), m = max_agents_, d = obs_dim_;
    auto obs = Array<float>({k, m, d});
    auto mask = Array<bool>({k, m});
    auto agent_id = Array<int64_t>({k, m});
    auto env_done = Array<bool>({k});
    auto episode_step = Array<int32_t>({k});
    auto env_id = Array<int32_t>({k});
    auto rows = [&](auto& arr, size_t i, const auto& src) {
      using T = typename std::remove_reference_t<decltype(arr)>::value_type;
      static_assert(sizeof(T) == sizeof(src[0]));
      std::memcpy(arr.mutable_data() + i * src.size(), src.data(), src.size() * sizeof(T));
    };
    for (size_t i = 0; i < ids.size(); ++i) {
      const EnvOut& o = outs_[ids[i]];
      rows(obs, i, o.obs);
      rows(mask, i, o.mask);
      rows(agent_id, i, o.agent_id);
      env_done.mutable_data()[i] = o.env_done;
      episode_step.mutable_data()[i] = o.episode_step;
      env_id.mutable_data()[i] = ids[i];
    }
    py::dict info;
    info["mask"] = mask;
    info["agent_id"] = agent_id;
    info["env_done"] = env_done;
    info["episode_step"] = episode_step;
    info["env_id"] = env_id;
    if (!with_step) return py::make_tuple(obs, info);
    auto final_obs = Array<float>({k, m, d});
    auto reward = Array<float>({k, m});
    auto acted = Array<bool>({k, m});
    auto term = Array<bool>({k, m});
    auto trunc = Array<bool>({k, m});
    auto event = Array<int8_t>({k, m});
    for (size_t i = 0; i < ids.size(); ++i) {
      const EnvOut& o = outs_[ids[i]];
      rows(final_obs, i, o.final_obs);
      rows(reward, i, o.reward);
      rows(acted, i, o.acted);
      rows(term, i, o.term);
      rows(trunc, i, o.trunc);
      rows(event, i, o.event);
    }
    info["acted"] = acted;
    info["final_obs"] = final_obs;
    info["event"] = event;
    return py::make_tuple(obs, reward, term, trunc, info);
  }

  std::vector<std::unique_ptr<sim::MultiAgentEnv>> envs_;
  std::vector<Slots> slots_;
  std::vector<EnvOut> outs_;
  std::vector<LiveLog> logs_;
  std::vector<uint64_t> base_seed_, seeds_;
  std::vector<int64_t> episodes_;
  std::vector<uint8_t> was_reset_;
  int batch_size_ = 1, max_agents_ = 0, obs_dim_ = 0;
  bool zero_non_finite_ = false, render_ = false;
  int64_t non_finite_replaced_ = 0;

  std::mutex mu_;  // guards state_, tasks_, ready_, stop_
  std::condition_variable task_cv_, ready_cv_;
  std::vector<State> state_;
  std::vector<uint8_t> wanted_;       // envs a synchronous call waits for
  std::vector<uint64_t> seed_shown_;  // seeds_ as of each env's last finished task
  std::deque<Task> tasks_;
  std::deque<int> ready_;
  bool stop_ = false;
  std::vector<std::thread> pool_;
};

// ---- Policy: the rollout worker's LearnedPolicy (one loader, one LCF rule) on rows ----

class Policy {
 public:
  Policy(std::unique_ptr<worker::LearnedPolicy> p, std::string source)
      : policy_(std::move(p)), source_(std::move(source)) {}

  // lcf_mean: for a CoPO .npz, the LCF rows get when none is given (nullopt: the rule of
  // LearnedPolicy::FromNpz).
  static std::unique_ptr<Policy> Load(const std::string& path, int obs_dim, uint64_t seed,
                                      std::optional<double> lcf_mean) {
    const bool npz = path.size() > 4 && path.compare(path.size() - 4, 4, ".npz") == 0;
    StatusOr<std::unique_ptr<worker::LearnedPolicy>> p = Status::Invalid("");
    if (npz) {
      auto file = learner::ReadPolicyNpz(path);
      if (!file.ok()) Raise(file.status());
      if (obs_dim <= 0) obs_dim = InferObsDim(file->policy.in_dim(), path);
      if (lcf_mean && file->policy.in_dim() == obs_dim)
        throw py::value_error(path +
                              ": lcf_mean applies to CoPO populations only (this "
                              "policy takes no LCF input)");
      p = worker::LearnedPolicy::FromNpz(path, obs_dim, lcf_mean, std::nullopt);
    } else {
      if (lcf_mean) throw py::value_error("lcf_mean applies to a CoPO .npz only");
      auto ckpt = learner::ReadCheckpoint(path);
      if (!ckpt.ok()) Raise(ckpt.status());
      p = worker::LearnedPolicy::FromCheckpoint(ckpt.value());
    }
    if (!p.ok()) Raise(p.status());
    p.value()->Reset(seed);
    return std::make_unique<Policy>(std::move(p.value()), path);
  }

  // The env observation size a .npz policy's input stands for: obs_dim, or obs_dim + 1
  // (the LCF) for a CoPO population; the scenarios' sizes decide which.
  static int InferObsDim(int in_dim, const std::string& path) {
    std::vector<int> dims;
    std::string sizes;
    for (const std::string& name : sim::ScenarioNames()) {
      proto::EnvConfig c;
      c.set_scenario(name);
      auto env = sim::MultiAgentEnv::Create(c);
      if (!env.ok()) continue;
      dims.push_back(env.value()->obs_dim());
      sizes += (sizes.empty() ? "" : ", ") + name + " " + std::to_string(dims.back());
    }
    if (std::count(dims.begin(), dims.end(), in_dim)) return in_dim;
    if (std::count(dims.begin(), dims.end(), in_dim - 1)) return in_dim - 1;
    throw py::value_error(path + ": the policy takes " + std::to_string(in_dim) +
                          " inputs, which is no scenario's observation size (" + sizes +
                          ") nor one more (CoPO's LCF)");
  }

  py::array_t<float> Act(const FloatIn& obs, std::optional<FloatIn> lcf, bool stochastic,
                         bool clip) {
    const int d = obs_dim();
    if (obs.ndim() != 2 || obs.shape(1) != d)
      throw py::value_error("observations must have shape (n, " + std::to_string(d) + "), got " +
                            ShapeOf(obs));
    const py::ssize_t n = obs.shape(0);
    for (py::ssize_t i = 0; i < n * d; ++i)
      if (!std::isfinite(obs.data()[i]))
        throw py::value_error("observation row " + std::to_string(i / d) +
                              " holds a non-finite number");
    std::vector<float> phi(n, static_cast<float>(policy_->lcf_mean()));
    if (lcf) {
      if (!policy_->takes_lcf())
        throw py::value_error("this " + policy_->algorithm().traits().name +
                              " policy takes no LCF input; call it without lcf");
      if (lcf->ndim() != 1 || lcf->shape(0) != n)
        throw py::value_error("lcf must have shape (" + std::to_string(n) + ",), got " +
                              ShapeOf(*lcf));
      for (py::ssize_t i = 0; i < n; ++i) {
        const float v = lcf->data()[i];
        if (!(v >= -1 && v <= 1))
          throw py::value_error("lcf values must be in [-1, 1] (phi units, 1 = 90 deg)");
        phi[i] = v;
      }
    }
    auto out = Array<float>({n, 2});
    if (n == 0) return out;
    {
      py::gil_scoped_release release;
      // One BLAS thread, as `copo eval` acts, so the same rows give the same actions on any
      // machine; the process's own setting (numpy's too) comes back after.
      const nn::ScopedBlasThreads one_thread(1);
      policy_->ActRows({obs.data(), static_cast<size_t>(n * d)}, phi, static_cast<int>(n),
                       stochastic, clip, {out.mutable_data(), static_cast<size_t>(2 * n)});
    }
    return out;
  }

  py::array_t<float> DrawLcf(int n) {
    if (n < 0) throw py::value_error("n must be >= 0");
    auto out = Array<float>({n});
    for (int i = 0; i < n; ++i) out.mutable_data()[i] = static_cast<float>(policy_->DrawLcf());
    return out;
  }

  const worker::LearnedPolicy& policy() const { return *policy_; }
  int obs_dim() const { return policy_->algorithm().obs_dim(); }
  const std::string& source() const { return source_; }
  void Seed(uint64_t seed) { policy_->Reset(seed); }

 private:
  std::unique_ptr<worker::LearnedPolicy> policy_;
  std::string source_;
};

int ObsDimOf(const std::string& scenario, const py::dict& settings) {
  return CreateEnv(MakeConfig(scenario, settings))->obs_dim();
}

}  // namespace
}  // namespace copo::python

PYBIND11_MODULE(_copo, m) {
  using namespace copo::python;
  m.doc() = "C++ core of the copo package (use the copo package, not this module)";
  m.attr("__version__") = COPO_VERSION;
  m.def("scenario_names", &copo::sim::ScenarioNames);
  m.def("setting_names", &SettingNames);
  m.def("event_names", &EventNames);
  m.def("obs_dim_of", &ObsDimOf, py::arg("scenario"), py::arg("settings") = py::dict());

  py::class_<Env>(m, "Env")
      .def(py::init<const std::string&, const py::dict&, bool>(), py::arg("scenario"),
           py::arg("settings") = py::dict(), py::arg("zero_non_finite") = false)
      .def("reset", &Env::Reset, py::arg("seed"))
      .def("step", &Env::Step, py::arg("actions"))
      .def("agent_ids", &Env::AgentIds)
      .def("observations", &Env::Observations)
      .def("render", &Env::Render, py::arg("long_side_px") = 800)
      .def_property_readonly("obs_dim", [](const Env& e) { return e.env().obs_dim(); })
      .def_property_readonly("num_agents", [](const Env& e) { return e.env().num_agents(); })
      .def_property_readonly("done", [](const Env& e) { return e.env().done(); })
      .def_property_readonly("episode_step", [](const Env& e) { return e.env().episode_step(); })
      .def_property_readonly("agents_spawned",
                             [](const Env& e) { return e.env().agents_spawned(); })
      .def_property_readonly("lidar_offset", [](const Env& e) { return e.env().lidar_offset(); })
      .def_property_readonly("non_finite_actions", &Env::non_finite_actions)
      .def_property_readonly("settings", [](const Env& e) { return ConfigDict(e.env().config()); });

  py::class_<VectorEnv>(m, "VectorEnv")
      .def(py::init<const std::string&, int, int, int, bool, bool, const py::dict&>(),
           py::arg("scenario"), py::arg("num_envs"), py::arg("num_threads"), py::arg("batch_size"),
           py::arg("zero_non_finite"), py::arg("render"), py::arg("settings"))
      .def("reset", &VectorEnv::Reset, py::arg("seed"), py::arg("env_id"))
      .def("step", &VectorEnv::Step, py::arg("actions"), py::arg("env_id"))
      .def("async_reset", &VectorEnv::AsyncReset, py::arg("seed"))
      .def("send", &VectorEnv::Send, py::arg("actions"), py::arg("env_id"))
      .def("recv", &VectorEnv::Recv)
      .def("render", &VectorEnv::Render, py::arg("env_id"), py::arg("long_side_px"))
      .def_property_readonly("seeds", &VectorEnv::Seeds)
      .def_property_readonly("num_envs", &VectorEnv::num_envs)
      .def_property_readonly("num_threads", &VectorEnv::num_threads)
      .def_property_readonly("batch_size", &VectorEnv::batch_size)
      .def_property_readonly("max_agents", &VectorEnv::max_agents)
      .def_property_readonly("obs_dim", &VectorEnv::obs_dim)
      .def_property_readonly("non_finite_actions", &VectorEnv::non_finite_actions)
      .def_property_readonly("num_ready", &VectorEnv::num_ready)
      .def_property_readonly("settings",
                             [](const VectorEnv& v) { return ConfigDict(v.env(0).config()); });

  py::class_<Policy>(m, "Policy")
      .def_static("load", &Policy::Load, py::arg("path"), py::arg("obs_dim") = 0,
                  py::arg("seed") = 0, py::arg("lcf_mean") = py::none())
      .def("act", &Policy::Act, py::arg("obs"), py::arg("lcf") = py::none(),
           py::arg("stochastic") = false, py::arg("clip") = true)
      .def("draw_lcf", &Policy::DrawLcf, py::arg("n"))
      .def("seed", &Policy::Seed, py::arg("seed"))
      .def_property_readonly("algorithm",
                             [](const Policy& p) { return p.policy().algorithm().traits().name; })
      .def_property_readonly("obs_dim", &Policy::obs_dim)
      .def_property_readonly("scenario",
                             [](const Policy& p) -> py::object {
                               if (p.policy().scenario().empty()) return py::none();
                               return py::str(p.policy().scenario());
                             })
      .def_property_readonly("takes_lcf", [](const Policy& p) { return p.policy().takes_lcf(); })
      .def_property_readonly("lcf_mean", [](const Policy& p) { return p.policy().lcf_mean(); })
      .def_property_readonly("source", &Policy::source);
}
