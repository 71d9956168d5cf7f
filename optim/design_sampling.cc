#include "optim/design_sampling.h"

#include <algorithm>
#include <boost/random/sobol.hpp>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>

#include "optim/names.h"

namespace pistonopt {
namespace {

void require_at_least_one(const char* what, int value) {
  if (value < 1) {
    throw std::invalid_argument(std::string("design sampling: ") + what + " = " +
                                std::to_string(value) + ", need >= 1");
  }
}

// A uniform double in [0, 1) from the top 53 bits of a 64-bit word.
double unit_from_bits(std::uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1.0p-53; }

}  // namespace

const char* to_string(SamplingMethod method) {
  switch (method) {
    case SamplingMethod::sobol:
      return "sobol";
    case SamplingMethod::lhs:
      return "lhs";
    case SamplingMethod::grid:
      return "grid";
    case SamplingMethod::saltelli:
      return "saltelli";
    case SamplingMethod::morris:
      return "morris";
  }
  return "?";
}

std::optional<SamplingMethod> parse_sampling_method(std::string_view text) {
  return value_named(text, {SamplingMethod::sobol, SamplingMethod::lhs, SamplingMethod::grid,
                            SamplingMethod::saltelli, SamplingMethod::morris});
}

UnitPoints sobol_points(int dimension, int count, std::uint64_t seed) {
  require_at_least_one("dimension", dimension);
  require_at_least_one("count", count);
  boost::random::sobol engine(static_cast<std::size_t>(dimension));
  std::mt19937_64 random(seed);
  std::vector<std::uint64_t> shift(static_cast<std::size_t>(dimension));
  for (auto& s : shift) s = random();
  UnitPoints points(static_cast<std::size_t>(count), std::vector<double>(dimension));
  for (std::size_t k = 0; k < points.size(); ++k) {
    for (int d = 0; d < dimension; ++d) {
      // Point 0 of the sequence is all zeros, which the engine skips.
      const std::uint64_t digits = k == 0 ? 0 : static_cast<std::uint64_t>(engine());
      points[k][static_cast<std::size_t>(d)] =
          unit_from_bits(digits ^ shift[static_cast<std::size_t>(d)]);
    }
  }
  return points;
}

UnitPoints latin_hypercube_points(int dimension, int count, std::uint64_t seed) {
  require_at_least_one("dimension", dimension);
  require_at_least_one("count", count);
  std::mt19937_64 random(seed);
  UnitPoints points(static_cast<std::size_t>(count), std::vector<double>(dimension));
  std::vector<int> strata(static_cast<std::size_t>(count));
  for (int d = 0; d < dimension; ++d) {
    std::iota(strata.begin(), strata.end(), 0);
    // Fisher-Yates with the engine's own words, so the points do not depend on
    // the standard library's distribution implementations.
    for (std::size_t k = strata.size() - 1; k > 0; --k) {
      std::swap(strata[k], strata[random() % (k + 1)]);
    }
    for (int k = 0; k < count; ++k) {
      const double inside = unit_from_bits(random());
      points[static_cast<std::size_t>(k)][static_cast<std::size_t>(d)] =
          (strata[static_cast<std::size_t>(k)] + inside) / count;
    }
  }
  return points;
}

UnitPoints grid_points(const std::vector<int>& levels) {
  require_at_least_one("dimension", static_cast<int>(levels.size()));
  std::size_t total = 1;
  for (const int l : levels) {
    require_at_least_one("levels", l);
    total *= static_cast<std::size_t>(l);
  }
  UnitPoints points;
  points.reserve(total);
  std::vector<int> index(levels.size(), 0);
  for (std::size_t n = 0; n < total; ++n) {
    std::vector<double> point(levels.size());
    for (std::size_t d = 0; d < levels.size(); ++d) {
      point[d] = levels[d] == 1 ? 0.5 : static_cast<double>(index[d]) / (levels[d] - 1);
    }
    points.push_back(std::move(point));
    // The last coordinate runs fastest.
    for (std::size_t d = levels.size(); d-- > 0;) {
      if (++index[d] < levels[d]) break;
      index[d] = 0;
    }
  }
  return points;
}

UnitPoints saltelli_points(int dimension, int base, std::uint64_t seed) {
  require_at_least_one("dimension", dimension);
  require_at_least_one("base", base);
  const UnitPoints ab = sobol_points(2 * dimension, base, seed);
  const auto d = static_cast<std::size_t>(dimension);
  UnitPoints points;
  points.reserve(static_cast<std::size_t>(base) * (d + 2));
  for (const auto& row : ab) points.emplace_back(row.begin(), row.begin() + dimension);
  for (const auto& row : ab) points.emplace_back(row.begin() + dimension, row.end());
  for (std::size_t i = 0; i < d; ++i) {
    for (const auto& row : ab) {
      std::vector<double> point(row.begin(), row.begin() + dimension);
      point[i] = row[d + i];
      points.push_back(std::move(point));
    }
  }
  return points;
}

MorrisDesign morris_points(int dimension, int trajectories, int levels, std::uint64_t seed) {
  require_at_least_one("dimension", dimension);
  require_at_least_one("trajectories", trajectories);
  if (levels < 2 || levels % 2 != 0) {
    throw std::invalid_argument("design sampling: Morris levels = " + std::to_string(levels) +
                                ", need an even number >= 2");
  }
  MorrisDesign design;
  design.dimension = dimension;
  design.trajectories = trajectories;
  design.delta = levels / (2.0 * (levels - 1));
  // Start levels 0 .. levels/2 - 1: every coordinate <= 1 - delta.
  const auto starts = static_cast<std::uint64_t>(levels / 2);
  std::mt19937_64 random(seed);
  for (int t = 0; t < trajectories; ++t) {
    std::vector<double> x(static_cast<std::size_t>(dimension));
    for (auto& c : x) c = static_cast<double>(random() % starts) / (levels - 1);
    std::vector<int> order(static_cast<std::size_t>(dimension));
    std::iota(order.begin(), order.end(), 0);
    for (std::size_t k = order.size() - 1; k > 0; --k) {
      std::swap(order[k], order[random() % (k + 1)]);
    }
    design.points.push_back(x);
    for (const int i : order) {
      x[static_cast<std::size_t>(i)] += design.delta;
      design.points.push_back(x);
    }
    design.order.push_back(std::move(order));
  }
  return design;
}

}  // namespace pistonopt
