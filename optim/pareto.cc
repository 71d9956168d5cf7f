#include "optim/pareto.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace pistonopt {
namespace {

bool has_nan(const std::vector<double>& v) {
  return std::any_of(v.begin(), v.end(), [](double x) { return std::isnan(x); });
}

}  // namespace

bool dominates(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) {
    throw std::invalid_argument("dominates: objective vectors of different sizes (" +
                                std::to_string(a.size()) + " and " + std::to_string(b.size()) +
                                ")");
  }
  if (has_nan(a) || has_nan(b)) return false;
  bool better = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] > b[i]) return false;
    if (a[i] < b[i]) better = true;
  }
  return better;
}

std::vector<std::size_t> non_dominated(const std::vector<std::vector<double>>& points) {
  std::vector<std::size_t> front;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (has_nan(points[i])) continue;
    bool dominated = false;
    for (std::size_t j = 0; j < points.size() && !dominated; ++j) {
      dominated = j != i && dominates(points[j], points[i]);
    }
    if (!dominated) front.push_back(i);
  }
  return front;
}

std::size_t knee_point(const std::vector<std::vector<double>>& points) {
  if (points.empty()) throw std::invalid_argument("knee_point: empty front");
  for (const auto& p : points) {
    if (p.size() != 2) throw std::invalid_argument("knee_point: needs two objectives");
  }
  std::size_t lo = 0, hi = 0;
  for (std::size_t i = 1; i < points.size(); ++i) {
    if (points[i][0] < points[lo][0]) lo = i;
    if (points[i][0] > points[hi][0]) hi = i;
  }
  if (points.size() <= 2) return lo;
  double min1 = points[0][1], max1 = points[0][1];
  for (const auto& p : points) {
    min1 = std::min(min1, p[1]);
    max1 = std::max(max1, p[1]);
  }
  const double r0 = points[hi][0] - points[lo][0], r1 = max1 - min1;
  if (!(r0 > 0.0) || !(r1 > 0.0)) return lo;
  auto norm = [&](const std::vector<double>& p) {
    return std::pair<double, double>{(p[0] - points[lo][0]) / r0, (p[1] - min1) / r1};
  };
  const auto [ax, ay] = norm(points[lo]);
  const auto [bx, by] = norm(points[hi]);
  const double dx = bx - ax, dy = by - ay, len = std::hypot(dx, dy);
  std::size_t best = lo;
  double best_d = -1.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto [px, py] = norm(points[i]);
    const double d = std::abs(dy * (px - ax) - dx * (py - ay)) / len;
    if (d > best_d) {
      best_d = d;
      best = i;
    }
  }
  return best;
}

}  // namespace pistonopt
