// The epsilon-constraint method of optim/pareto_front.h: the two anchors, then
// rounds of bounds on the second figure, each in one of the widest gaps of the
// front of everything the run has evaluated so far.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "optim/parallel.h"
#include "optim/pareto_internal.h"

namespace pistonopt::pareto_detail {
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

// A solve and the designs it evaluated, in its order.
struct SolveRun {
  EpsilonSolve solve;
  std::vector<std::vector<double>> evaluated;
};

// One solve of `sub`: a multi-start (the anchors) or one local run from
// `start`; an exception is a failed solve.
SolveRun run_solve(DesignProblem& sub, const DriverOptions& driver,
                   const std::vector<double>& start, const std::function<bool()>& stop,
                   EpsilonSolve solve, bool multistart) {
  const auto begin = Clock::now();
  try {
    const OptimiserResult r =
        multistart ? run_multistart(sub, driver, stop) : run_driver(sub, driver, start, stop);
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
  SolveRun run{std::move(solve), {}};
  for (const auto& e : sub.evaluations()) run.evaluated.push_back(e.x);
  return run;
}

// A gap between two neighbouring designs of the archive's front.
struct Gap {
  double width = 0.0;                              // normalised distance of its ends
  Evaluation looser, tighter;                      // its ends: more and less of the second figure
  double looser_value = 0.0, tighter_value = 0.0;  // their (minimised) second objective
  double range = 0.0;                              // the front's range of the second objective
};

// The identity of a gap: the objectives of its two ends.
using GapKey = std::tuple<double, double, double, double>;

GapKey key_of(const Gap& gap) {
  return {gap.looser.objective, gap.looser_value, gap.tighter.objective, gap.tighter_value};
}

// One run of the epsilon-constraint method.
class EpsilonRun {
 public:
  EpsilonRun(DesignProblem& problem, const ParetoOptions& options, const DriverOptions& local,
             const ParetoRunHooks& hooks, ParetoFront& out)
      : problem_(problem),
        options_(options),
        local_(local),
        hooks_(hooks),
        out_(out),
        sign_(options.maximise ? -1.0 : 1.0),
        first_(problem.objective_figure()),
        single_(local) {
    single_.starts = 1;
    single_.jobs = 1;
  }

  void run() {
    solve_anchors();
    if (!has_front()) return;
    const int end_evaluations = evaluations_per_solve(1);
    if (end_evaluations < kLeastEvaluationsPerSolve) return;
    solve_least_second_end(end_evaluations);
    int solved = 0;
    int round = 2;
    while (solved < options_.points) {
      if (stop_requested()) {
        out_.stopped = true;
        return;
      }
      const int wanted = std::min(options_.gaps_per_round, options_.points - solved);
      const std::vector<Gap> gaps = widest_gaps(wanted);
      if (gaps.empty()) return;
      const int per_solve = evaluations_per_solve(2 * static_cast<int>(gaps.size()));
      if (per_solve < kLeastEvaluationsPerSolve) return;
      solve_gaps(gaps, round++, per_solve);
      solved += static_cast<int>(gaps.size());
    }
    if (stop_requested()) out_.stopped = true;
  }

 private:
  bool stop_requested() const { return hooks_.stop && hooks_.stop(); }

  // The fewest evaluations a bound solve of the budget gets.
  static constexpr int kLeastEvaluationsPerSolve = 10;

  // The driver budget of each of the next round's `solves`: the driver's limit,
  // or an equal share of what is left of the run's budget (less the one
  // evaluation of the baseline a solve makes beyond its budget, to scale its
  // objective).
  int evaluations_per_solve(int solves) const {
    if (options_.max_evaluations == 0) return single_.max_evaluations;
    int used = 0;
    for (const auto& s : out_.solves) used += s.evaluations;
    const int share = (options_.max_evaluations - used) / solves - 1;
    return std::min(single_.max_evaluations, share);
  }

  // Adds a solve's designs to the archive, as the problem sees them (cache hits).
  void learn(const SolveRun& run) {
    for (const auto& x : run.evaluated) archive_.push_back(problem_.evaluate(x));
  }

  void report(const EpsilonSolve& s) const {
    if (!hooks_.progress) return;
    std::string line = s.name + ": " + to_string(s.status);
    if (!s.message.empty() && !s.best) line += " (" + s.message + ")";
    if (s.best) {
      const Evaluation e = problem_.evaluate(s.best->x);
      line += ", " + first_ + " " + short_number(e.objective);
      if (const auto v = second_figure(options_, e)) {
        line += ", " + options_.figure + " " + short_number(*v);
      }
    }
    hooks_.progress(line + ", " + std::to_string(s.simulations) + " simulations");
  }

  // Round 0: the two anchors (multi-starts), in parallel.
  void solve_anchors() {
    DesignProblem first_problem = child_problem(problem_, options_, first_, {});
    DesignProblem second_problem = child_problem(problem_, options_, kSecondMinimised, {});
    EpsilonSolve a;
    a.name = "least " + first_;
    a.epsilon = std::numeric_limits<double>::quiet_NaN();
    EpsilonSolve b;
    b.name = std::string(options_.maximise ? "most " : "least ") + options_.figure;
    b.epsilon = a.epsilon;
    std::vector<SolveRun> runs(2);
    parallel_for(2, options_.jobs, [&](int i) {
      DriverOptions d = local_;
      d.jobs = 1;
      runs[static_cast<std::size_t>(i)] =
          i == 0 ? run_solve(first_problem, d, problem_.initial(), hooks_.stop, a, true)
                 : run_solve(second_problem, d, problem_.initial(), hooks_.stop, b, true);
    });
    for (const SolveRun& r : runs) {
      learn(r);
      out_.solves.push_back(r.solve);
      report(r.solve);
    }
  }

  // False, with the reason in the note, when the anchors leave no front to trace.
  bool has_front() {
    const EpsilonSolve& least_first = out_.solves[0];
    if (!least_first.best) {
      out_.note = "the least-" + first_ + " solve found no feasible design (" +
                  to_string(least_first.status) +
                  (least_first.message.empty() ? "" : ": " + least_first.message) + ")";
      return false;
    }
    if (feasible_front(archive_, options_).size() < 2) {
      out_.note = "degenerate front: the least-" + first_ + " design also has the " +
                  (options_.maximise ? "most " : "least ") + options_.figure +
                  " found, so nothing is traded in this design space";
      return false;
    }
    return true;
  }

  // Round 1: the least-first design at the least second value found (the
  // least-second anchor minimised the second figure only, and where it is flat,
  // e.g. zero wear over a whole region, its design can cost much more of the
  // first): a bound at that value, from the archive's design with it.
  void solve_least_second_end(int max_evaluations) {
    const std::vector<Evaluation> front = feasible_front(archive_, options_);
    const Evaluation& tightest = front.back();
    const double lower = second_objective(options_, tightest);
    const double range = second_objective(options_, front.front()) - lower;
    SolveRun end = solve_bound(lower, lower != 0.0 ? std::abs(lower) : range, "least-second end",
                               tightest.x, max_evaluations);
    end.solve.round = 1;
    learn(end);
    report(end.solve);
    out_.solves.push_back(std::move(end.solve));
  }

  // The `count` widest gaps of the archive's front not tried before, widest
  // first, in objectives normalised to the front's ranges; none narrower than
  // 1e-3.
  std::vector<Gap> widest_gaps(int count) const {
    const std::vector<Evaluation> front = feasible_front(archive_, options_);
    std::vector<Gap> gaps;
    if (front.size() < 2) return gaps;
    std::vector<double> f1, f2;
    for (const auto& e : front) {
      f1.push_back(e.objective);
      f2.push_back(second_objective(options_, e));
    }
    const double range1 = f1.back() - f1.front();
    const double range2 = f2.front() - f2.back();
    if (!(range1 > 0.0) || !(range2 > 0.0)) return gaps;
    for (std::size_t i = 0; i + 1 < front.size(); ++i) {
      Gap gap{std::hypot((f1[i + 1] - f1[i]) / range1, (f2[i] - f2[i + 1]) / range2),
              front[i],
              front[i + 1],
              f2[i],
              f2[i + 1],
              range2};
      if (gap.width >= 1e-3 && tried_.count(key_of(gap)) == 0) gaps.push_back(std::move(gap));
    }
    std::stable_sort(gaps.begin(), gaps.end(),
                     [](const Gap& a, const Gap& b) { return a.width > b.width; });
    if (gaps.size() > static_cast<std::size_t>(count)) gaps.resize(static_cast<std::size_t>(count));
    return gaps;
  }

  // Minimise the first figure subject to (minimised) second <= eps.
  SolveRun solve_bound(double eps, double scale, const std::string& label,
                       const std::vector<double>& start, int max_evaluations) const {
    FigureConstraint c;
    c.figure = options_.figure;
    c.upper = !options_.maximise;
    c.limit = sign_ * eps;
    c.scale = scale;
    c.reason = "epsilon " + label;
    DesignProblem sub = child_problem(problem_, options_, first_, {c});
    EpsilonSolve s;
    s.name = label + ": " + options_.figure + (options_.maximise ? " >= " : " <= ") +
             short_number(sign_ * eps);
    s.epsilon = sign_ * eps;
    DriverOptions driver = single_;
    driver.max_evaluations = max_evaluations;
    return run_solve(sub, driver, start, hooks_.stop, s, false);
  }

  // One bound in the middle of each gap, solved from both its ends (the tighter
  // one is feasible for it, the looser one often lies in another basin), every
  // solve of the round in parallel; each bound keeps the better optimum (the
  // tighter start's on a tie) and the counts of both solves.
  void solve_gaps(const std::vector<Gap>& gaps, int round, int max_evaluations) {
    std::vector<double> eps(gaps.size());
    for (std::size_t g = 0; g < gaps.size(); ++g) {
      eps[g] = 0.5 * (gaps[g].looser_value + gaps[g].tighter_value);
      tried_.insert(key_of(gaps[g]));
    }
    std::vector<SolveRun> runs(2 * gaps.size());
    parallel_for(static_cast<int>(runs.size()), options_.jobs, [&](int i) {
      const std::size_t g = static_cast<std::size_t>(i) / 2;
      const Gap& gap = gaps[g];
      const double scale = eps[g] != 0.0 ? std::abs(eps[g]) : gap.range;
      const std::string label = "eps " + std::to_string(next_label_ + static_cast<int>(g));
      const std::vector<double>& start = i % 2 == 0 ? gap.tighter.x : gap.looser.x;
      runs[static_cast<std::size_t>(i)] = solve_bound(eps[g], scale, label, start, max_evaluations);
    });
    next_label_ += static_cast<int>(gaps.size());
    for (std::size_t g = 0; g < gaps.size(); ++g) {
      const SolveRun& tight = runs[2 * g];
      const SolveRun& loose = runs[2 * g + 1];
      learn(tight);
      learn(loose);
      EpsilonSolve merged = tight.solve;
      if (loose.solve.best &&
          (!merged.best || loose.solve.best->objective < merged.best->objective)) {
        merged = loose.solve;
      }
      merged.round = round;
      merged.evaluations = tight.solve.evaluations + loose.solve.evaluations;
      merged.simulations = tight.solve.simulations + loose.solve.simulations;
      merged.wall_time_s = tight.solve.wall_time_s + loose.solve.wall_time_s;
      report(merged);
      out_.solves.push_back(std::move(merged));
    }
  }

  DesignProblem& problem_;
  const ParetoOptions& options_;
  const DriverOptions& local_;
  const ParetoRunHooks& hooks_;
  ParetoFront& out_;
  const double sign_;         // -1 when the second figure is maximised
  const std::string& first_;  // the first figure (the problem's objective)
  DriverOptions single_;      // the driver of the bound solves: one start, one job
  // What this run's solves evaluated, in a fixed order (not the problem's
  // cache, which a resumed run preloads with later designs: a resumed run
  // retraces the same solves).
  std::vector<Evaluation> archive_;
  std::set<GapKey> tried_;  // gaps a bound has been placed in
  int next_label_ = 1;
};

}  // namespace

void run_epsilon(DesignProblem& problem, const ParetoOptions& options, const DriverOptions& local,
                 const ParetoRunHooks& hooks, ParetoFront& out) {
  EpsilonRun(problem, options, local, hooks, out).run();
}

}  // namespace pistonopt::pareto_detail
