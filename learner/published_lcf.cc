#include "learner/published_lcf.h"

#include <filesystem>

namespace copo::learner {
namespace {

struct Entry {
  const char* model;
  PublishedLcf lcf;
};
// The entries of the authors' table (copo_code/copo/eval/get_policy_function.py,
// meta_svo_lookup_table) for the five files they published as their best populations.
constexpr Entry kPublished[] = {
    {"copo_inter", {0.36824979071031544, 0.08807231132921418}},
    {"copo_round", {0.2914212175433245, 0.09590505765930911}},
    {"copo_bottle", {0.20677767223433444, 0.09703644548068967}},
    {"copo_tollgate", {0.5575323092877565, 0.07595817525083297}},
    {"copo_parking", {0.21065708838011088, 0.09828158781716699}},
};

}  // namespace

std::optional<PublishedLcf> PublishedLcfOf(const std::string& file_name) {
  std::filesystem::path p(file_name);
  if (p.extension() != ".npz") return std::nullopt;
  const std::string model = p.stem().string();
  for (const Entry& e : kPublished)
    if (model == e.model) return e.lcf;
  return std::nullopt;
}

}  // namespace copo::learner
