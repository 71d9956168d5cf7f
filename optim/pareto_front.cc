#include "optim/pareto_front.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <mutex>
#include <pagmo/algorithms/nsga2.hpp>
#include <pagmo/bfe.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/utils/hypervolume.hpp>
#include <stdexcept>
#include <thread>
#include <utility>

#include "model/number_format.h"
#include "optim/parallel.h"
#include "optim/pareto.h"

namespace pistonopt {
namespace {

using Clock = std::chrono::steady_clock;

std::string short_number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g", value);
  return buffer;
}

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// The second figure of an evaluation, if it has a finite one.
std::optional<double> second_figure(const ParetoOptions& options, const Evaluation& e) {
  const auto it = e.result.figures.find(options.figure);
  if (!e.result.ok || it == e.result.figures.end() || !std::isfinite(it->second)) {
    return std::nullopt;
  }
  return it->second;
}

// The name of the derived figure the least-second anchor minimises.
constexpr const char* kSecondMinimised = "pareto:second_minimised";

// A problem evaluating through `parent` (its cache, observer and history) with
// its own objective and constraints.
DesignProblem child_problem(DesignProblem& parent, const ParetoOptions& options,
                            std::string objective, std::vector<FigureConstraint> constraints) {
  std::vector<FigureConstraint> all = parent.figure_constraints();
  all.insert(all.end(), constraints.begin(), constraints.end());
  const double sign = options.maximise ? -1.0 : 1.0;
  const std::string figure = options.figure;
  return DesignProblem(
      parent.variables(), std::move(objective), std::move(all), parent.linear_constraints(),
      [&parent, figure, sign](const std::vector<double>& x) {
        EvaluatorResult r = parent.evaluate(x).result;
        const auto it = r.figures.find(figure);
        if (it != r.figures.end()) r.figures[kSecondMinimised] = sign * it->second;
        return r;
      },
      parent.feasibility_tolerance());
}

EpsilonSolve run_solve(DesignProblem& sub, const DriverOptions& driver,
                       const std::vector<double>& start, const std::function<bool()>& stop,
                       EpsilonSolve solve, bool multistart) {
  const auto begin = Clock::now();
  try {
    OptimiserResult r;
    if (multistart) {
      r = run_multistart(sub, driver, stop);
    } else {
      r = run_driver(sub, driver, start, stop);
    }
    solve.status = solve_status(r.status);
    solve.message = r.message;
    solve.best = r.best;
    solve.evaluations = r.evaluations;
    solve.simulations = r.simulations;
    if (!r.best && solve.status == SolveStatus::converged) {
      solve.status = SolveStatus::no_feasible_point;
    }
  } catch (const std::exception& e) {
    solve.status = SolveStatus::failed;
    solve.message = e.what();
  }
  solve.wall_time_s = seconds_since(begin);
  return solve;
}

// ---- NSGA-II through pagmo ----

// Penalised objectives: a feasible design keeps its two objectives; any other
// gets kInfeasible * (1 + total violation) in both, so every feasible design
// dominates every infeasible one and less violation dominates more (a failed
// simulation counts 1000 limits' worth).
constexpr double kInfeasible = 1e20;
constexpr double kFailedViolation = 1e3;

std::vector<double> penalised(const ParetoOptions& options, const Evaluation& e, double tolerance) {
  const std::optional<double> second = second_figure(options, e);
  if (e.feasible && second) {
    return {e.objective, options.maximise ? -*second : *second};
  }
  double violation = (e.result.ok && second) ? 0.0 : kFailedViolation;
  for (const double c : e.constraints) {
    if (c > tolerance && std::isfinite(c)) violation += c;
  }
  const double f = kInfeasible * (1.0 + violation);
  return {f, f};
}

struct NsgaProblem {
  DesignProblem* problem = nullptr;
  const ParetoOptions* options = nullptr;

  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    return penalised(*options, problem->evaluate(x), problem->feasibility_tolerance());
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {problem->lower(), problem->upper()};
  }
  pagmo::vector_double::size_type get_nobj() const { return 2; }
  std::string get_name() const { return "pistonopt design problem"; }
};

