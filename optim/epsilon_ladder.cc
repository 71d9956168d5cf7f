// The epsilon ladder and the order of its solves (optim/pareto_front.h).
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "optim/pareto_front.h"

namespace pistonopt {

std::vector<double> epsilon_ladder(double upper, double lower, int points, double floor,
                                   const std::string& spacing) {
  if (!(lower < upper) || points < 1 || !std::isfinite(upper) || !std::isfinite(lower)) {
    throw std::invalid_argument("epsilon_ladder: needs lower < upper (finite) and points >= 1");
  }
  std::vector<double> levels;
  const bool linear = spacing == "linear";
  const bool log_to_floor =
      !linear && lower >= 0.0 && floor > lower && floor < upper && upper > 0.0 && points >= 2;
  const bool log_to_lower = !linear && lower > 0.0 && (spacing == "log" || upper / lower >= 10.0);
  if (log_to_floor) {
    // upper -> floor in points - 1 geometric steps, then the lower end itself.
    for (int k = 1; k < points; ++k) {
      levels.push_back(upper * std::pow(floor / upper, static_cast<double>(k) / (points - 1)));
    }
    levels.back() = floor;
    levels.push_back(lower);
  } else if (log_to_lower) {
    for (int k = 1; k <= points; ++k) {
      levels.push_back(upper * std::pow(lower / upper, static_cast<double>(k) / points));
    }
    levels.back() = lower;
  } else {
    for (int k = 1; k <= points; ++k) {
      levels.push_back(upper + (lower - upper) * static_cast<double>(k) / points);
    }
    levels.back() = lower;
  }
  return levels;
}

std::vector<std::vector<int>> bisection_rounds(int n) {
  std::vector<std::vector<int>> rounds;
  std::vector<std::pair<int, int>> gaps{{0, n}};  // solved ends, exclusive interiors
  while (!gaps.empty()) {
    std::vector<int> round;
    std::vector<std::pair<int, int>> next;
    for (const auto& [a, b] : gaps) {
      if (b - a < 2) continue;
      const int mid = (a + b) / 2;
      round.push_back(mid);
      next.emplace_back(a, mid);
      next.emplace_back(mid, b);
    }
    if (round.empty()) break;
    rounds.push_back(round);
    gaps = next;
  }
  return rounds;
}

}  // namespace pistonopt
