#include "optim/drivers.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "optim/driver_internal.h"
#include "optim/names.h"

namespace pistonopt {
namespace driver_detail {
namespace {

// A constraint is active at the best point when |c_i| <= this (scaled units:
// 0.1 % of a limit).
constexpr double kActiveTolerance = 1e-3;

[[noreturn]] void invalid_option(const std::string& field, const std::string& value,
                                 const std::string& allowed) {
  throw std::invalid_argument("driver." + field + " = " + value + ": must be " + allowed);
}

void fill_best(const DesignProblem& problem, const Tracker& tracker, OptimiserResult& result) {
  result.best = tracker.best();
  result.active_constraints.clear();
  result.sensitivities.clear();
  if (!result.best) {
    result.status = OptimiserStatus::no_feasible_point;
    return;
  }
  const std::size_t figures = problem.figure_constraints().size();
  for (std::size_t i = 0; i < result.best->constraints.size(); ++i) {
    if (std::abs(result.best->constraints[i]) > kActiveTolerance) continue;
    result.active_constraints.push_back(i < figures
                                            ? problem.figure_constraints()[i].figure
                                            : problem.linear_constraints()[i - figures].name);
    // The drivers give no multipliers: optimum_sensitivity (optim/sensitivity.h).
    result.sensitivities.push_back(std::numeric_limits<double>::quiet_NaN());
  }
}

}  // namespace

std::string format_double(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

std::vector<double> constraint_values(const DesignProblem& problem, const Evaluation& e) {
  const std::size_t figures = problem.figure_constraints().size();
  const std::size_t m = problem.constraint_count();
  std::vector<double> values(m, 1.0);
  for (std::size_t i = 0; i < m; ++i) {
    const double c = i < e.constraints.size() ? e.constraints[i] : std::nan("");
    if (i < figures) {
      if (e.result.ok && std::isfinite(c)) values[i] = c;
      continue;
    }
    if (std::isfinite(c)) {
      values[i] = c;
      continue;
    }
    const LinearConstraint& lc = problem.linear_constraints()[i - figures];
    double ax = 0.0;
    for (std::size_t j = 0; j < lc.a.size() && j < e.x.size(); ++j) ax += lc.a[j] * e.x[j];
    const double v = (ax - lc.b) / lc.scale;
    if (std::isfinite(v)) values[i] = v;
  }
  return values;
}

std::vector<double> clipped(const DesignProblem& problem, const std::vector<double>& x) {
  const auto lo = problem.lower();
  const auto hi = problem.upper();
  std::vector<double> y(x);
  for (std::size_t j = 0; j < y.size(); ++j) y[j] = std::clamp(y[j], lo[j], hi[j]);
  return y;
}

void check_problem(const DesignProblem& problem) {
  if (problem.dimension() == 0) throw std::invalid_argument("design problem has no variables");
  const auto lo = problem.lower();
  const auto hi = problem.upper();
  for (std::size_t j = 0; j < problem.dimension(); ++j) {
    if (!(std::isfinite(lo[j]) && std::isfinite(hi[j]) && lo[j] < hi[j])) {
      throw std::invalid_argument("design variable " + problem.variables()[j].key + ": bounds [" +
                                  format_double(lo[j]) + ", " + format_double(hi[j]) +
                                  "] must be finite with lower < upper");
    }
  }
}

double reference_objective(Tracker& tracker, const DriverOptions& options, std::string& note) {
  if (options.reference_objective != 0.0) return options.reference_objective;
  DesignProblem& problem = tracker.problem();
  const Evaluation e = tracker.evaluate_only(clipped(problem, problem.initial()));
  if (e.result.ok && std::isfinite(e.objective) && e.objective != 0.0) return e.objective;
  note = "; the initial design gave no usable reference objective (" +
         (e.result.ok ? std::string("objective ") + format_double(e.objective)
                      : "failed: " + e.result.reason) +
         "), reference 1 used";
  return 1.0;
}

std::string interruption_text(OptimiserStatus reason) {
  if (reason == OptimiserStatus::max_time) return "time limit reached";
  if (reason == OptimiserStatus::max_evaluations) return "evaluation budget used";
  return "stopped on request";
}

std::string driver_name(const DriverOptions& options) {
  if (options.algorithm == Algorithm::ceres) return "ceres";
  if (options.algorithm == Algorithm::ln_neldermead) return "nlopt:AUGLAG+LN_NELDERMEAD";
  return std::string("nlopt:") + to_string(options.algorithm);
}

RunOutcome run_one(DesignProblem& problem, const DriverOptions& options,
                   const std::vector<double>& start, const std::function<bool()>& stop,
                   Deadline deadline) {
  const auto t0 = Clock::now();
  const int simulations0 = problem.simulations();
  Tracker tracker(problem, clipped(problem, start), stop, deadline, options.max_evaluations);
  OptimiserResult result;
  result.driver = driver_name(options);
  if (tracker.interrupted()) {
    result.status = *tracker.interruption();
    result.message = "not started: " + interruption_text(result.status);
  } else if (options.algorithm == Algorithm::ceres) {
    run_ceres(options, tracker, result);
  } else {
    run_nlopt(options, tracker, result);
  }
  std::optional<OptimiserStatus> cut_short;
  if (result.status == OptimiserStatus::forced_stop || result.status == OptimiserStatus::max_time) {
    cut_short = result.status;
  }
  fill_best(problem, tracker, result);
  result.evaluations = static_cast<int>(tracker.visited().size());
  result.simulations = problem.simulations() - simulations0;
  result.wall_time_s = seconds_between(t0, Clock::now());
  return {std::move(result), tracker.visited(), cut_short};
}

Deadline deadline_of(const DriverOptions& options, Clock::time_point t0) {
  if (options.max_time_s <= 0.0) return std::nullopt;
  return t0 + std::chrono::duration_cast<Clock::duration>(
                  std::chrono::duration<double>(options.max_time_s));
}

}  // namespace driver_detail

using driver_detail::Clock;
using driver_detail::format_double;
using driver_detail::invalid_option;

const char* to_string(Algorithm algorithm) {
  switch (algorithm) {
    case Algorithm::ln_cobyla:
      return "LN_COBYLA";
    case Algorithm::ln_bobyqa:
      return "LN_BOBYQA";
    case Algorithm::ln_sbplx:
      return "LN_SBPLX";
    case Algorithm::ln_neldermead:
      return "LN_NELDERMEAD";
    case Algorithm::gn_orig_direct_l:
      return "GN_ORIG_DIRECT_L";
    case Algorithm::gn_isres:
      return "GN_ISRES";
    case Algorithm::ceres:
      return "ceres";
  }
  return "unknown";
}

std::optional<Algorithm> parse_algorithm(std::string_view text) {
  return value_named<Algorithm>(text, driver_algorithms());
}

// A function-local static: safe to use during static initialisation (e.g. by a
// benchmark registered at namespace scope).
const std::vector<Algorithm>& driver_algorithms() {
  static const std::vector<Algorithm> algorithms = {
      Algorithm::ln_cobyla,     Algorithm::ln_bobyqa,        Algorithm::ln_sbplx,
      Algorithm::ln_neldermead, Algorithm::gn_orig_direct_l, Algorithm::gn_isres,
      Algorithm::ceres};
  return algorithms;
}

void DriverOptions::validate() const {
  if (!(initial_step > 0.0 && initial_step <= 1.0)) {
    invalid_option("initial_step", format_double(initial_step), "in (0, 1]");
  }
  if (!(xtol_rel > 0.0 && std::isfinite(xtol_rel))) {
    invalid_option("xtol_rel", format_double(xtol_rel), "> 0");
  }
  if (!(ftol_rel > 0.0 && std::isfinite(ftol_rel))) {
    invalid_option("ftol_rel", format_double(ftol_rel), "> 0");
  }
  if (max_evaluations < 1) {
    invalid_option("max_evaluations", std::to_string(max_evaluations), ">= 1");
  }
  if (!(max_time_s >= 0.0 && std::isfinite(max_time_s))) {
    invalid_option("max_time_s", format_double(max_time_s), ">= 0 (0: no limit)");
  }
  if (starts < 1) invalid_option("starts", std::to_string(starts), ">= 1");
  if (jobs < 1) invalid_option("jobs", std::to_string(jobs), ">= 1");
  if (!(ceres_relative_step > 0.0 && ceres_relative_step < 0.5)) {
    invalid_option("ceres_relative_step", format_double(ceres_relative_step), "in (0, 0.5)");
  }
  if (!(penalty_weight > 0.0 && std::isfinite(penalty_weight))) {
    invalid_option("penalty_weight", format_double(penalty_weight), "> 0");
  }
  if (!std::isfinite(reference_objective)) {
    invalid_option("reference_objective", format_double(reference_objective),
                   "finite (0: the initial design's objective)");
  }
}

OptimiserResult run_driver(DesignProblem& problem, const DriverOptions& options,
                           const std::vector<double>& start, const std::function<bool()>& stop) {
  options.validate();
  driver_detail::check_problem(problem);
  if (start.size() != problem.dimension()) {
    throw std::invalid_argument("run_driver: start has " + std::to_string(start.size()) +
                                " values, the problem " + std::to_string(problem.dimension()) +
                                " variables");
  }
  return driver_detail::run_one(problem, options, start, stop,
                                driver_detail::deadline_of(options, Clock::now()))
      .result;
}

}  // namespace pistonopt