// Batch evaluation on `jobs` threads of our own (not TBB's pool), so --jobs
// means what it says; the values do not depend on the thread that computes them.
struct JobsBfe {
  int jobs = 1;
  pagmo::vector_double operator()(const pagmo::problem& p, const pagmo::vector_double& dvs) const {
    const NsgaProblem* udp = p.extract<NsgaProblem>();
    if (udp == nullptr) throw std::invalid_argument("JobsBfe: not a pistonopt problem");
    const std::size_t dim = p.get_nx();
    const int n = static_cast<int>(dvs.size() / dim);
    pagmo::vector_double out(static_cast<std::size_t>(n) * 2);
    parallel_for(n, jobs, [&](int i) {
      const auto first = dvs.begin() + static_cast<std::ptrdiff_t>(i * dim);
      const pagmo::vector_double f =
          udp->fitness(pagmo::vector_double(first, first + static_cast<std::ptrdiff_t>(dim)));
      out[static_cast<std::size_t>(2 * i)] = f[0];
      out[static_cast<std::size_t>(2 * i + 1)] = f[1];
    });
    return out;
  }
  std::string get_name() const { return "pistonopt threads"; }
};

// The members of a population as the problem's (cached) evaluations.
std::vector<Evaluation> population_designs(DesignProblem& problem,
                                           const pagmo::population& population) {
  std::vector<Evaluation> designs;
  for (const auto& x : population.get_x()) designs.push_back(problem.evaluate(x));
  return designs;
}

void run_nsga2(DesignProblem& problem, const ParetoOptions& options, const ParetoRunHooks& hooks,
               ParetoFront& out) {
  NsgaProblem udp;
  udp.problem = &problem;
  udp.options = &options;
  const pagmo::problem prob{udp};
  const pagmo::bfe batch{JobsBfe{options.jobs}};
  const double dim = static_cast<double>(problem.dimension());
  // Deb's usual settings: crossover 0.9 with index 20, one mutated variable per
  // design on average with index 20.
  pagmo::nsga2 algorithm(1u, 0.9, 20.0, 1.0 / dim, 20.0, options.seed);
  algorithm.set_bfe(batch);
  pagmo::population population(
      prob, batch, static_cast<pagmo::population::size_type>(options.population), options.seed);
  // The baseline design replaces the first random one, so the front is at least
  // as good as the starting design.
  const std::vector<double> initial = problem.initial();
  population.set_xf(0, initial, udp.fitness(initial));
  out.candidates = population_designs(problem, population);
  for (int g = 0; g < options.generations; ++g) {
    if (hooks.stop && hooks.stop()) {
      out.stopped = true;
      break;
    }
    population = algorithm.evolve(population);
    out.generations = g + 1;
    out.candidates = population_designs(problem, population);
    if (hooks.progress) {
      const auto front = feasible_front(out.candidates, options);
      hooks.progress("generation " + std::to_string(g + 1) + "/" +
                     std::to_string(options.generations) + ": " +
                     std::to_string(problem.simulations()) + " simulations, " +
                     std::to_string(front.size()) + " non-dominated feasible designs");
    }
  }
}

// ---- epsilon-constraint ----

