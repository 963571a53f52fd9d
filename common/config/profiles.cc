#include "common/config/profiles.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/text_format.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include "common/config/trial_settings.h"

#ifndef COPO_SOURCE_PROFILES_DIR
#define COPO_SOURCE_PROFILES_DIR "profiles"
#endif

namespace copo::config {
namespace fs = std::filesystem;

const std::vector<std::string>& ProfileNames() {
  static const std::vector<std::string> names = {"paper", "reference"};
  return names;
}

std::string ProfilesDir() {
  if (const char* env = std::getenv("COPO_PROFILES_DIR"); env != nullptr && *env != '\0')
    return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "copo" / "profiles";
    if (fs::is_directory(installed, ec)) return installed.string();
  }
  return COPO_SOURCE_PROFILES_DIR;
}

StatusOr<std::string> ProfilePath(const std::string& name) {
  const auto& names = ProfileNames();
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    std::string valid;
    for (const std::string& n : names) valid += (valid.empty() ? "" : ", ") + n;
    return Status::Invalid("unknown settings profile '" + name + "' (valid: " + valid + ")");
  }
  const fs::path file = fs::path(ProfilesDir()) / (name + ".txtpb");
  std::error_code ec;
  if (!fs::exists(file, ec))
    return Status::NotFound("settings profile '" + name + "': no file " + file.string());
  return file.string();
}

Status MergeProfile(const std::string& name, proto::TrialConfig* trial) {
  auto path = ProfilePath(name);
  if (!path.ok()) return path.status();
  return MergeSettingsFile(path.value(), trial);
}

StatusOr<std::vector<std::string>> ProfileDifferences(const std::string& name) {
  proto::TrialConfig defaults, profile;
  if (Status s = MergeProfile(name, &profile); !s.ok()) return s;
  std::vector<std::string> out;
  for (const std::string& path : DifferingFields(defaults, profile)) {
    // The value at the dotted path, as text format prints it.
    const google::protobuf::Message* m = &profile;
    std::string rest = path, value;
    while (true) {
      const size_t dot = rest.find('.');
      const auto* f = m->GetDescriptor()->FindFieldByName(rest.substr(0, dot));
      if (f == nullptr) break;
      if (dot == std::string::npos) {
        google::protobuf::TextFormat::PrintFieldValueToString(*m, f, -1, &value);
        break;
      }
      m = &m->GetReflection()->GetMessage(*m, f);
      rest = rest.substr(dot + 1);
    }
    out.push_back(path + "=" + value);
  }
  return out;
}

}  // namespace copo::config
