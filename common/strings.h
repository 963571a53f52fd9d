// Small text helpers for messages.
#pragma once

#include <string>
#include <vector>

namespace copo {

// "a, b, c": the valid names an error message lists.
inline std::string JoinNames(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

}  // namespace copo