void run_epsilon(DesignProblem& problem, const ParetoOptions& options, const DriverOptions& local,
                 const ParetoRunHooks& hooks, ParetoFront& out) {
  const double sign = options.maximise ? -1.0 : 1.0;
  const std::string& first = problem.objective_figure();
  DriverOptions single = local;
  single.starts = 1;
  single.jobs = 1;

  // Round 0: the two anchors, in parallel. What they evaluated (not the whole
  // problem's cache, which a resumed run preloads with later designs) decides
  // the lower end of the ladder, so a resumed run retraces the same solves.
  EpsilonSolve least_first, least_second;
  std::vector<Evaluation> anchor_designs;
  {
    DesignProblem first_problem = child_problem(problem, options, first, {});
    DesignProblem second_problem = child_problem(problem, options, kSecondMinimised, {});
    EpsilonSolve a;
    a.name = "least " + first;
    a.epsilon = std::numeric_limits<double>::quiet_NaN();
    EpsilonSolve b;
    b.name = std::string(options.maximise ? "most " : "least ") + options.figure;
    b.epsilon = std::numeric_limits<double>::quiet_NaN();
    parallel_for(2, options.jobs, [&](int i) {
      DriverOptions d = local;
      d.jobs = 1;
      if (i == 0) {
        least_first = run_solve(first_problem, d, problem.initial(), hooks.stop, a, true);
      } else {
        least_second = run_solve(second_problem, d, problem.initial(), hooks.stop, b, true);
      }
    });
    for (DesignProblem* p : {&first_problem, &second_problem}) {
      for (const auto& e : p->evaluations()) anchor_designs.push_back(problem.evaluate(e.x));
    }
  }
  out.solves.push_back(least_first);
  out.solves.push_back(least_second);
  if (hooks.progress) {
    for (const auto& s : out.solves) {
      hooks.progress(s.name + ": " + to_string(s.status) + ", " + std::to_string(s.simulations) +
                     " simulations");
    }
  }
  if (!least_first.best) {
    out.note = "the least-" + first + " solve found no feasible design (" +
               to_string(least_first.status) +
               (least_first.message.empty() ? "" : ": " + least_first.message) + ")";
    return;
  }
  const std::optional<double> top = second_figure(options, *least_first.best);
  if (!top) {
    out.note = "the least-" + first + " design has no " + options.figure;
    return;
  }
  const double upper = sign * *top;  // minimised form

  // The least second value over every feasible design seen, and the least first
  // value among its ties: the start of the tightest level.
  double lower = upper;
  std::vector<double> tight_start = least_first.best->x;
  double tight_first = least_first.best->objective;
  for (const auto& e : anchor_designs) {
    if (!e.feasible) continue;
    const std::optional<double> s = second_figure(options, e);
    if (!s) continue;
    const double g = sign * *s;
    if (g < lower || (g == lower && e.objective < tight_first)) {
      lower = g;
      tight_first = e.objective;
      tight_start = e.x;
    }
  }
  if (!(lower < upper)) {
    out.note = "degenerate front: the least-" + first + " design also has the " +
               (options.maximise ? "most " : "least ") + options.figure +
               " found, so nothing is traded in this design space";
    return;
  }
  double floor = 0.0;
  if (lower >= 0.0 && upper > 0.0) {
    floor = options.floor > 0.0 ? options.floor : 1e-4 * upper;
    if (!(floor < upper) || floor <= lower) floor = 0.0;  // not needed / not usable
  }
  const std::vector<double> levels =
      epsilon_ladder(upper, lower, options.points, floor, options.spacing);
  const int n = static_cast<int>(levels.size());

  std::vector<EpsilonSolve> solved(static_cast<std::size_t>(n) + 1);
  std::vector<bool> done(static_cast<std::size_t>(n) + 1, false);
  // One level's worth of violation: |eps|, or for a zero level the floor (else
  // a ladder step).
  auto level_scale = [&](int k) {
    const double eps = levels[static_cast<std::size_t>(k - 1)];
    return eps != 0.0 ? std::abs(eps) : (floor > 0.0 ? floor : (upper - lower) / n);
  };
  // Minimise the first figure subject to (minimised) second <= eps.
  auto solve_bound = [&](double eps, double scale, const std::string& label,
                         const std::vector<double>& start, int round) {
    FigureConstraint c;
    c.figure = options.figure;
    c.upper = !options.maximise;
    c.limit = sign * eps;
    c.scale = scale;
    c.reason = "epsilon " + label;
    DesignProblem sub = child_problem(problem, options, first, {c});
    EpsilonSolve s;
    s.name = label + ": " + options.figure + (options.maximise ? " >= " : " <= ") +
             short_number(sign * eps);
    s.epsilon = sign * eps;
    s.round = round;
    return run_solve(sub, single, start, hooks.stop, s, false);
  };
  auto solve_level = [&](int k, const std::vector<double>& start, int round) {
    return solve_bound(levels[static_cast<std::size_t>(k - 1)], level_scale(k),
                       "eps " + std::to_string(k), start, round);
  };
  // The start of level k: the optimum of the nearest solved tighter level
  // (feasible for level k), else the tightest design seen.
  auto start_for = [&](int k) {
    for (int j = k + 1; j <= n; ++j) {
      if (done[static_cast<std::size_t>(j)] && solved[static_cast<std::size_t>(j)].best) {
        return solved[static_cast<std::size_t>(j)].best->x;
      }
    }
    return tight_start;
  };
  auto report = [&](const EpsilonSolve& s) {
    if (!hooks.progress) return;
    std::string line = s.name + ": " + to_string(s.status);
    if (!s.message.empty() && !s.best) line += " (" + s.message + ")";
    if (s.best) {
      line += ", " + first + " " + short_number(s.best->objective);
      if (const auto v = second_figure(options, *s.best)) {
        line += ", " + options.figure + " " + short_number(*v);
      }
    }
    hooks.progress(line + ", " + std::to_string(s.simulations) + " simulations");
  };

  // The looser neighbour of level k: the optimum of the nearest solved looser
  // level, else the least-first design (level 0).
  auto looser_start = [&](int k) {
    for (int j = k - 1; j >= 1; --j) {
      if (done[static_cast<std::size_t>(j)] && solved[static_cast<std::size_t>(j)].best) {
        return solved[static_cast<std::size_t>(j)].best->x;
      }
    }
    return least_first.best->x;
  };
  // Solves the levels ks, each from both its solved neighbours -- the tighter
  // one's optimum (feasible for it) and the looser one's (often in another
  // basin) -- keeping the better optimum (the tighter start on a tie); every
  // solve of the round in parallel.
  auto solve_levels = [&](const std::vector<int>& ks, int round_number) {
    std::vector<std::pair<int, std::vector<double>>> tasks;
    for (const int k : ks) {
      tasks.emplace_back(k, start_for(k));
      std::vector<double> other = looser_start(k);
      if (other != tasks.back().second) tasks.emplace_back(k, std::move(other));
    }
    std::vector<EpsilonSolve> results(tasks.size());
    parallel_for(static_cast<int>(tasks.size()), options.jobs, [&](int i) {
      const auto& [k, start] = tasks[static_cast<std::size_t>(i)];
      results[static_cast<std::size_t>(i)] = solve_level(k, start, round_number);
    });
    for (const int k : ks) {
      EpsilonSolve merged;
      bool first_one = true;
      int evaluations = 0, simulations = 0;
      double wall = 0.0;
      for (std::size_t i = 0; i < tasks.size(); ++i) {
        if (tasks[i].first != k) continue;
        const EpsilonSolve& r = results[i];
        evaluations += r.evaluations;
        simulations += r.simulations;
        wall += r.wall_time_s;
        const bool better = r.best && (!merged.best || r.best->objective < merged.best->objective);
        if (first_one || better) merged = r;
        first_one = false;
      }
      merged.evaluations = evaluations;
      merged.simulations = simulations;
      merged.wall_time_s = wall;
      solved[static_cast<std::size_t>(k)] = merged;
      done[static_cast<std::size_t>(k)] = true;
      report(merged);
    }
  };

  // Round 1: the tightest level; then the bisection rounds of levels 1 .. n-1.
  solve_levels({n}, 1);
  int round = 2;
  for (const std::vector<int>& levels_of_round : bisection_rounds(n)) {
    if (hooks.stop && hooks.stop()) {
      out.stopped = true;
      break;
    }
    solve_levels(levels_of_round, round);
    ++round;
  }

  // Repair rounds: a local solve can stop in a poorer basin than another
  // solve's optimum that also meets its bound (the feasible set of a level is
  // not convex in general). Such a level is solved again from the best of those
  // optima; at most two rounds, each depending only on the solves' results.
  // (The least-second anchor's own objective is the second figure: compare it as
  // the problem sees it.)
  std::optional<Evaluation> second_anchor;
  if (least_second.best) second_anchor = problem.evaluate(least_second.best->x);
  for (int repair = 0; repair < 2 && !(hooks.stop && hooks.stop()); ++repair) {
    std::vector<int> redo;
    std::vector<std::vector<double>> starts;
    for (int k = 1; k <= n; ++k) {
      const EpsilonSolve& mine = solved[static_cast<std::size_t>(k)];
      if (!done[static_cast<std::size_t>(k)]) continue;
      const double own = mine.best ? mine.best->objective : std::numeric_limits<double>::infinity();
      const Evaluation* better = nullptr;
      const auto consider = [&](const std::optional<Evaluation>& other) {
        if (!other) return;
        const std::optional<double> v = second_figure(options, *other);
        if (!v) return;
        const double c = (sign * *v - levels[static_cast<std::size_t>(k - 1)]) / level_scale(k);
        if (c > problem.feasibility_tolerance()) return;
        if (other->objective < own - 1e-9 * std::abs(own) &&
            (better == nullptr || other->objective < better->objective)) {
          better = &*other;
        }
      };
      for (int j = 1; j <= n; ++j) {
        if (j != k && done[static_cast<std::size_t>(j)])
          consider(solved[static_cast<std::size_t>(j)].best);
      }
      consider(second_anchor);
      if (better != nullptr) {
        redo.push_back(k);
        starts.push_back(better->x);
      }
    }
    if (redo.empty()) break;
    std::vector<EpsilonSolve> again(redo.size());
    parallel_for(static_cast<int>(redo.size()), options.jobs, [&](int i) {
      again[static_cast<std::size_t>(i)] = solve_level(redo[static_cast<std::size_t>(i)],
                                                       starts[static_cast<std::size_t>(i)], round);
    });
    for (std::size_t i = 0; i < redo.size(); ++i) {
      EpsilonSolve& old_solve = solved[static_cast<std::size_t>(redo[i])];
      EpsilonSolve& new_solve = again[i];
      new_solve.name += " (restarted)";
      new_solve.evaluations += old_solve.evaluations;
      new_solve.simulations += old_solve.simulations;
      new_solve.wall_time_s += old_solve.wall_time_s;
      new_solve.restarts = old_solve.restarts + 1;
      old_solve = new_solve;
      report(old_solve);
    }
    ++round;
  }
  for (int k = 1; k <= n; ++k) {
    if (done[static_cast<std::size_t>(k)])
      out.solves.push_back(solved[static_cast<std::size_t>(k)]);
  }

  // Refinement: a ladder fixed in advance can leave gaps -- levels whose optima
  // coincide (a stretch of the ladder with no front in it, e.g. when the
  // least-first anchor was a local optimum) and long stretches between two
  // optima. Each refinement solves one more bound, in the middle (geometric for
  // a log ladder) of the largest gap between neighbouring front designs in
  // objectives normalised to the front's ranges, from both neighbours.
  const bool log_ladder =
      levels.size() >= 2 && levels[0] > 0.0 && levels[1] > 0.0 &&
      std::abs(levels[0] / levels[1] - upper / levels[0]) < 1e-9 * (upper / levels[0]);
  for (int r = 0; r < options.refine && !(hooks.stop && hooks.stop()); ++r) {
    std::vector<Evaluation> optima;
    for (const auto& solve : out.solves) {
      if (solve.best) optima.push_back(problem.evaluate(solve.best->x));
    }
    const std::vector<Evaluation> front = feasible_front(optima, options);
    if (front.size() < 2) break;
    std::vector<double> f1, f2;
    for (const auto& e : front) {
      f1.push_back(e.objective);
      f2.push_back(second_objective(options, e));
    }
    const double range1 = f1.back() - f1.front();
    const double range2 = f2.front() - f2.back();
    if (!(range1 > 0.0) || !(range2 > 0.0)) break;
    std::size_t gap = 0;
    double widest = 0.0;
    for (std::size_t i = 0; i + 1 < front.size(); ++i) {
      const double d = std::hypot((f1[i + 1] - f1[i]) / range1, (f2[i] - f2[i + 1]) / range2);
      if (d > widest) {
        widest = d;
        gap = i;
      }
    }
    if (widest < 1e-3) break;
    const double hi = f2[gap];
    const double lo = f2[gap + 1];
    const double eps = log_ladder && lo > 0.0 ? std::sqrt(hi * lo) : 0.5 * (hi + lo);
    const double scale = eps != 0.0 ? std::abs(eps) : (floor > 0.0 ? floor : range2);
    const std::string label = "refine " + std::to_string(r + 1);
    std::vector<EpsilonSolve> results(2);
    const std::vector<std::vector<double>> starts = {front[gap + 1].x, front[gap].x};
    parallel_for(2, options.jobs, [&](int i) {
      results[static_cast<std::size_t>(i)] =
          solve_bound(eps, scale, label, starts[static_cast<std::size_t>(i)], round);
    });
    EpsilonSolve merged = results[0];
    if (results[1].best && (!merged.best || results[1].best->objective < merged.best->objective)) {
      merged = results[1];
    }
    merged.evaluations = results[0].evaluations + results[1].evaluations;
    merged.simulations = results[0].simulations + results[1].simulations;
    merged.wall_time_s = results[0].wall_time_s + results[1].wall_time_s;
    report(merged);
    out.solves.push_back(merged);
    ++round;
  }
  if (hooks.stop && hooks.stop()) out.stopped = true;
}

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
  for (const ParetoMethod method : pareto_methods()) {
    if (text == to_string(method)) return method;
  }
  return std::nullopt;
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
  if (spacing != "auto" && spacing != "log" && spacing != "linear") {
    throw std::invalid_argument("spacing \"" + spacing +
                                "\" is not known; one of: auto, log, linear");
  }
  if (refine < 0 || refine > 1000) {
    throw std::invalid_argument("refine = " + std::to_string(refine) + " must be in [0, 1000]");
  }
  if (points < 1 || points > 1000) {
    throw std::invalid_argument("points = " + std::to_string(points) + " must be in [1, 1000]");
  }
  if (!(floor >= 0.0) || !std::isfinite(floor)) {
    throw std::invalid_argument("floor = " + shortest(floor) + " must be a finite number >= 0");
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
  std::vector<Evaluation> candidates;
  std::vector<std::vector<double>> points;
  std::map<std::pair<double, double>, bool> seen;
  for (const auto& e : evaluations) {
    if (!e.feasible || !std::isfinite(e.objective)) continue;
    const std::optional<double> s = second_figure(options, e);
    if (!s) continue;
    const double g = options.maximise ? -*s : *s;
    if (!seen.emplace(std::make_pair(e.objective, g), true).second) continue;  // a duplicate
    candidates.push_back(e);
    points.push_back({e.objective, g});
  }
  std::vector<Evaluation> front;
  for (const std::size_t i : non_dominated(points)) front.push_back(candidates[i]);
  std::stable_sort(front.begin(), front.end(), [](const Evaluation& a, const Evaluation& b) {
    return a.objective < b.objective;
  });
  return front;
}

