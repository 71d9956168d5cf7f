#include "optim/design_problem.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>
#include <utility>

#include "model/number_format.h"
#include "optim/names.h"
#include "optim/nearest_start.h"

namespace pistonopt {
namespace {}  // namespace

const char* to_string(DesignStatus status) {
  switch (status) {
    case DesignStatus::not_run:
      return "not_run";
    case DesignStatus::converged:
      return "converged";
    case DesignStatus::not_converged:
      return "not_converged";
    case DesignStatus::numerical_failure:
      return "numerical_failure";
    case DesignStatus::invalid_design:
      return "invalid_design";
    case DesignStatus::missing_figure:
      return "missing_figure";
    case DesignStatus::non_finite:
      return "non_finite";
    case DesignStatus::failed:
      return "failed";
  }
  return "unknown";
}

std::optional<DesignStatus> parse_design_status(std::string_view text) {
  return value_named<DesignStatus>(text, design_statuses());
}

const std::vector<DesignStatus>& design_statuses() {
  static const std::vector<DesignStatus> statuses = {
      DesignStatus::not_run,           DesignStatus::converged,      DesignStatus::not_converged,
      DesignStatus::numerical_failure, DesignStatus::invalid_design, DesignStatus::missing_figure,
      DesignStatus::non_finite,        DesignStatus::failed};
  return statuses;
}

const char* to_string(OptimiserStatus status) {
  switch (status) {
    case OptimiserStatus::not_run:
      return "not_run";
    case OptimiserStatus::converged:
      return "converged";
    case OptimiserStatus::max_evaluations:
      return "max_evaluations";
    case OptimiserStatus::max_time:
      return "max_time";
    case OptimiserStatus::roundoff_limited:
      return "roundoff_limited";
    case OptimiserStatus::forced_stop:
      return "forced_stop";
    case OptimiserStatus::failure:
      return "failure";
    case OptimiserStatus::no_feasible_point:
      return "no_feasible_point";
  }
  return "unknown";
}

const char* to_string(WarmStartMode mode) {
  switch (mode) {
    case WarmStartMode::nearest:
      return "nearest";
    case WarmStartMode::baseline:
      return "baseline";
    case WarmStartMode::none:
      return "none";
  }
  return "unknown";
}

std::optional<WarmStartMode> parse_warm_start_mode(std::string_view text) {
  return value_named(text, {WarmStartMode::nearest, WarmStartMode::baseline, WarmStartMode::none});
}

DesignProblem::DesignProblem(std::vector<DesignVariable> variables, std::string objective_figure,
                             std::vector<FigureConstraint> figure_constraints,
                             std::vector<LinearConstraint> linear_constraints,
                             DesignEvaluator evaluator, double feasibility_tolerance)
    : variables_(std::move(variables)),
      objective_figure_(std::move(objective_figure)),
      figure_constraints_(std::move(figure_constraints)),
      linear_constraints_(std::move(linear_constraints)),
      tolerance_(feasibility_tolerance) {
  if (!evaluator) throw std::invalid_argument("DesignProblem: no evaluator");
  evaluator_ = [plain = std::move(evaluator)](const std::vector<double>& x,
                                              const std::vector<double>&) {
    EvaluatorResult r = plain(x);
    r.orbit.clear();  // no design starts from it
    return r;
  };
  check_definition();
}

DesignProblem::DesignProblem(std::vector<DesignVariable> variables, std::string objective_figure,
                             std::vector<FigureConstraint> figure_constraints,
                             std::vector<LinearConstraint> linear_constraints,
                             FromNearest evaluator, double feasibility_tolerance)
    : variables_(std::move(variables)),
      objective_figure_(std::move(objective_figure)),
      figure_constraints_(std::move(figure_constraints)),
      linear_constraints_(std::move(linear_constraints)),
      evaluator_(std::move(evaluator.evaluator)),
      tolerance_(feasibility_tolerance) {
  check_definition();
  nearest_ = std::make_unique<NearestStarts>(lower(), upper());
}

DesignProblem::~DesignProblem() = default;

void DesignProblem::check_definition() const {
  if (variables_.empty()) throw std::invalid_argument("DesignProblem: no design variables");
  for (const auto& v : variables_) {
    if (!(std::isfinite(v.lower) && std::isfinite(v.upper) && v.lower < v.upper)) {
      throw std::invalid_argument("DesignProblem: variable " + v.key + ": bounds [" +
                                  shortest(v.lower) + ", " + shortest(v.upper) +
                                  "] must be finite with lower < upper");
    }
    if (!(v.initial >= v.lower && v.initial <= v.upper)) {
      throw std::invalid_argument("DesignProblem: variable " + v.key + ": initial " +
                                  shortest(v.initial) + " is outside its bounds");
    }
  }
  if (objective_figure_.empty()) throw std::invalid_argument("DesignProblem: no objective figure");
  for (const auto& c : figure_constraints_) {
    if (c.figure.empty() || !std::isfinite(c.limit) || !(c.scale >= 0.0) ||
        !std::isfinite(c.scale)) {
      throw std::invalid_argument(
          "DesignProblem: a figure constraint needs a figure, a finite limit and a finite "
          "scale >= 0");
    }
  }
  for (const auto& c : linear_constraints_) {
    if (c.a.size() != variables_.size()) {
      throw std::invalid_argument("DesignProblem: linear constraint " + c.name + " has " +
                                  std::to_string(c.a.size()) + " coefficients for " +
                                  std::to_string(variables_.size()) + " variables");
    }
    if (!(c.scale > 0.0) || !std::isfinite(c.b)) {
      throw std::invalid_argument("DesignProblem: linear constraint " + c.name +
                                  " needs a finite b and a scale > 0");
    }
  }
  if (!evaluator_) throw std::invalid_argument("DesignProblem: no evaluator");
  if (!(tolerance_ >= 0.0)) {
    throw std::invalid_argument("DesignProblem: feasibility tolerance must be >= 0");
  }
}

std::vector<double> DesignProblem::lower() const {
  std::vector<double> out;
  for (const auto& v : variables_) out.push_back(v.lower);
  return out;
}

std::vector<double> DesignProblem::upper() const {
  std::vector<double> out;
  for (const auto& v : variables_) out.push_back(v.upper);
  return out;
}

std::vector<double> DesignProblem::initial() const {
  std::vector<double> out;
  for (const auto& v : variables_) out.push_back(v.initial);
  return out;
}

Evaluation DesignProblem::complete(const std::vector<double>& x, EvaluatorResult r,
                                   double wall) const {
  // An ok result must carry every figure the problem reads, finite.
  if (r.ok) {
    const auto check = [&r](const std::string& figure) {
      if (!r.ok) return;
      const auto it = r.figures.find(figure);
      if (it == r.figures.end()) {
        r.ok = false;
        r.status = DesignStatus::missing_figure;
        r.reason = "the evaluation has no figure " + figure;
      } else if (!std::isfinite(it->second)) {
        r.ok = false;
        r.status = DesignStatus::non_finite;
        r.reason = figure + " is not finite (" + shortest(it->second) + ")";
      }
    };
    check(objective_figure_);
    for (const auto& c : figure_constraints_) check(c.figure);
  }

  Evaluation e;
  e.x = x;
  e.wall_time_s = wall;
  e.objective = r.ok ? r.figures.at(objective_figure_) : std::numeric_limits<double>::infinity();
  e.constraints.reserve(constraint_count());
  for (const auto& c : figure_constraints_) {
    if (!r.ok) {
      e.constraints.push_back(1.0);  // a failed design violates by one limit's worth
      continue;
    }
    const double value = r.figures.at(c.figure);
    const double scale = c.value_scale();
    e.constraints.push_back(c.upper ? (value - c.limit) / scale : (c.limit - value) / scale);
  }
  for (const auto& c : linear_constraints_) {
    double ax = 0.0;
    for (size_t i = 0; i < x.size(); ++i) ax += c.a[i] * x[i];
    e.constraints.push_back((ax - c.b) / c.scale);
  }
  e.feasible = r.ok;
  for (const double c : e.constraints) e.feasible = e.feasible && c <= tolerance_;
  // The bounds are hard: a design outside them (a finite-difference probe, say)
  // is simulated and cached, but it is no answer.
  for (size_t i = 0; i < x.size(); ++i) {
    const DesignVariable& v = variables_[i];
    const double slack = tolerance_ * (v.upper - v.lower);
    e.feasible = e.feasible && x[i] >= v.lower - slack && x[i] <= v.upper + slack;
  }
  e.result = std::move(r);
  return e;
}

EvaluatorResult DesignProblem::run_evaluator(const std::vector<double>& x,
                                             const std::vector<double>& start, double& wall) const {
  const auto t0 = std::chrono::steady_clock::now();
  EvaluatorResult r;
  try {
    r = evaluator_(x, start);
  } catch (const std::exception& error) {
    r = EvaluatorResult{};
    r.status = DesignStatus::failed;
    r.reason = error.what();
  } catch (...) {
    r = EvaluatorResult{};
    r.status = DesignStatus::failed;
    r.reason = "unknown exception in the evaluator";
  }
  if (!r.ok && r.status == DesignStatus::not_run) r.status = DesignStatus::failed;
  if (!r.ok) r.orbit.clear();
  wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

Evaluation DesignProblem::evaluate(const std::vector<double>& x) {
  if (x.size() != dimension()) {
    throw std::invalid_argument("DesignProblem::evaluate: design of size " +
                                std::to_string(x.size()) + " for " + std::to_string(dimension()) +
                                " variables");
  }
  for (const double xi : x) {
    if (!std::isfinite(xi)) {
      // Not a design (and not a key the cache can order): never simulated, never recorded.
      EvaluatorResult r;
      r.status = DesignStatus::invalid_design;
      r.reason = "a design variable is not finite";
      return complete(x, std::move(r), 0.0);
    }
  }

  if (nearest_) return evaluate_from_nearest(x);

  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    const auto hit = cache_.find(x);
    if (hit != cache_.end()) {
      Evaluation e = hit->second;
      e.wall_time_s = 0.0;  // this call cost nothing
      return e;
    }
    if (in_flight_.count(x) == 0) break;
    done_.wait(lock);  // another thread is simulating x
  }
  in_flight_[x] = 1;
  lock.unlock();

  double wall = 0.0;
  EvaluatorResult r = run_evaluator(x, {}, wall);
  Evaluation e = complete(x, std::move(r), wall);

  lock.lock();
  ++simulations_;
  e.index = next_index_++;
  cache_.emplace(x, e);
  in_flight_.erase(x);
  done_.notify_all();
  // Under the lock, so observers see the evaluations one at a time in index
  // order. An observer must not call back into the problem; what it throws
  // reaches the caller (the cache is already consistent).
  if (observer_) observer_(e);
  return e;
}

void DesignProblem::set_observer(std::function<void(const Evaluation&)> observer) {
  const std::lock_guard<std::mutex> lock(mutex_);
  observer_ = std::move(observer);
}

void DesignProblem::preload(const std::vector<Evaluation>& evaluations) {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::map<int, const std::vector<double>*> orbits;  // by index
  for (const auto& earlier : evaluations) orbits.emplace(earlier.index, &earlier.result.orbit);
  for (const auto& earlier : evaluations) {
    if (earlier.x.size() != dimension()) {
      throw std::invalid_argument("DesignProblem::preload: design of size " +
                                  std::to_string(earlier.x.size()) + " for " +
                                  std::to_string(dimension()) + " variables");
    }
    const std::pair<std::vector<double>, int> key{earlier.x, earlier.start_index};
    if (nearest_ ? preloaded_.count(key) != 0 : cache_.count(earlier.x) != 0) continue;
    // Objective, constraints and feasibility follow this problem's limits, which
    // may differ from those of the run that recorded the evaluation.
    Evaluation e = complete(earlier.x, earlier.result, earlier.wall_time_s);
    e.index = earlier.index > 0 ? earlier.index : next_index_;
    next_index_ = std::max(next_index_, e.index + 1);
    if (!nearest_) {
      e.result.orbit.clear();
      cache_.emplace(e.x, std::move(e));
      continue;
    }
    e.start_index = earlier.start_index;
    const auto from = orbits.find(earlier.start_index);
    if (from != orbits.end()) e.start = *from->second;
    preloaded_.emplace(key, std::move(e));
  }
}

int DesignProblem::simulations() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return simulations_;
}

