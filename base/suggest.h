// "Did you mean ...?": the name nearest to what the user typed, for unknown scene keys, options
// and commands alike.
#pragma once

#include <algorithm>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace flurry {

// Optimal string alignment distance: insertions, deletions, substitutions and swaps of two
// neighbours each cost 1, so "stifness" is 1 from "stiffness" and "rendr" 1 from "render".
inline std::size_t editDistance(std::string_view a, std::string_view b) {
  const std::size_t n = a.size(), m = b.size(), w = m + 1;
  std::vector<std::size_t> d((n + 1) * w);
  for (std::size_t i = 0; i <= n; ++i) d[i * w] = i;
  for (std::size_t j = 0; j <= m; ++j) d[j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      std::size_t best =
          std::min({d[(i - 1) * w + j] + 1, d[i * w + j - 1] + 1, d[(i - 1) * w + j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        best = std::min(best, d[(i - 2) * w + j - 2] + 1);
      d[i * w + j] = best;
    }
  }
  return d[n * w + m];
}

// The candidate nearest to `typed`, or "" when none is near enough to be a typo of it: within
// a third of the typed length (at least 1, at most 3 edits). Ties go to the first candidate.
// Two characters or fewer ("-o") are too short to tell a typo from another name.
template <typename Names>
std::string nearestName(std::string_view typed, const Names& candidates) {
  if (typed.size() <= 2) return {};
  const std::size_t limit = std::clamp<std::size_t>(typed.size() / 3, 1, 3);
  std::string best;
  std::size_t bestDistance = limit + 1;
  for (const auto& candidate : candidates) {
    const std::size_t d = editDistance(typed, candidate);
    if (d < bestDistance) {
      bestDistance = d;
      best = std::string(candidate);
    }
  }
  return best;
}

// " (did you mean 'x'?)" or "".
template <typename Names>
std::string didYouMean(std::string_view typed, const Names& candidates) {
  const std::string near = nearestName(typed, candidates);
  return near.empty() ? std::string() : " (did you mean '" + near + "'?)";
}

}  // namespace flurry
