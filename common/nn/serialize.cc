#include "common/nn/serialize.h"

#include <algorithm>
#include <cstdint>
#include <string>

namespace copo::nn {
namespace {

template <typename Ints>
std::string SizesString(const Ints& sizes) {
  std::string s = "{";
  for (int i = 0; i < static_cast<int>(sizes.size()); ++i) {
    if (i > 0) s += ",";
    s += std::to_string(sizes[i]);
  }
  return s + "}";
}

}  // namespace

void ToProto(const Mlp& mlp, proto::MlpParams* out) {
  out->Clear();
  out->set_format_version(kMlpFormatVersion);
  for (int s : mlp.sizes()) out->add_sizes(s);
  const auto p = mlp.params();
  out->mutable_values()->Add(p.begin(), p.end());
}

Status FromProto(const proto::MlpParams& in, Mlp* mlp) {
  if (!in.has_format_version()) {
    return Status::Invalid("MlpParams: format_version missing, expected " +
                           std::to_string(kMlpFormatVersion));
  }
  if (in.format_version() != kMlpFormatVersion) {
    return Status::Invalid("MlpParams: format_version " + std::to_string(in.format_version()) +
                           ", expected " + std::to_string(kMlpFormatVersion));
  }
  const std::string found = SizesString(in.sizes());
  if (!mlp->sizes().empty()) {
    if (!std::equal(in.sizes().begin(), in.sizes().end(), mlp->sizes().begin(),
                    mlp->sizes().end())) {
      return Status::Invalid("MlpParams: sizes " + found + ", expected " +
                             SizesString(mlp->sizes()));
    }
  } else {
    if (in.sizes_size() < 2) {
      return Status::Invalid("MlpParams: sizes " + found + ", expected at least {in, out}");
    }
    for (int s : in.sizes()) {
      if (s <= 0) return Status::Invalid("MlpParams: sizes " + found + " has a size <= 0");
    }
  }
  // Count in 64 bits so a corrupt message cannot overflow before the comparison.
  int64_t expected = 0;
  for (int l = 0; l + 1 < in.sizes_size(); ++l) {
    expected += static_cast<int64_t>(in.sizes(l + 1)) * (in.sizes(l) + 1);
  }
  if (in.values_size() != expected) {
    return Status::Invalid("MlpParams: " + std::to_string(in.values_size()) + " values, expected " +
                           std::to_string(expected) + " for sizes " + found);
  }
  if (mlp->sizes().empty()) *mlp = Mlp(std::vector<int>(in.sizes().begin(), in.sizes().end()));
  std::copy(in.values().begin(), in.values().end(), mlp->params().begin());
  return Status::Ok();
}

}  // namespace copo::nn
