#include "coordinator/transplant.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <vector>

#include "coordinator/commands.h"
#include "learner/npz_policy.h"
#include "learner/server.h"

namespace copo::coordinator {
namespace {

namespace fs = std::filesystem;

// What the CoPO authors published about their best populations (CoPO repository, commit
// 86975e9), which learned in pgdrive of mid 2021 (docs/simulator.md): success rates. (The LCF
// each CoPO population is tested with is the authors' too: learner/published_lcf.h, which
// LearnedPolicy::FromNpz applies.) `benchmark` is the repository's
// MetaDrive-0.2.5 benchmark table (mean over 8 seeds of each seed's best training success,
// %, other trials in the later world); `paper` the paper's Table 1 for the algorithm and
// scenario (tests of 8 seeds' populations, %, in the world of 2021); `checkpoint` the
// authors' own figure for the kept checkpoint where they give one.
struct Published {
  const char* file;
  double benchmark;
  double paper;
  const char* checkpoint;
};
const Published kPublished[] = {
    {"ippo_inter.npz", 71.91, 60.47, "27 - 65 (20-episode evaluations)"},
    {"copo_inter.npz", 79.47, 78.97, "65 - 85 (20-episode evaluations)"},
    {"ippo_round.npz", 66.43, 70.81, ""},
    {"copo_round.npz", 72.82, 73.67, "85.8"},
    {"ippo_bottle.npz", 24.04, 72.43, ""},
    {"copo_bottle.npz", 47.39, 79.68, "86.7"},
    {"ippo_tollgate.npz", 4.41, 82.90, ""},
    {"copo_tollgate.npz", 27.19, 86.13, ""},
    {"ippo_parking.npz", 16.98, 61.05, ""},
    {"copo_parking.npz", 19.51, 65.04, ""},
};

const Published* FindPublished(const std::string& name) {
  for (const Published& p : kPublished)
    if (name == p.file) return &p;
  return nullptr;
}

}  // namespace

std::string ScenarioOfPolicyFile(const std::string& file_name) {
  struct Key {
    const char* part;
    const char* scenario;
  };
  static const Key keys[] = {{"inter", "intersection"},
                             {"round", "roundabout"},
                             {"parking", "parkinglot"},
                             {"bottle", "bottleneck"},
                             {"tollgate", "tollgate"}};
  for (const Key& k : keys)
    if (file_name.find(k.part) != std::string::npos) return k.scenario;
  return "";
}

Status RunExport(const std::string& checkpoint, const std::string& npz) {
  auto ckpt = learner::ReadCheckpoint(checkpoint);
  if (!ckpt.ok()) return ckpt.status();
  auto algo = learner::Algorithm::Create(ckpt->algorithm(), ckpt->obs_dim(), ckpt->extra_dim());
  if (!algo.ok()) return algo.status();
  if (Status s = algo.value()->Load(ckpt.value()); !s.ok()) return s;
  if (Status s = learner::WritePolicyNpz(*algo.value(), npz, TrialEnvConfig(checkpoint)); !s.ok())
    return s;
  const auto& a = *algo.value();
  std::printf("wrote %s: %s policy of scenario '%s', input %d%s\n", npz.c_str(),
              ckpt->algorithm().name().c_str(), ckpt->scenario().c_str(), a.policy_input_dim(),
              a.traits().lcf_in_obs ? (", LCF mean " + std::to_string(a.lcf().mu()) + " std " +
                                       std::to_string(a.lcf().sigma()))
                                          .c_str()
                                    : "");
  return Status::Ok();
}

Status RunTransplant(const TransplantOptions& opt) {
  if (opt.episodes < 1) return Status::Invalid("--episodes must be at least 1");
  std::error_code ec;
  if (!fs::is_directory(opt.dir, ec)) return Status::NotFound(opt.dir + " is not a folder");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(opt.dir, ec))
    if (e.path().extension() == ".npz") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  if (files.empty()) return Status::NotFound("no .npz files in " + opt.dir);

  std::string table =
      "| population | scenario | episodes | agents / episode | success (%) | crash (%) | out of "
      "road (%) | timeout (%) | MetaDrive 0.2.5: benchmark mean (%) | paper Table 1 (%) | "
      "authors: this checkpoint (%) |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const fs::path& f : files) {
    const std::string name = f.filename().string();
    const std::string scenario = ScenarioOfPolicyFile(name);
    if (scenario.empty())
      return Status::Invalid(f.string() +
                             ": the file name names no scenario (inter, round, "
                             "parking, bottle, tollgate)");
    const Published* pub = FindPublished(name);
    EvalOptions eval;
    eval.scenario = scenario;
    eval.policy_npz = f.string();
    eval.episodes = opt.episodes;
    eval.seed = opt.seed;
    eval.obs_encoding = opt.obs_encoding;
    eval.vehicle = opt.vehicle;
    eval.rules = opt.rules;
    eval.line_cut = opt.line_cut;
    eval.world = opt.world;
    eval.env_set = opt.env_set;
    auto r = Evaluate(eval);
    if (!r.ok()) return r.status();
    int agents = 0, succ = 0, crash = 0, oor = 0, timeout = 0;
    for (const auto& s : r->scores) {
      agents += s.counts.agents;
      succ += s.counts.successes;
      crash += s.counts.crash_vehicle + s.counts.crash_object;
      oor += s.counts.out_of_road;
      timeout += s.counts.horizon;
    }
    auto pct = [&](int k) { return agents ? 100.0 * k / agents : 0.0; };
    char row[512];
    std::snprintf(row, sizeof(row),
                  "| %s | %s | %d | %.1f | %.1f ± %.1f | %.1f | %.1f | %.1f | %s | %s | %s |\n",
                  name.c_str(), scenario.c_str(), opt.episodes,
                  static_cast<double>(agents) / opt.episodes, 100 * r->summary.success_rate.mean,
                  100 * r->summary.success_rate.std, pct(crash), pct(oor), pct(timeout),
                  pub ? (std::to_string(pub->benchmark).substr(0, 5)).c_str() : "-",
                  pub ? (std::to_string(pub->paper).substr(0, 5)).c_str() : "-",
                  pub && *pub->checkpoint ? pub->checkpoint : "-");
    std::printf("%s", row);
    std::fflush(stdout);
    table += row;
  }
  if (!opt.out.empty()) {
    std::ofstream out(opt.out);
    out << table;
    if (!out) return Status::IoError("cannot write " + opt.out);
    std::printf("wrote %s\n", opt.out.c_str());
  }
  return Status::Ok();
}

}  // namespace copo::coordinator
