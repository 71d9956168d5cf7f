#include "optim/near_optimal.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pistonopt {

NearOptimalSet near_optimal_set(const std::vector<Evaluation>& evaluations,
                                const Evaluation& optimum, double fraction) {
  if (!(fraction >= 0.0) || !std::isfinite(fraction)) {
    throw std::invalid_argument("near_optimal_set: the fraction must be finite and >= 0");
  }
  NearOptimalSet set;
  set.fraction = fraction;
  set.objective_limit = optimum.objective + fraction * std::abs(optimum.objective);
  for (const double x : optimum.x) set.ranges.push_back({x, x});
  set.designs = 1;
  for (const Evaluation& e : evaluations) {
    if (!e.feasible || !(e.objective <= set.objective_limit) || e.x == optimum.x) continue;
    if (e.x.size() != optimum.x.size()) continue;
    ++set.designs;
    for (std::size_t j = 0; j < e.x.size(); ++j) {
      set.ranges[j].lower = std::min(set.ranges[j].lower, e.x[j]);
      set.ranges[j].upper = std::max(set.ranges[j].upper, e.x[j]);
    }
  }
  return set;
}

}  // namespace pistonopt
