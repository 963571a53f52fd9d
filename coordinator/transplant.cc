#include "coordinator/transplant.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <vector>

#include "coordinator/commands.h"
#include "evaluation/published_success.h"
#include "learner/npz_policy.h"
#include "learner/server.h"

namespace copo::coordinator {
namespace {

namespace fs = std::filesystem;

// What the CoPO authors published about their best population in file `npz`: the
// benchmark's and the paper's success for its algorithm and scenario, and their own figure
// for the file (evaluation/published_success.h); nullptr for a file of no row.
const evaluation::PublishedSuccess* FindPublished(
    const std::vector<evaluation::PublishedSuccess>& rows, const std::string& npz) {
  for (const evaluation::PublishedSuccess& p : rows)
    if (p.npz == npz) return &p;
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
  const auto [lcf_mean, lcf_std] = learner::ExportedLcf(a);
  std::printf(
      "wrote %s: %s policy of scenario '%s', input %d%s\n", npz.c_str(),
      ckpt->algorithm().name().c_str(), ckpt->scenario().c_str(), a.policy_input_dim(),
      a.traits().lcf_in_obs
          ? (", LCF mean " + std::to_string(lcf_mean) + " std " + std::to_string(lcf_std)).c_str()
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
  const auto& published = evaluation::PublishedSuccessRows();
  if (!published.ok()) return published.status();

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
    const evaluation::PublishedSuccess* pub = FindPublished(published.value(), name);
    EvalOptions eval;
    eval.scenario = scenario;
    eval.policy_npz = f.string();
    eval.episodes = opt.episodes;
    eval.seed = opt.seed;
    eval.obs_encoding = opt.obs_encoding;
    eval.vehicle = opt.vehicle;
    eval.rules = opt.rules;
    eval.line_cut = opt.line_cut;
    eval.lidar_mask = opt.lidar_mask;
    eval.parking_spaces = opt.parking_spaces;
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
    // A published figure as written, "-" where there is none.
    auto cell = [pub](std::string evaluation::PublishedSuccess::*figure) {
      return pub && !(pub->*figure).empty() ? pub->*figure : std::string("-");
    };
    char row[512];
    std::snprintf(row, sizeof(row),
                  "| %s | %s | %d | %.1f | %.1f ± %.1f | %.1f | %.1f | %.1f | %s | %s | %s |\n",
                  name.c_str(), scenario.c_str(), opt.episodes,
                  static_cast<double>(agents) / opt.episodes, 100 * r->summary.success_rate.mean,
                  100 * r->summary.success_rate.std, pct(crash), pct(oor), pct(timeout),
                  cell(&evaluation::PublishedSuccess::benchmark_mean).c_str(),
                  cell(&evaluation::PublishedSuccess::paper_mean).c_str(),
                  cell(&evaluation::PublishedSuccess::authors_checkpoint).c_str());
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
