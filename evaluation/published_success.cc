#include "evaluation/published_success.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "common/strings.h"
#include "sim/scenario.h"

namespace copo::evaluation {

// data/published_success.csv, written into a .cc by evaluation/embed_text.cmake.
extern const char kPublishedSuccessCsv[];

namespace {

std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::stringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.push_back("");
  return fields;
}

bool IsNumber(const std::string& text) {
  if (text.empty()) return false;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  return *end == '\0' && std::isfinite(v);
}

}  // namespace

StatusOr<std::vector<PublishedSuccess>> ParsePublishedSuccess(const std::string& csv) {
  static const std::vector<std::string> kColumns = {"algorithm",
                                                    "variant",
                                                    "scenario",
                                                    "paper_mean",
                                                    "paper_std",
                                                    "benchmark_mean",
                                                    "benchmark_std",
                                                    "benchmark_2022_07_mean",
                                                    "benchmark_2022_07_std",
                                                    "npz",
                                                    "authors_checkpoint",
                                                    "source"};
  const std::vector<std::string> scenarios = sim::ScenarioNames();
  std::vector<PublishedSuccess> rows;
  std::stringstream in(csv);
  std::string line;
  bool header = false;
  for (int number = 1; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const std::string at = "published_success.csv line " + std::to_string(number) + ": ";
    const std::vector<std::string> f = SplitFields(line);
    if (!header) {
      if (f != kColumns) return Status::Invalid(at + "the header is not " + JoinNames(kColumns));
      header = true;
      continue;
    }
    if (f.size() != kColumns.size())
      return Status::Invalid(at + std::to_string(f.size()) + " fields, not " +
                             std::to_string(kColumns.size()));
    PublishedSuccess r{f[0], f[1], f[2], f[3], f[4], f[5], f[6], f[7], f[8], f[9], f[10], f[11]};
    if (r.algorithm.empty()) return Status::Invalid(at + "no algorithm");
    if (std::find(scenarios.begin(), scenarios.end(), r.scenario) == scenarios.end())
      return Status::Invalid(at + UnknownName("scenario", r.scenario, scenarios));
    // A figure comes with its spread: both, or neither.
    for (const auto& [mean, std] :
         {std::pair{r.paper_mean, r.paper_std}, std::pair{r.benchmark_mean, r.benchmark_std},
          std::pair{r.benchmark_2022_07_mean, r.benchmark_2022_07_std}}) {
      if (mean.empty() != std.empty()) return Status::Invalid(at + "a mean without its std");
      if (!mean.empty() && !(IsNumber(mean) && IsNumber(std)))
        return Status::Invalid(at + "'" + mean + "' / '" + std + "' is not a number");
    }
    for (const PublishedSuccess& o : rows)
      if (o.algorithm == r.algorithm && o.variant == r.variant && o.scenario == r.scenario)
        return Status::Invalid(at + "a second row of " + r.algorithm + " " + r.variant + " " +
                               r.scenario);
    rows.push_back(std::move(r));
  }
  if (!header) return Status::Invalid("published_success.csv: no header line");
  return rows;
}

const char* PublishedSuccessCsv() { return kPublishedSuccessCsv; }

const StatusOr<std::vector<PublishedSuccess>>& PublishedSuccessRows() {
  static const StatusOr<std::vector<PublishedSuccess>> rows =
      ParsePublishedSuccess(kPublishedSuccessCsv);
  return rows;
}

}  // namespace copo::evaluation
