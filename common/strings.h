// Small text helpers for messages.
#pragma once

#include <algorithm>
#include <string>
#include <string_view>
#include <vector>

namespace copo {

// "a, b, c": the valid names an error message lists.
inline std::string JoinNames(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

// Edits between two words, an adjacent transposition counted as one ("trian" is 1 from
// "train"): how near a mistyped command or setting is to a valid one ("did you mean").
inline size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<std::vector<size_t>> d(a.size() + 1, std::vector<size_t>(b.size() + 1));
  for (size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (size_t i = 1; i <= a.size(); ++i)
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

// The name nearest to a mistyped `word`, when it is within two edits and fewer edits than
// the word has letters (the first of equals); empty when none is that near.
inline std::string NearestName(std::string_view word, const std::vector<std::string>& names) {
  std::string nearest;
  size_t best = std::string::npos;
  for (const std::string& name : names)
    if (const size_t d = EditDistance(word, name); d < best) best = d, nearest = name;
  return best <= 2 && best < word.size() ? nearest : "";
}

// "unknown scenario 'roundabot' (did you mean 'roundabout'?); valid: bottleneck, ...": the
// error for a name that none of `names` is.
inline std::string UnknownName(std::string_view what, std::string_view word,
                               const std::vector<std::string>& names) {
  std::string message = "unknown " + std::string(what) + " '" + std::string(word) + "'";
  if (const std::string nearest = NearestName(word, names); !nearest.empty())
    message += " (did you mean '" + nearest + "'?)";
  return message + "; valid: " + JoinNames(names);
}

}  // namespace copo