std::vector<const Evaluation*> DesignProblem::reported() const {
  std::vector<const Evaluation*> out;
  if (!nearest_) {
    for (const auto& entry : cache_) out.push_back(&entry.second);
    return out;
  }
  const std::map<std::vector<double>, std::size_t> first = nearest_->first_of_each();
  for (const auto& [x, id] : first) out.push_back(&store_[id]);
  std::set<std::vector<double>> seen;  // one of the preloaded evaluations of a design not asked for
  for (const auto& [key, e] : preloaded_) {
    if (first.count(key.first) == 0 && seen.insert(key.first).second) out.push_back(&e);
  }
  return out;
}

std::vector<Evaluation> DesignProblem::evaluations() const {
  std::vector<Evaluation> out;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    for (const Evaluation* e : reported()) out.push_back(*e);
  }
  std::sort(out.begin(), out.end(),
            [](const Evaluation& a, const Evaluation& b) { return a.index < b.index; });
  return out;
}

std::optional<Evaluation> DesignProblem::best_feasible() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  const Evaluation* best = nullptr;
  for (const Evaluation* e : reported()) {
    if (!e->feasible) continue;
    if (best == nullptr || e->objective < best->objective ||
        (e->objective == best->objective && e->index < best->index)) {
      best = e;
    }
  }
  if (best == nullptr) return std::nullopt;
  return *best;
}

double figure_of(const Evaluation& e, const std::string& figure) {
  const auto it = e.result.figures.find(figure);
  return it == e.result.figures.end() ? std::numeric_limits<double>::quiet_NaN() : it->second;
}

}  // namespace pistonopt
