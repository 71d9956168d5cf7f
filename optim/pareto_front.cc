#include "optim/pareto_front.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "model/number_format.h"
#include "optim/driver_library.h"
#include "optim/names.h"
#include "optim/pareto.h"
#include "optim/pareto_internal.h"

namespace pistonopt {
namespace pareto_detail {

std::optional<double> second_figure(const ParetoOptions& options, const Evaluation& e) {
  const auto it = e.result.figures.find(options.figure);
  if (!e.result.ok || it == e.result.figures.end() || !std::isfinite(it->second)) {
    return std::nullopt;
  }
  return it->second;
}

}  // namespace pareto_detail

namespace {

using pareto_detail::second_figure;

// A solve's optimum as the problem sees it: its objective is the first figure,
// its index the problem's (a solve's own objective may be another figure).
void as_problem_sees_it(DesignProblem& problem, std::vector<EpsilonSolve>& solves) {
  for (auto& s : solves) {
    if (s.best) s.best = problem.evaluate(s.best->x);
  }
}

}  // namespace

const char* to_string(ParetoMethod method) {
  switch (method) {
    case ParetoMethod::epsilon:
      return "epsilon";
    case ParetoMethod::nsga2:
      return "nsga2";
  }
  return "unknown";
}

std::optional<ParetoMethod> parse_pareto_method(std::string_view text) {
  return value_named<ParetoMethod>(text, pareto_methods());
}

const std::vector<ParetoMethod>& pareto_methods() {
  static const std::vector<ParetoMethod> methods = {ParetoMethod::epsilon, ParetoMethod::nsga2};
  return methods;
}

const char* to_string(SolveStatus status) {
  switch (status) {
    case SolveStatus::not_run:
      return "not_run";
    case SolveStatus::converged:
      return "converged";
    case SolveStatus::max_evaluations:
      return "max_evaluations";
    case SolveStatus::max_time:
      return "max_time";
    case SolveStatus::roundoff_limited:
      return "roundoff_limited";
    case SolveStatus::forced_stop:
      return "forced_stop";
    case SolveStatus::failure:
      return "failure";
    case SolveStatus::no_feasible_point:
      return "no_feasible_point";
    case SolveStatus::failed:
      return "failed";
  }
  return "unknown";
}

SolveStatus solve_status(OptimiserStatus status) {
  switch (status) {
    case OptimiserStatus::not_run:
      return SolveStatus::not_run;
    case OptimiserStatus::converged:
      return SolveStatus::converged;
    case OptimiserStatus::max_evaluations:
      return SolveStatus::max_evaluations;
    case OptimiserStatus::max_time:
      return SolveStatus::max_time;
    case OptimiserStatus::roundoff_limited:
      return SolveStatus::roundoff_limited;
    case OptimiserStatus::forced_stop:
      return SolveStatus::forced_stop;
    case OptimiserStatus::failure:
      return SolveStatus::failure;
    case OptimiserStatus::no_feasible_point:
      return SolveStatus::no_feasible_point;
  }
  return SolveStatus::failure;
}

void ParetoOptions::validate() const {
  if (figure.empty()) throw std::invalid_argument("figure must name a summary figure");
  if (points < 0 || points > 1000) {
    throw std::invalid_argument("points = " + std::to_string(points) + " must be in [0, 1000]");
  }
  if (max_evaluations < 0) {
    throw std::invalid_argument("max_evaluations = " + std::to_string(max_evaluations) +
                                " must be >= 0 (0: no limit)");
  }
  if (gaps_per_round < 1 || gaps_per_round > 1000) {
    throw std::invalid_argument("gaps_per_round = " + std::to_string(gaps_per_round) +
                                " must be in [1, 1000]");
  }
  if (population < 8 || population % 4 != 0 || population > 100000) {
    throw std::invalid_argument("population = " + std::to_string(population) +
                                " must be a multiple of 4 in [8, 100000] (NSGA-II pairs parents "
                                "by tournaments of 4)");
  }
  if (generations < 1 || generations > 100000) {
    throw std::invalid_argument("generations = " + std::to_string(generations) +
                                " must be in [1, 100000]");
  }
  if (jobs < 1 || jobs > 4096) {
    throw std::invalid_argument("jobs = " + std::to_string(jobs) + " must be in [1, 4096]");
  }
  if (!reference.empty()) {
    if (reference.size() != 2) {
      throw std::invalid_argument("reference must have 2 values (first and second figure), not " +
                                  std::to_string(reference.size()));
    }
    for (const double r : reference) {
      if (!std::isfinite(r)) throw std::invalid_argument("reference values must be finite");
    }
  }
}

double second_objective(const ParetoOptions& options, const Evaluation& e) {
  const std::optional<double> s = second_figure(options, e);
  if (!s) return std::numeric_limits<double>::infinity();
  return options.maximise ? -*s : *s;
}

std::vector<Evaluation> feasible_front(const std::vector<Evaluation>& evaluations,
                                       const ParetoOptions& options) {
  struct Candidate {
    double first, second;
    const Evaluation* e;
  };
  std::vector<Candidate> candidates;
  for (const auto& e : evaluations) {
    if (!e.feasible || !std::isfinite(e.objective)) continue;
    const std::optional<double> s = second_figure(options, e);
    if (s) candidates.push_back({e.objective, options.maximise ? -*s : *s, &e});
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    return std::tie(a.first, a.second, a.e->x) < std::tie(b.first, b.second, b.e->x);
  });
  const auto same = [](const Candidate& a, const Candidate& b) {
    return a.first == b.first && a.second == b.second;
  };
  candidates.erase(std::unique(candidates.begin(), candidates.end(), same), candidates.end());
  std::vector<std::vector<double>> points;
  for (const auto& c : candidates) points.push_back({c.first, c.second});
  std::vector<std::size_t> kept = non_dominated(points);
  std::sort(kept.begin(), kept.end());
  std::vector<Evaluation> front;
  for (const std::size_t i : kept) front.push_back(*candidates[i].e);
  return front;
}