double hypervolume_2d(const std::vector<std::vector<double>>& points,
                      const std::vector<double>& ref) {
  if (ref.size() != 2) throw std::invalid_argument("hypervolume_2d: the reference needs 2 values");
  std::vector<pagmo::vector_double> inside;
  for (const auto& p : points) {
    if (p.size() != 2) throw std::invalid_argument("hypervolume_2d: points need 2 values");
    if (p[0] < ref[0] && p[1] < ref[1]) inside.push_back(p);
  }
  if (inside.empty()) return 0.0;
  const pagmo::hypervolume hv(inside, true);
  return hv.compute(ref);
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

ParetoFront compute_pareto_front(DesignProblem& problem, const ParetoOptions& options,
                                 const DriverOptions& local, const ParetoRunHooks& hooks) {
  options.validate();
  local.validate();
  ParetoFront out;
  out.method = options.method;
  if (options.method == ParetoMethod::nsga2) {
    run_nsga2(problem, options, hooks, out);
  } else {
    run_epsilon(problem, options, local, hooks, out);
    as_problem_sees_it(problem, out.solves);
    // The least-second anchor only locates the lower end: the tightest level's
    // optimum replaces it (the anchor is no better in the second figure beyond
    // the feasibility tolerance, and worse in the first), unless that solve failed.
    const bool tightest_solved = out.solves.size() > 2 && out.solves.back().best;
    for (std::size_t i = 0; i < out.solves.size(); ++i) {
      if (i == 1 && tightest_solved) continue;
      if (out.solves[i].best) out.candidates.push_back(*out.solves[i].best);
    }
  }
  out.front = feasible_front(out.candidates, options);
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
  return out;
}

}  // namespace pistonopt
