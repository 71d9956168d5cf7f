// The epsilon-constraint method of optim/pareto_front.h: the two anchors,
// the ladder of bounds on the second figure between them solved in bisection
// rounds, the repair rounds and the refinement of the widest gaps.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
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

// One solve of `sub`: a multi-start (the anchors) or one local run from
// `start`, its result in `solve`; an exception is a failed solve.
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

// A gap of the front found, between two neighbouring front designs.
struct Gap {
  double looser_value = 0.0;   // the (minimised) second objective of the looser design
  double tighter_value = 0.0;  // of the tighter design
  double range = 0.0;          // the front's range of the second objective
  std::vector<double> tighter_start, looser_start;  // the two designs
};

// One run of the epsilon-constraint method. The levels are numbered 1..n from
// the loosest to the tightest bound; level 0 is the least-first anchor.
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
    const std::vector<Evaluation> anchor_designs = solve_anchors();
    if (!find_ends(anchor_designs)) return;
    place_levels();
    solve_ladder();
    repair();
    for (int k = 1; k <= n_; ++k) {
      if (done_[index(k)]) out_.solves.push_back(solved_[index(k)]);
    }
    refine();
    if (stop_requested()) out_.stopped = true;
  }

 private:
  static std::size_t index(int k) { return static_cast<std::size_t>(k); }
  bool stop_requested() const { return hooks_.stop && hooks_.stop(); }

  // Round 0: the two anchors, in parallel. What they evaluated (not the whole
  // problem's cache, which a resumed run preloads with later designs) decides
  // the lower end of the ladder, so a resumed run retraces the same solves.
  std::vector<Evaluation> solve_anchors() {
    DesignProblem first_problem = child_problem(problem_, options_, first_, {});
    DesignProblem second_problem = child_problem(problem_, options_, kSecondMinimised, {});
    EpsilonSolve a;
    a.name = "least " + first_;
    a.epsilon = std::numeric_limits<double>::quiet_NaN();
    EpsilonSolve b;
    b.name = std::string(options_.maximise ? "most " : "least ") + options_.figure;
    b.epsilon = std::numeric_limits<double>::quiet_NaN();
    parallel_for(2, options_.jobs, [&](int i) {
      DriverOptions d = local_;
      d.jobs = 1;
      if (i == 0) {
        least_first_ = run_solve(first_problem, d, problem_.initial(), hooks_.stop, a, true);
      } else {
        least_second_ = run_solve(second_problem, d, problem_.initial(), hooks_.stop, b, true);
      }
    });
    std::vector<Evaluation> anchor_designs;
    for (DesignProblem* p : {&first_problem, &second_problem}) {
      for (const auto& e : p->evaluations()) anchor_designs.push_back(problem_.evaluate(e.x));
    }
    out_.solves.push_back(least_first_);
    out_.solves.push_back(least_second_);
    if (hooks_.progress) {
      for (const auto& s : out_.solves) {
        hooks_.progress(s.name + ": " + to_string(s.status) + ", " + std::to_string(s.simulations) +
                        " simulations");
      }
    }
    return anchor_designs;
  }

  // The ends of the ladder (minimised form): the least-first design's second
  // value (upper) and the least second value over every feasible anchor design
  // (lower), whose least first value among its ties starts the tightest level.
  // False, with the reason in the note, when there is no front to trace.
  bool find_ends(const std::vector<Evaluation>& anchor_designs) {
    if (!least_first_.best) {
      out_.note = "the least-" + first_ + " solve found no feasible design (" +
                  to_string(least_first_.status) +
                  (least_first_.message.empty() ? "" : ": " + least_first_.message) + ")";
      return false;
    }
    const std::optional<double> top = second_figure(options_, *least_first_.best);
    if (!top) {
      out_.note = "the least-" + first_ + " design has no " + options_.figure;
      return false;
    }
    upper_ = sign_ * *top;
    lower_ = upper_;
    tight_start_ = least_first_.best->x;
    double tight_first = least_first_.best->objective;
    for (const auto& e : anchor_designs) {
      if (!e.feasible) continue;
      const std::optional<double> s = second_figure(options_, e);
      if (!s) continue;
      const double g = sign_ * *s;
      if (g < lower_ || (g == lower_ && e.objective < tight_first)) {
        lower_ = g;
        tight_first = e.objective;
        tight_start_ = e.x;
      }
    }
    if (!(lower_ < upper_)) {
      out_.note = "degenerate front: the least-" + first_ + " design also has the " +
                  (options_.maximise ? "most " : "least ") + options_.figure +
                  " found, so nothing is traded in this design space";
      return false;
    }
    return true;
  }

  // The floor of a log ladder ending at zero (when needed and usable) and the levels.
  void place_levels() {
    floor_ = 0.0;
    if (lower_ >= 0.0 && upper_ > 0.0) {
      floor_ = options_.floor > 0.0 ? options_.floor : 1e-4 * upper_;
      if (!(floor_ < upper_) || floor_ <= lower_) floor_ = 0.0;  // not needed / not usable
    }
    levels_ = epsilon_ladder(upper_, lower_, options_.points, floor_, options_.spacing);
    n_ = static_cast<int>(levels_.size());
    solved_.assign(index(n_) + 1, EpsilonSolve{});
    done_.assign(index(n_) + 1, false);
  }

  // One level's worth of violation: |eps|, or for a zero level the floor (else
  // a ladder step).
  double level_scale(int k) const {
    const double eps = levels_[index(k - 1)];
    return eps != 0.0 ? std::abs(eps) : (floor_ > 0.0 ? floor_ : (upper_ - lower_) / n_);
  }

  // Minimise the first figure subject to (minimised) second <= eps.
  EpsilonSolve solve_bound(double eps, double scale, const std::string& label,
                           const std::vector<double>& start, int round) const {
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
    s.round = round;
    return run_solve(sub, single_, start, hooks_.stop, s, false);
  }

  EpsilonSolve solve_level(int k, const std::vector<double>& start, int round) const {
    return solve_bound(levels_[index(k - 1)], level_scale(k), "eps " + std::to_string(k), start,
                       round);
  }

  // The start of level k: the optimum of the nearest solved tighter level
  // (feasible for level k), else the tightest design seen.
  std::vector<double> start_for(int k) const {
    for (int j = k + 1; j <= n_; ++j) {
      if (done_[index(j)] && solved_[index(j)].best) return solved_[index(j)].best->x;
    }
    return tight_start_;
  }

  // The looser neighbour of level k: the optimum of the nearest solved looser
  // level, else the least-first design (level 0).
  std::vector<double> looser_start(int k) const {
    for (int j = k - 1; j >= 1; --j) {
      if (done_[index(j)] && solved_[index(j)].best) return solved_[index(j)].best->x;
    }
    return least_first_.best->x;
  }

  void report(const EpsilonSolve& s) const {
    if (!hooks_.progress) return;
    std::string line = s.name + ": " + to_string(s.status);
    if (!s.message.empty() && !s.best) line += " (" + s.message + ")";
    if (s.best) {
      line += ", " + first_ + " " + short_number(s.best->objective);
      if (const auto v = second_figure(options_, *s.best)) {
        line += ", " + options_.figure + " " + short_number(*v);
      }
    }
    hooks_.progress(line + ", " + std::to_string(s.simulations) + " simulations");
  }

  // Solves the levels ks, each from both its solved neighbours -- the tighter
  // one's optimum (feasible for it) and the looser one's (often in another
  // basin) -- keeping the better optimum (the tighter start on a tie); every
  // solve of the round in parallel.
  void solve_levels(const std::vector<int>& ks, int round_number) {
    std::vector<std::pair<int, std::vector<double>>> tasks;
    for (const int k : ks) {
      tasks.emplace_back(k, start_for(k));
      std::vector<double> other = looser_start(k);
      if (other != tasks.back().second) tasks.emplace_back(k, std::move(other));
    }
    std::vector<EpsilonSolve> results(tasks.size());
    parallel_for(static_cast<int>(tasks.size()), options_.jobs, [&](int i) {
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
      solved_[index(k)] = merged;
      done_[index(k)] = true;
      report(merged);
    }
  }

  // Round 1: the tightest level; then the bisection rounds of levels 1 .. n-1.
  void solve_ladder() {
    solve_levels({n_}, 1);
    round_ = 2;
    for (const std::vector<int>& levels_of_round : bisection_rounds(n_)) {
      if (stop_requested()) {
        out_.stopped = true;
        break;
      }
      solve_levels(levels_of_round, round_);
      ++round_;
    }
  }

  // The best optimum of another solve that meets level k's bound and beats
  // level k's own optimum, if any.
  const Evaluation* better_optimum(int k, const std::optional<Evaluation>& second_anchor) const {
    const EpsilonSolve& mine = solved_[index(k)];
    const double own = mine.best ? mine.best->objective : std::numeric_limits<double>::infinity();
    const Evaluation* better = nullptr;
    const auto consider = [&](const std::optional<Evaluation>& other) {
      if (!other) return;
      const std::optional<double> v = second_figure(options_, *other);
      if (!v) return;
      const double c = (sign_ * *v - levels_[index(k - 1)]) / level_scale(k);
      if (c > problem_.feasibility_tolerance()) return;
      if (other->objective < own - 1e-9 * std::abs(own) &&
          (better == nullptr || other->objective < better->objective)) {
        better = &*other;
      }
    };
    for (int j = 1; j <= n_; ++j) {
      if (j != k && done_[index(j)]) consider(solved_[index(j)].best);
    }
    consider(second_anchor);
    return better;
  }

  // Solves the levels redo again, from starts, in parallel; each keeps the new
  // optimum and the counts of both solves.
  void solve_again(const std::vector<int>& redo, const std::vector<std::vector<double>>& starts) {
    std::vector<EpsilonSolve> again(redo.size());
    parallel_for(static_cast<int>(redo.size()), options_.jobs, [&](int i) {
      again[static_cast<std::size_t>(i)] = solve_level(redo[static_cast<std::size_t>(i)],
                                                       starts[static_cast<std::size_t>(i)], round_);
    });
    for (std::size_t i = 0; i < redo.size(); ++i) {
      EpsilonSolve& old_solve = solved_[index(redo[i])];
      EpsilonSolve& new_solve = again[i];
      new_solve.name += " (restarted)";
      new_solve.evaluations += old_solve.evaluations;
      new_solve.simulations += old_solve.simulations;
      new_solve.wall_time_s += old_solve.wall_time_s;
      new_solve.restarts = old_solve.restarts + 1;
      old_solve = new_solve;
      report(old_solve);
    }
  }

  // Repair rounds: a local solve can stop in a poorer basin than another
  // solve's optimum that also meets its bound (the feasible set of a level is
  // not convex in general). Such a level is solved again from the best of those
  // optima; at most two rounds, each depending only on the solves' results.
  // (The least-second anchor's own objective is the second figure: compare it as
  // the problem sees it.)
  void repair() {
    std::optional<Evaluation> second_anchor;
    if (least_second_.best) second_anchor = problem_.evaluate(least_second_.best->x);
    for (int pass = 0; pass < 2 && !stop_requested(); ++pass) {
      std::vector<int> redo;
      std::vector<std::vector<double>> starts;
      for (int k = 1; k <= n_; ++k) {
        if (!done_[index(k)]) continue;
        if (const Evaluation* better = better_optimum(k, second_anchor)) {
          redo.push_back(k);
          starts.push_back(better->x);
        }
      }
      if (redo.empty()) break;
      solve_again(redo, starts);
      ++round_;
    }
  }

  // The widest gap between neighbouring designs of the front of the solves'
  // optima, in objectives normalised to the front's ranges; none when the
  // front has fewer than two designs, no extent in either objective, or no gap
  // of 1e-3 or more.
  std::optional<Gap> widest_gap() const {
    std::vector<Evaluation> optima;
    for (const auto& solve : out_.solves) {
      if (solve.best) optima.push_back(problem_.evaluate(solve.best->x));
    }
    const std::vector<Evaluation> front = feasible_front(optima, options_);
    if (front.size() < 2) return std::nullopt;
    std::vector<double> f1, f2;
    for (const auto& e : front) {
      f1.push_back(e.objective);
      f2.push_back(second_objective(options_, e));
    }
    const double range1 = f1.back() - f1.front();
    const double range2 = f2.front() - f2.back();
    if (!(range1 > 0.0) || !(range2 > 0.0)) return std::nullopt;
    std::size_t gap = 0;
    double widest = 0.0;
    for (std::size_t i = 0; i + 1 < front.size(); ++i) {
      const double d = std::hypot((f1[i + 1] - f1[i]) / range1, (f2[i] - f2[i + 1]) / range2);
      if (d > widest) {
        widest = d;
        gap = i;
      }
    }
    if (widest < 1e-3) return std::nullopt;
    return Gap{f2[gap], f2[gap + 1], range2, front[gap + 1].x, front[gap].x};
  }

  // Refinement solve r (0-based): a bound in the middle of the gap (geometric
  // for a log ladder), from both its designs, keeping the better optimum.
  void solve_gap(const Gap& gap, int r, bool log_ladder) {
    const double hi = gap.looser_value;
    const double lo = gap.tighter_value;
    const double eps = log_ladder && lo > 0.0 ? std::sqrt(hi * lo) : 0.5 * (hi + lo);
    const double scale = eps != 0.0 ? std::abs(eps) : (floor_ > 0.0 ? floor_ : gap.range);
    const std::string label = "refine " + std::to_string(r + 1);
    std::vector<EpsilonSolve> results(2);
    const std::vector<std::vector<double>> starts = {gap.tighter_start, gap.looser_start};
    parallel_for(2, options_.jobs, [&](int i) {
      results[static_cast<std::size_t>(i)] =
          solve_bound(eps, scale, label, starts[static_cast<std::size_t>(i)], round_);
    });
    EpsilonSolve merged = results[0];
    if (results[1].best && (!merged.best || results[1].best->objective < merged.best->objective)) {
      merged = results[1];
    }
    merged.evaluations = results[0].evaluations + results[1].evaluations;
    merged.simulations = results[0].simulations + results[1].simulations;
    merged.wall_time_s = results[0].wall_time_s + results[1].wall_time_s;
    report(merged);
    out_.solves.push_back(merged);
  }

  // Refinement: a ladder fixed in advance can leave gaps -- levels whose optima
  // coincide (a stretch of the ladder with no front in it, e.g. when the
  // least-first anchor was a local optimum) and long stretches between two
  // optima. Each refinement solves one more bound in the widest gap.
  void refine() {
    const bool log_ladder =
        levels_.size() >= 2 && levels_[0] > 0.0 && levels_[1] > 0.0 &&
        std::abs(levels_[0] / levels_[1] - upper_ / levels_[0]) < 1e-9 * (upper_ / levels_[0]);
    for (int r = 0; r < options_.refine && !stop_requested(); ++r) {
      const std::optional<Gap> gap = widest_gap();
      if (!gap) break;
      solve_gap(*gap, r, log_ladder);
      ++round_;
    }
  }

  DesignProblem& problem_;
  const ParetoOptions& options_;
  const DriverOptions& local_;
  const ParetoRunHooks& hooks_;
  ParetoFront& out_;
  const double sign_;         // -1 when the second figure is maximised
  const std::string& first_;  // the first figure (the problem's objective)
  DriverOptions single_;      // the driver of the level solves: one start, one job
  EpsilonSolve least_first_, least_second_;
  double upper_ = 0.0, lower_ = 0.0, floor_ = 0.0;  // the ladder, minimised form
  std::vector<double> tight_start_;
  std::vector<double> levels_;
  int n_ = 0;
  std::vector<EpsilonSolve> solved_;  // by level, 1..n
  std::vector<bool> done_;
  int round_ = 0;  // the bisection, repair or refinement round being solved
};

}  // namespace

void run_epsilon(DesignProblem& problem, const ParetoOptions& options, const DriverOptions& local,
                 const ParetoRunHooks& hooks, ParetoFront& out) {
  EpsilonRun(problem, options, local, hooks, out).run();
}

}  // namespace pistonopt::pareto_detail