double hypervolume_2d(const std::vector<std::vector<double>>& points,
                      const std::vector<double>& ref) {
  if (ref.size() != 2) throw std::invalid_argument("hypervolume_2d: the reference needs 2 values");
  std::vector<std::array<double, 2>> inside;
  for (const auto& p : points) {
    if (p.size() != 2) throw std::invalid_argument("hypervolume_2d: points need 2 values");
    if (p[0] < ref[0] && p[1] < ref[1]) inside.push_back({p[0], p[1]});
  }
  if (inside.empty()) return 0.0;
  return driver_library().hypervolume(inside, {ref[0], ref[1]});
}

std::vector<double> default_reference(const std::vector<std::vector<double>>& points) {
  std::vector<double> ref(2, 0.0);
  for (int j = 0; j < 2; ++j) {
    double lo = std::numeric_limits<double>::infinity();
    double hi = -lo;
    for (const auto& p : points) {
      lo = std::min(lo, p[static_cast<std::size_t>(j)]);
      hi = std::max(hi, p[static_cast<std::size_t>(j)]);
    }
    if (points.empty()) {
      lo = hi = 0.0;
    }
    double margin = 0.1 * (hi - lo);
    if (!(margin > 0.0)) margin = hi != 0.0 ? 0.1 * std::abs(hi) : 1.0;
    ref[static_cast<std::size_t>(j)] = hi + margin;
  }
  return ref;
}

ParetoFront compute_pareto_front(DesignProblem& problem, const ParetoOptions& options,
                                 const DriverOptions& local, const ParetoRunHooks& hooks) {
  options.validate();
  local.validate();
  ParetoFront out;
  out.method = options.method;
  if (options.method == ParetoMethod::nsga2) {
    pareto_detail::run_nsga2(problem, options, hooks, out);
  } else {
    pareto_detail::run_epsilon(problem, options, local, hooks, out);
    as_problem_sees_it(problem, out.solves);
  }
  out.front = feasible_front(problem.evaluations(), options);
  std::vector<std::vector<double>> points;
  for (const auto& e : out.front) {
    out.first.push_back(e.objective);
    out.second.push_back(*second_figure(options, e));
    points.push_back({e.objective, second_objective(options, e)});
  }
  if (!points.empty()) out.knee = knee_point(points);
  if (points.size() == 1 && out.note.empty()) {
    out.note =
        "the front is a single design, the best in both figures within this design "
        "space: nothing is traded";
  }
  if (!options.reference.empty()) {
    out.reference = {options.reference[0],
                     options.maximise ? -options.reference[1] : options.reference[1]};
  } else {
    out.reference = default_reference(points);
  }
  out.hypervolume = hypervolume_2d(points, out.reference);
  const auto outside = std::count_if(points.begin(), points.end(), [&out](const auto& p) {
    return p[0] > out.reference[0] || p[1] > out.reference[1];
  });
  if (outside > 0) {
    out.warnings.push_back(std::to_string(outside) + " of the " + std::to_string(points.size()) +
                           " front designs are worse than the hypervolume reference (" +
                           shortest(out.reference[0]) + ", " +
                           shortest(options.maximise ? -out.reference[1] : out.reference[1]) +
                           ") in a figure and add nothing to the hypervolume");
  }
  return out;
}

}  // namespace pistonopt
