#include "optim/sobol_indices.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

namespace pistonopt {
namespace {

// The figure on the base rows that have no failed design, by matrix.
struct SaltelliValues {
  std::vector<double> a, b;
  std::vector<std::vector<double>> ab;  // [variable][row]
};

SaltelliValues usable_rows(const std::vector<double>& values, int dimension, int base) {
  const auto n = static_cast<std::size_t>(base), d = static_cast<std::size_t>(dimension);
  if (values.size() != n * (d + 2)) {
    throw std::invalid_argument("sobol_indices: " + std::to_string(values.size()) +
                                " values for a Saltelli design of " + std::to_string(n * (d + 2)) +
                                " points");
  }
  SaltelliValues v;
  v.ab.resize(d);
  for (std::size_t j = 0; j < n; ++j) {
    bool ok = std::isfinite(values[j]) && std::isfinite(values[n + j]);
    for (std::size_t i = 0; i < d; ++i) ok = ok && std::isfinite(values[(2 + i) * n + j]);
    if (!ok) continue;
    v.a.push_back(values[j]);
    v.b.push_back(values[n + j]);
    for (std::size_t i = 0; i < d; ++i) v.ab[i].push_back(values[(2 + i) * n + j]);
  }
  return v;
}

// S_i and ST_i on the rows `rows` (indices into the usable rows).
struct Estimate {
  double mean = 0.0, variance = 0.0;
  std::vector<double> first, total;
};

Estimate estimate(const SaltelliValues& v, const std::vector<std::size_t>& rows) {
  const double n = static_cast<double>(rows.size());
  Estimate e;
  for (const std::size_t j : rows) e.mean += v.a[j] + v.b[j];
  e.mean /= 2.0 * n;
  for (const std::size_t j : rows) {
    e.variance += (v.a[j] - e.mean) * (v.a[j] - e.mean) + (v.b[j] - e.mean) * (v.b[j] - e.mean);
  }
  e.variance /= 2.0 * n - 1.0;
  const double variance = e.variance;
  for (const auto& ab : v.ab) {
    double first = 0.0, total = 0.0;
    for (const std::size_t j : rows) {
      first += (v.b[j] - e.mean) * (ab[j] - v.a[j]);
      total += (v.a[j] - ab[j]) * (v.a[j] - ab[j]);
    }
    e.first.push_back(variance > 0.0 ? first / n / variance : 0.0);
    e.total.push_back(variance > 0.0 ? total / (2.0 * n) / variance : 0.0);
  }
  return e;
}

// The empirical quantile q of sorted values (linear between order statistics).
double quantile(const std::vector<double>& sorted, double q) {
  const double position = q * static_cast<double>(sorted.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, sorted.size() - 1);
  const double t = position - static_cast<double>(below);
  return sorted[below] + t * (sorted[above] - sorted[below]);
}

}  // namespace

SobolIndices sobol_indices(const std::vector<double>& values, int dimension, int base,
                           const SobolIndexOptions& options) {
  if (dimension < 1 || base < 1) {
    throw std::invalid_argument("sobol_indices: dimension and base must be >= 1");
  }
  const SaltelliValues v = usable_rows(values, dimension, base);
  const std::size_t n = v.a.size();
  if (n < 2) {
    throw std::invalid_argument("sobol_indices: " + std::to_string(n) +
                                " base rows without a failed design, need >= 2");
  }
  std::vector<std::size_t> all(n);
  for (std::size_t j = 0; j < n; ++j) all[j] = j;
  const Estimate point = estimate(v, all);
  if (!(point.variance > 0.0)) {
    throw std::invalid_argument("sobol_indices: the figure does not vary over the sample");
  }
  SobolIndices result;
  result.rows_used = static_cast<int>(n);
  result.mean = point.mean;
  result.variance = point.variance;

  const auto d = static_cast<std::size_t>(dimension);
  std::vector<std::vector<double>> first(d), total(d);
  std::mt19937_64 random(options.seed);
  std::vector<std::size_t> rows(n);
  for (int r = 0; r < options.bootstrap; ++r) {
    for (auto& j : rows) j = static_cast<std::size_t>(random() % n);
    const Estimate e = estimate(v, rows);
    for (std::size_t i = 0; i < d; ++i) {
      first[i].push_back(e.first[i]);
      total[i].push_back(e.total[i]);
    }
  }
  const double tail = 0.5 * (1.0 - options.confidence);
  for (std::size_t i = 0; i < d; ++i) {
    SobolIndex index;
    index.first = point.first[i];
    index.total = point.total[i];
    index.first_low = index.first_high = index.first;
    index.total_low = index.total_high = index.total;
    if (options.bootstrap > 1) {
      std::sort(first[i].begin(), first[i].end());
      std::sort(total[i].begin(), total[i].end());
      index.first_low = quantile(first[i], tail);
      index.first_high = quantile(first[i], 1.0 - tail);
      index.total_low = quantile(total[i], tail);
      index.total_high = quantile(total[i], 1.0 - tail);
    }
    result.variables.push_back(index);
  }
  return result;
}

std::vector<MorrisEffect> morris_effects(const MorrisDesign& design,
                                         const std::vector<double>& values) {
  const auto d = static_cast<std::size_t>(design.dimension);
  if (values.size() != design.points.size() ||
      design.points.size() != static_cast<std::size_t>(design.trajectories) * (d + 1)) {
    throw std::invalid_argument("morris_effects: " + std::to_string(values.size()) +
                                " values for a design of " + std::to_string(design.points.size()) +
                                " points");
  }
  std::vector<std::vector<double>> effects(d);
  for (std::size_t t = 0; t < static_cast<std::size_t>(design.trajectories); ++t) {
    const std::size_t first = t * (d + 1);
    for (std::size_t k = 0; k < d; ++k) {
      const double before = values[first + k], after = values[first + k + 1];
      if (!std::isfinite(before) || !std::isfinite(after)) continue;
      const auto variable = static_cast<std::size_t>(design.order[t][k]);
      effects[variable].push_back((after - before) / design.delta);
    }
  }
  std::vector<MorrisEffect> result(d);
  for (std::size_t i = 0; i < d; ++i) {
    const auto& e = effects[i];
    MorrisEffect& m = result[i];
    m.effects = static_cast<int>(e.size());
    if (e.empty()) {
      m.mu = m.mu_star = m.sigma = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    for (const double x : e) {
      m.mu += x / static_cast<double>(e.size());
      m.mu_star += std::abs(x) / static_cast<double>(e.size());
    }
    if (e.size() > 1) {
      double sum = 0.0;
      for (const double x : e) sum += (x - m.mu) * (x - m.mu);
      m.sigma = std::sqrt(sum / static_cast<double>(e.size() - 1));
    }
  }
  return result;
}

}  // namespace pistonopt
