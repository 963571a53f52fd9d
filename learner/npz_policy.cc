#include "learner/npz_policy.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "common/nn/npz.h"
#include "learner/lcf.h"

namespace copo::learner {
namespace {

constexpr int kHeadSize = 4;  // 2 means, 2 log-stds

std::string Names(const nn::NpzArchive& a) {
  std::string s;
  for (const auto& [name, arr] : a) s += (s.empty() ? "" : ", ") + name;
  return s.empty() ? "(none)" : s;
}

std::string ShapeText(const nn::NpyArray& a) {
  std::string s = "(";
  for (size_t i = 0; i < a.shape.size(); ++i) s += (i ? ", " : "") + std::to_string(a.shape[i]);
  return s + ")";
}

// One dense layer as found in a file: weight in our (out x in, column-major) order.
struct Dense {
  int in = 0, out = 0;
  std::vector<float> w, b;
};

// weight_in_by_out: TensorFlow kernels are (in x out) in C order, which is exactly our
// column-major (out x in); torch weights are (out x in) in C order and need a transpose.
Status TakeDense(const nn::NpzArchive& a, const std::string& w_name, const std::string& b_name,
                 bool weight_in_by_out, const std::string& path, Dense* d) {
  const nn::NpyArray& w = a.at(w_name);
  auto it = a.find(b_name);
  if (it == a.end()) return Status::Invalid(path + ": " + w_name + " has no bias " + b_name);
  const nn::NpyArray& b = it->second;
  if (w.shape.size() != 2 || b.shape.size() != 1)
    return Status::Invalid(path + ": " + w_name + " " + ShapeText(w) + " / " + b_name + " " +
                           ShapeText(b) + " are not a matrix and a vector");
  d->in = static_cast<int>(weight_in_by_out ? w.shape[0] : w.shape[1]);
  d->out = static_cast<int>(weight_in_by_out ? w.shape[1] : w.shape[0]);
  if (b.shape[0] != d->out)
    return Status::Invalid(path + ": " + b_name + " has " + std::to_string(b.shape[0]) +
                           " entries, " + w_name + " has " + std::to_string(d->out) + " outputs");
  d->b = b.data;
  if (weight_in_by_out) {
    d->w = w.data;
  } else {
    d->w.resize(w.data.size());
    for (int o = 0; o < d->out; ++o)
      for (int i = 0; i < d->in; ++i) d->w[i * d->out + o] = w.data[o * d->in + i];
  }
  return Status::Ok();
}

// The layers of a TensorFlow file: default/fc_1<suffix>, fc_2<suffix>, ..., fc_out<suffix>.
Status TensorFlowLayers(const nn::NpzArchive& a, const std::string& path, std::vector<Dense>* out) {
  for (const std::string suffix : {"", "_1"}) {
    auto name = [&](const std::string& layer, const char* what) {
      return "default/" + layer + suffix + "/" + what;
    };
    if (!a.count(name("fc_1", "kernel")) || !a.count(name("fc_out", "kernel"))) continue;
    for (int k = 1; a.count(name("fc_" + std::to_string(k), "kernel")); ++k) {
      Dense d;
      const std::string layer = "fc_" + std::to_string(k);
      if (Status s = TakeDense(a, name(layer, "kernel"), name(layer, "bias"), true, path, &d);
          !s.ok())
        return s;
      out->push_back(std::move(d));
    }
    Dense d;
    if (Status s = TakeDense(a, name("fc_out", "kernel"), name("fc_out", "bias"), true, path, &d);
        !s.ok())
      return s;
    out->push_back(std::move(d));
    return Status::Ok();
  }
  return Status::NotFound("");
}

// The layers of a torch (RLlib FullyConnectedNetwork) file.
Status TorchLayers(const nn::NpzArchive& a, const std::string& path, std::vector<Dense>* out) {
  auto hidden = [](int k, const char* what) {
    return "_hidden_layers." + std::to_string(k) + "._model.0." + what;
  };
  if (!a.count(hidden(0, "weight")) || !a.count("_logits._model.0.weight"))
    return Status::NotFound("");
  for (int k = 0; a.count(hidden(k, "weight")); ++k) {
    Dense d;
    if (Status s = TakeDense(a, hidden(k, "weight"), hidden(k, "bias"), false, path, &d); !s.ok())
      return s;
    out->push_back(std::move(d));
  }
  Dense d;
  if (Status s = TakeDense(a, "_logits._model.0.weight", "_logits._model.0.bias", false, path, &d);
      !s.ok())
    return s;
  out->push_back(std::move(d));
  return Status::Ok();
}

std::optional<double> Scalar(const nn::NpzArchive& a, const std::string& name) {
  auto it = a.find(name);
  if (it == a.end() || it->second.data.size() != 1) return std::nullopt;
  return it->second.data[0];
}

}  // namespace

const char* NpzLayoutName(NpzLayout layout) {
  return layout == NpzLayout::kTensorFlow ? "tensorflow" : "torch";
}

StatusOr<NpzPolicy> ReadPolicyNpz(const std::string& path) {
  auto archive = nn::ReadNpz(path);
  if (!archive.ok()) return archive.status();
  const nn::NpzArchive& a = archive.value();
  NpzPolicy p;
  std::vector<Dense> layers;
  Status s = TensorFlowLayers(a, path, &layers);
  if (s.ok()) {
    p.layout = NpzLayout::kTensorFlow;
  } else if (s.message().empty()) {
    layers.clear();
    s = TorchLayers(a, path, &layers);
    p.layout = NpzLayout::kTorch;
    if (!s.ok() && s.message().empty())
      return Status::Invalid(path +
                             ": not a policy in the TensorFlow (default/fc_1/kernel, ...) "
                             "or torch (_hidden_layers.0._model.0.weight, ...) layout; arrays "
                             "found: " +
                             Names(a));
  }
  if (!s.ok()) return s;
  std::vector<int> sizes = {layers.front().in};
  for (size_t l = 0; l < layers.size(); ++l) {
    if (layers[l].in != sizes.back())
      return Status::Invalid(path + ": layer " + std::to_string(l + 1) + " takes " +
                             std::to_string(layers[l].in) + " inputs, the layer before gives " +
                             std::to_string(sizes.back()));
    sizes.push_back(layers[l].out);
  }
  if (sizes.back() != kHeadSize)
    return Status::Invalid(path + ": the output layer has " + std::to_string(sizes.back()) +
                           " units, a (steer, throttle) Gaussian policy has 4");
  p.policy = nn::Mlp(sizes);
  std::span<float> flat = p.policy.params();
  for (size_t l = 0; l < layers.size(); ++l) {
    auto W = p.policy.W(flat, static_cast<int>(l));
    auto b = p.policy.b(flat, static_cast<int>(l));
    std::memcpy(W.data(), layers[l].w.data(), layers[l].w.size() * sizeof(float));
    std::memcpy(b.data(), layers[l].b.data(), layers[l].b.size() * sizeof(float));
  }
  for (float v : p.policy.params())
    if (!std::isfinite(v)) return Status::Invalid(path + ": the policy has a non-finite weight");
  p.lcf_mean = Scalar(a, "copo/lcf_mean");
  p.lcf_std = Scalar(a, "copo/lcf_std");
  auto flag = [&](const char* name) -> std::optional<bool> {
    if (const auto v = Scalar(a, name)) return *v != 0;
    return std::nullopt;
  };
  p.pgdrive_2021_state_encoding = flag("copo/pgdrive_2021_state_encoding");
  p.pgdrive_2021_vehicle = flag("copo/pgdrive_2021_vehicle");
  p.toll_flag_shared_counter = flag("copo/toll_flag_shared_counter");
  p.pgdrive_2021_rules = flag("copo/pgdrive_2021_rules");
  p.pgdrive_2021_line_cut = flag("copo/pgdrive_2021_line_cut");
  p.lidar_cast_every_beam = flag("copo/lidar_cast_every_beam");
  p.parking_space_reserve_on_spawn = flag("copo/parking_space_reserve_on_spawn");
  return p;
}

proto::EnvConfig WorldSettings(bool pgdrive_2021) {
  proto::EnvConfig w;
  w.set_pgdrive_2021_state_encoding(pgdrive_2021);
  w.set_pgdrive_2021_vehicle(pgdrive_2021);
  w.set_toll_flag_shared_counter(!pgdrive_2021);
  w.set_pgdrive_2021_rules(pgdrive_2021);
  return w;
}

proto::EnvConfig WorldSettingsOf(const proto::EnvConfig& env) {
  proto::EnvConfig w;
  w.set_pgdrive_2021_state_encoding(env.pgdrive_2021_state_encoding());
  w.set_pgdrive_2021_vehicle(env.pgdrive_2021_vehicle());
  w.set_toll_flag_shared_counter(env.toll_flag_shared_counter());
  w.set_pgdrive_2021_rules(env.pgdrive_2021_rules());
  w.set_pgdrive_2021_line_cut(env.pgdrive_2021_line_cut());
  w.set_lidar_cast_every_beam(env.lidar_cast_every_beam());
  // A trial stored before this setting reads as copo's rule, which pgdrive's rules overrode.
  w.set_parking_space_reserve_on_spawn(env.parking_space_reserve_on_spawn() &&
                                       !env.pgdrive_2021_rules());
  return w;
}

proto::EnvConfig TrainedWorld(const NpzPolicy& npz) {
  // The first marker copo wrote; without it the file is the authors'. A marker an older
  // export lacks keeps MetaDrive 0.2.5's value.
  const bool authors = !npz.pgdrive_2021_state_encoding.has_value();
  proto::EnvConfig w = WorldSettings(authors);
  if (npz.pgdrive_2021_state_encoding)
    w.set_pgdrive_2021_state_encoding(*npz.pgdrive_2021_state_encoding);
  if (npz.pgdrive_2021_vehicle) w.set_pgdrive_2021_vehicle(*npz.pgdrive_2021_vehicle);
  if (npz.toll_flag_shared_counter) w.set_toll_flag_shared_counter(*npz.toll_flag_shared_counter);
  if (npz.pgdrive_2021_rules) w.set_pgdrive_2021_rules(*npz.pgdrive_2021_rules);
  if (npz.pgdrive_2021_line_cut) w.set_pgdrive_2021_line_cut(*npz.pgdrive_2021_line_cut);
  // copo's exports before these markers trained with every beam cast and its own spaces
  // (pgdrive's under pgdrive_2021_rules); the authors' world had the mask and pgdrive's spaces.
  w.set_lidar_cast_every_beam(npz.lidar_cast_every_beam.value_or(!authors));
  w.set_parking_space_reserve_on_spawn(
      npz.parking_space_reserve_on_spawn.value_or(!authors && !w.pgdrive_2021_rules()));
  return w;
}

std::pair<double, double> ExportedLcf(const Algorithm& algorithm) {
  switch (algorithm.traits().lcf) {
    case LcfMode::kFixed:
      return {kFixedLcfMu, kFixedLcfSigma};
    case LcfMode::kUniform:
      return {0.5, 1.0 / std::sqrt(12.0)};
    case LcfMode::kLearned:
    case LcfMode::kNone:
      break;
  }
  return {algorithm.lcf().mu(), algorithm.lcf().sigma()};
}

Status WritePolicyNpz(const Algorithm& algorithm, const std::string& path,
                      const proto::EnvConfig& trained_env) {
  const nn::Mlp& mlp = algorithm.policy();
  const bool copo = algorithm.traits().lcf_in_obs;
  const std::string suffix = copo ? "_1" : "";
  nn::NpzArchive a;
  std::span<const float> flat = mlp.params();
  for (int l = 0; l < mlp.num_layers(); ++l) {
    const std::string layer = l + 1 == mlp.num_layers() ? "fc_out" : "fc_" + std::to_string(l + 1);
    const auto W = mlp.W(flat, l);
    const auto b = mlp.b(flat, l);
    nn::NpyArray kernel, bias;
    // Our column-major (out x in) is the C-order (in x out) kernel TensorFlow stores.
    kernel.shape = {W.cols(), W.rows()};
    kernel.data.assign(W.data(), W.data() + W.size());
    bias.shape = {b.size()};
    bias.data.assign(b.data(), b.data() + b.size());
    a["default/" + layer + suffix + "/kernel"] = std::move(kernel);
    a["default/" + layer + suffix + "/bias"] = std::move(bias);
  }
  if (copo) {
    const auto [mean, std_dev] = ExportedLcf(algorithm);
    a["copo/lcf_mean"] = {{}, {static_cast<float>(mean)}};
    a["copo/lcf_std"] = {{}, {static_cast<float>(std_dev)}};
  }
  auto flag = [](bool b) { return nn::NpyArray{{}, {b ? 1.0f : 0.0f}}; };
  a["copo/pgdrive_2021_state_encoding"] = flag(trained_env.pgdrive_2021_state_encoding());
  a["copo/pgdrive_2021_vehicle"] = flag(trained_env.pgdrive_2021_vehicle());
  a["copo/toll_flag_shared_counter"] = flag(trained_env.toll_flag_shared_counter());
  a["copo/pgdrive_2021_rules"] = flag(trained_env.pgdrive_2021_rules());
  a["copo/pgdrive_2021_line_cut"] = flag(trained_env.pgdrive_2021_line_cut());
  a["copo/lidar_cast_every_beam"] = flag(trained_env.lidar_cast_every_beam());
  a["copo/parking_space_reserve_on_spawn"] = flag(trained_env.parking_space_reserve_on_spawn());
  return nn::WriteNpz(path, a);
}

StatusOr<std::unique_ptr<Algorithm>> AlgorithmFromNpz(const NpzPolicy& npz, int obs_dim,
                                                      const std::string& path) {
  const int in = npz.policy.in_dim();
  if (in != obs_dim && in != obs_dim + 1)
    return Status::Invalid(path + ": the policy takes " + std::to_string(in) +
                           " inputs; this scenario's observation needs " + std::to_string(obs_dim) +
                           " (or " + std::to_string(obs_dim + 1) + " with CoPO's LCF)");
  const std::vector<int>& sizes = npz.policy.sizes();
  for (size_t l = 2; l + 1 < sizes.size(); ++l)
    if (sizes[l] != sizes[1])
      return Status::Invalid(path + ": hidden layers of different widths are not supported");
  proto::AlgorithmConfig config;
  config.set_name(in == obs_dim ? "ipo" : "copo");
  config.set_hidden_units(sizes[1]);
  config.set_hidden_layers(static_cast<int>(sizes.size()) - 2);
  auto algo = Algorithm::Create(config, obs_dim);
  if (!algo.ok()) return algo.status();
  std::span<float> dst = algo.value()->policy().params();
  std::span<const float> src = npz.policy.params();
  std::copy(src.begin(), src.end(), dst.begin());
  if (in == obs_dim + 1) {
    const double mean = npz.lcf_mean.value_or(0.0), std = npz.lcf_std.value_or(0.1);
    if (!(std::fabs(mean) < 1) || !(std > 0))
      return Status::Invalid(path + ": LCF mean must be in (-1, 1) and std positive");
    algo.value()->set_lcf(LcfDistribution::FromMuSigma(mean, std));
  }
  return std::move(algo.value());
}

}  // namespace copo::learner
