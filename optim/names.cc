#include "optim/names.h"

#include <algorithm>
#include <limits>

namespace pistonopt {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + cost});
      diagonal = up;
    }
  }
  return row[b.size()];
}

std::string suggestion(std::string_view unknown, const std::vector<std::string>& candidates) {
  const std::string* best = nullptr;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (const auto& candidate : candidates) {
    if (candidate.size() > unknown.size() && candidate.compare(0, unknown.size(), unknown) == 0 &&
        candidate[unknown.size()] == '_') {
      return " (did you mean " + candidate + "?)";
    }
    const std::size_t d = edit_distance(unknown, candidate);
    if (d < best_distance) {
      best_distance = d;
      best = &candidate;
    }
  }
  const std::size_t limit = std::max<std::size_t>(3, unknown.size() / 3);
  if (best == nullptr || best_distance > limit) return {};
  return " (did you mean " + *best + "?)";
}

}  // namespace pistonopt
