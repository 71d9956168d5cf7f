#include "optim/operating_map.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "model/number_format.h"
#include "optim/figures.h"
#include "optim/names.h"

namespace pistonopt {
namespace {

// Where the minimum film sits: each point has its own, the map none.
bool is_location(const std::string& figure) {
  const std::optional<Figure> id = find_figure(figure);
  return id == Figure::min_film_crank || id == Figure::min_film_xi || id == Figure::min_film_theta;
}

}  // namespace

const char* to_string(PointAggregate aggregate) {
  switch (aggregate) {
    case PointAggregate::weighted_mean:
      return "weighted_mean";
    case PointAggregate::max:
      return "max";
  }
  return "?";
}

std::optional<PointAggregate> parse_point_aggregate(std::string_view text) {
  return value_named(text, {PointAggregate::weighted_mean, PointAggregate::max});
}

std::string point_figure(std::string_view point, std::string_view figure) {
  std::string name(point);
  name += '.';
  name += figure;
  return name;
}

std::optional<std::pair<std::string, std::string>> split_point_figure(std::string_view name) {
  const std::size_t dot = name.find('.');
  if (dot == std::string_view::npos || dot == 0 || dot + 1 == name.size()) return std::nullopt;
  return std::make_pair(std::string(name.substr(0, dot)), std::string(name.substr(dot + 1)));
}

std::vector<FigureConstraint> constraints_at_points(
    const std::vector<FigureConstraint>& constraints, const std::vector<OperatingPoint>& points) {
  std::vector<FigureConstraint> each;
  for (const FigureConstraint& c : constraints) {
    for (const OperatingPoint& p : points) {
      FigureConstraint at = c;
      at.figure = point_figure(p.name, c.figure);
      each.push_back(std::move(at));
    }
  }
  return each;
}

std::vector<std::vector<double>> point_orbits(const std::vector<double>& orbit,
                                              std::size_t points) {
  std::vector<std::vector<double>> each;
  std::size_t at = 0;
  while (at < orbit.size() && each.size() < points) {
    const double n = orbit[at++];
    if (!(n >= 0.0 && n <= static_cast<double>(orbit.size() - at) && n == std::floor(n))) {
      return {};
    }
    const auto begin = orbit.begin() + static_cast<std::ptrdiff_t>(at);
    each.emplace_back(begin, begin + static_cast<std::ptrdiff_t>(n));
    at += static_cast<std::size_t>(n);
  }
  if (at != orbit.size() || each.size() != points) return {};
  return each;
}

EvaluatorResult combine_points(const std::vector<OperatingPoint>& points,
                               const std::vector<EvaluatorResult>& results,
                               PointAggregate aggregate) {
  if (points.size() != results.size() || points.empty()) {
    throw std::invalid_argument("combine_points: " + std::to_string(results.size()) +
                                " results for " + std::to_string(points.size()) + " points");
  }
  EvaluatorResult combined;
  combined.ok = true;
  combined.status = DesignStatus::converged;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const EvaluatorResult& r = results[i];
    for (const auto& [figure, value] : r.figures) {
      combined.figures[point_figure(points[i].name, figure)] = value;
    }
    if (!r.ok && combined.ok) {
      combined.ok = false;
      combined.status = r.status == DesignStatus::not_run ? DesignStatus::failed : r.status;
      combined.reason = "at operating point " + points[i].name + ": " +
                        (r.reason.empty() ? to_string(combined.status) : r.reason);
    }
  }
  if (!combined.ok) return combined;

  double weights = 0.0;
  for (const OperatingPoint& p : points) weights += p.weight;
  for (const auto& [figure, first] : results.front().figures) {
    if (is_location(figure)) continue;  // a mean crank angle or position means nothing
    double value = aggregate == PointAggregate::max ? first : 0.0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const auto it = results[i].figures.find(figure);
      const double f = it == results[i].figures.end() ? std::nan("") : it->second;
      value = aggregate == PointAggregate::max ? std::max(value, f)
                                               : value + points[i].weight / weights * f;
      if (std::isnan(f)) value = f;
    }
    combined.figures[figure] = value;
  }
  return combined;
}

OperatingMapEvaluator::OperatingMapEvaluator(std::vector<OperatingPoint> points,
                                             std::vector<DesignVariable> variables,
                                             PointAggregate aggregate)
    : points_(std::move(points)), aggregate_(aggregate) {
  if (points_.empty()) throw std::invalid_argument("an operating map needs at least one point");
  std::set<std::string> names;
  for (const OperatingPoint& p : points_) {
    if (!names.insert(p.name).second) {
      throw std::invalid_argument("operating point " + p.name + " is named twice");
    }
    if (!(p.weight > 0.0 && std::isfinite(p.weight))) {
      throw std::invalid_argument("operating point " + p.name + ": weight = " + shortest(p.weight) +
                                  " must be a finite number > 0");
    }
    evaluators_.emplace_back(p.model, variables);
  }
}

void OperatingMapEvaluator::set_warm_start_anchor(const std::vector<double>& anchor) {
  for (PistonEvaluator& e : evaluators_) e.set_warm_start_anchor(anchor);
}

EvaluatorResult OperatingMapEvaluator::operator()(const std::vector<double>& x,
                                                  const std::vector<double>& start) const {
  const std::vector<std::vector<double>> starts = point_orbits(start, evaluators_.size());
  std::vector<EvaluatorResult> results;
  results.reserve(evaluators_.size());
  // A design that fails at one point is infeasible: the points after it are not run.
  for (std::size_t i = 0; i < evaluators_.size(); ++i) {
    if (!results.empty() && !results.back().ok) {
      results.emplace_back();
      continue;
    }
    results.push_back(evaluators_[i](x, starts.empty() ? std::vector<double>{} : starts[i]));
  }
  EvaluatorResult combined = combine_points(points_, results, aggregate_);
  if (combined.ok) {
    for (const EvaluatorResult& r : results) {
      combined.orbit.push_back(static_cast<double>(r.orbit.size()));
      combined.orbit.insert(combined.orbit.end(), r.orbit.begin(), r.orbit.end());
    }
  }
  return combined;
}

}  // namespace pistonopt
