#include "optim/drivers.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <exception>
#include <limits>
#include <map>
#include <mutex>
#include <nlopt.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <utility>

#include "optim/parallel.h"
#include "optim/sobol.h"

// How the drivers treat the design problem (see also README, "Drivers").
//
// Every driver works through a Tracker: it evaluates designs through the
// problem's cache, records the distinct designs it asked for, and keeps the
// best feasible evaluation it has seen (the optimiser's own answer is only
// re-checked, never trusted: COBYLA may return its last point, penalty methods
// return a point on the infeasible side).
//
// Values handed to an optimiser are always finite. A failed design (the
// simulation did not give a result) has no objective: the optimiser sees
// 10 * max(|reference objective|, largest |value| returned so far in this run) + 1,
// worse than anything it has seen, and +1 (one limit's worth of violation) for
// every figure constraint. Linear constraints keep their value.
//
// NLopt (2.7.1). Algorithms with native inequality constraints get one
// add_inequality_constraint per problem constraint: LN_COBYLA,
// GN_ORIG_DIRECT_L, GN_ISRES, and AUGLAG (with LN_NELDERMEAD as its local,
// unconstrained optimiser, for "LN_NELDERMEAD"). LN_BOBYQA and LN_SBPLX have
// none; they minimise the quadratic exterior penalty
//     f(x) + w sum_i max(0, c_i(x))^2,   w = penalty_weight * |f_ref|,
// whose minimiser lies on the infeasible side of an active constraint by
// about lambda_i / (2 w) (lambda_i the multiplier in objective units). When the
// point a round returns violates a constraint by more than the problem's
// feasibility tolerance, the round is repeated from it with w multiplied by
// kPenaltyGrowth, at most kPenaltyIncreases times (a sequential penalty method,
// Fiacco & McCormick's SUMT), so the iterates approach the boundary and the
// best feasible point seen approaches the constrained optimum; the evaluation
// budget covers all rounds.
// GN_ORIG_DIRECT_L ignores the start (it samples the box from its centre) and
// runs to the budget or the time limit (see run_nlopt). GN_ISRES (population:
// NLopt's default 20 (n + 1)) is seeded with nlopt::srand(options.seed) right
// before each run; NLopt's generator state is per thread in the Debian build
// (global in builds without thread-local storage), so seeding is deterministic
// also when multi-start runs starts on several threads.
// The evaluation budget counts distinct designs the optimiser asks for and is
// a hard limit (DIRECT checks NLopt's maxeval only once per iteration); the
// reference design does not count.
// Exceptions thrown while evaluating (a failing history writer, bad_alloc) are
// caught in the callback, NLopt is stopped with force_stop(), and the exception
// is rethrown after optimize() returns: NLopt 2.7.1 would otherwise turn it into
// a bare "nlopt failure" runtime_error. roundoff_limited and forced_stop are
// statuses with the best point seen.
//
// Ceres (2.1): see run_ceres.

namespace pistonopt {
namespace {

using Clock = std::chrono::steady_clock;
using Deadline = std::optional<Clock::time_point>;

// A constraint is active at the best point when |c_i| <= this (scaled units:
// 0.1 % of a limit).
constexpr double kActiveTolerance = 1e-3;
// Penalty continuation of LN_BOBYQA / LN_SBPLX (see above).
constexpr int kPenaltyIncreases = 4;
constexpr double kPenaltyGrowth = 10.0;
// Ceres: softplus_k(c) = log(1 + exp(k c)) / k, a smooth max(0, c) whose
// rounding extends over about 1/k = 1 % of a limit.
constexpr double kSoftplusSharpness = 100.0;

double seconds_between(Clock::time_point from, Clock::time_point to) {
  return std::chrono::duration<double>(to - from).count();
}

std::string format_double(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

[[noreturn]] void invalid_option(const std::string& field, const std::string& value,
                                 const std::string& allowed) {
  throw std::invalid_argument("driver." + field + " = " + value + ": must be " + allowed);
}

bool is_feasible(const DesignProblem& problem, const Evaluation& e) {
  if (!e.feasible || !e.result.ok || !std::isfinite(e.objective)) return false;
  if (e.constraints.size() != problem.constraint_count()) return false;
  for (const double c : e.constraints) {
    if (!(c <= problem.feasibility_tolerance())) return false;
  }
  return true;
}

// The constraint values an optimiser sees: finite, +1 for every figure
// constraint of a failed design, linear constraints from the geometry.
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

// The state of one run of one driver. Used by one thread only.
class Tracker {
 public:
  Tracker(DesignProblem& problem, std::vector<double> start, std::function<bool()> stop,
          Deadline deadline, int budget)
      : problem_(problem),
        start_(std::move(start)),
        stop_(std::move(stop)),
        deadline_(deadline),
        budget_(budget) {}

  DesignProblem& problem() { return problem_; }
  const std::vector<double>& start() const { return start_; }

  // The design at x. A point within a few ulps of the start is the start
  // (NLopt's internal rescaling may perturb x0 by an ulp, which would cost a
  // second simulation of the same design).
  std::vector<double> design(const double* x) const {
    std::vector<double> v(x, x + start_.size());
    for (std::size_t j = 0; j < v.size(); ++j) {
      const double scale = std::max(std::abs(v[j]), std::abs(start_[j]));
      if (std::abs(v[j] - start_[j]) > 8.0 * std::numeric_limits<double>::epsilon() * scale) {
        return v;
      }
    }
    return start_;
  }
  // Evaluates a design the optimiser asked for, through the problem's cache.
  Evaluation evaluate(const std::vector<double>& x) {
    requested_.insert(x);
    return evaluate_only(x);
  }
  // Evaluates without counting against the budget (the reference design).
  Evaluation evaluate_only(const std::vector<double>& x) {
    Evaluation e = problem_.evaluate(x);
    visited_.insert(x);
    if (is_feasible(problem_, e) && (!best_ || e.objective < best_->objective)) best_ = e;
    return e;
  }
  // The budget counts distinct designs the optimiser asked for (numeric
  // differences and NLopt's constraint calls revisit designs for free).
  int requested() const { return static_cast<int>(requested_.size()); }
  int remaining_budget() const { return budget_ - requested(); }
  bool over_budget(const std::vector<double>& x) const {
    return remaining_budget() <= 0 && requested_.count(x) == 0;
  }

  // Polls `stop` and the deadline; records why the run is to end.
  bool interrupted() {
    if (reason_) return true;
    if (stop_ && stop_()) {
      reason_ = OptimiserStatus::forced_stop;
    } else if (deadline_ && Clock::now() >= *deadline_) {
      reason_ = OptimiserStatus::max_time;
    }
    return reason_.has_value();
  }
  void interrupt(OptimiserStatus reason) {
    if (!reason_) reason_ = reason;
  }
  // Why the run was ended early (forced_stop, max_time or max_evaluations), if it was.
  const std::optional<OptimiserStatus>& interruption() const { return reason_; }
  double remaining_time_s() const {
    return deadline_ ? seconds_between(Clock::now(), *deadline_) : 0.0;
  }
  bool has_deadline() const { return deadline_.has_value(); }

  void set_reference(double reference) { reference_ = reference; }
  double reference() const { return reference_; }
  void note_value(double v) {
    if (std::isfinite(v)) largest_ = std::max(largest_, std::abs(v));
  }
  double failure_value() const { return 10.0 * std::max(std::abs(reference_), largest_) + 1.0; }

  void fail(std::exception_ptr error) {
    if (!error_) error_ = std::move(error);
  }
  void rethrow_if_failed() const {
    if (error_) std::rethrow_exception(error_);
  }
  bool failed() const { return static_cast<bool>(error_); }

  const std::optional<Evaluation>& best() const { return best_; }
  const std::set<std::vector<double>>& visited() const { return visited_; }
  bool was_visited(const std::vector<double>& x) const { return visited_.count(x) > 0; }

 private:
  DesignProblem& problem_;
  std::vector<double> start_;
  std::function<bool()> stop_;
  Deadline deadline_;
  int budget_;
  std::optional<OptimiserStatus> reason_;
  double reference_ = 1.0;
  double largest_ = 0.0;
  std::exception_ptr error_;
  std::optional<Evaluation> best_;
  std::set<std::vector<double>> visited_;
  std::set<std::vector<double>> requested_;
};

// The reference objective: the option, else the initial design's objective
// (evaluated through the tracker, so it counts as seen), else 1.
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

struct RunOutcome {
  OptimiserResult result;
  std::set<std::vector<double>> visited;
  std::optional<OptimiserStatus> cut_short;  // forced_stop or max_time when ended early
};

std::string driver_name(const DriverOptions& options) {
  if (options.algorithm == Algorithm::ceres) return "ceres";
  if (options.algorithm == Algorithm::ln_neldermead) return "nlopt:AUGLAG+LN_NELDERMEAD";
  return std::string("nlopt:") + to_string(options.algorithm);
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
    // The drivers give no multipliers: limit_sensitivities (optim/sensitivity.h).
    result.sensitivities.push_back(std::numeric_limits<double>::quiet_NaN());
  }
}

// ---------------------------------------------------------------------------
// NLopt

nlopt::algorithm nlopt_algorithm(Algorithm algorithm) {
  switch (algorithm) {
    case Algorithm::ln_cobyla:
      return nlopt::LN_COBYLA;
    case Algorithm::ln_bobyqa:
      return nlopt::LN_BOBYQA;
    case Algorithm::ln_sbplx:
      return nlopt::LN_SBPLX;
    case Algorithm::ln_neldermead:
      return nlopt::AUGLAG;
    case Algorithm::gn_orig_direct_l:
      return nlopt::GN_ORIG_DIRECT_L;
    case Algorithm::gn_isres:
      return nlopt::GN_ISRES;
    case Algorithm::ceres:
      break;
  }
  throw std::invalid_argument(std::string("not an NLopt algorithm: ") + to_string(algorithm));
}

std::string nlopt_result_text(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS:
      return "success";
    case nlopt::STOPVAL_REACHED:
      return "stopval reached";
    case nlopt::FTOL_REACHED:
      return "objective changed by less than ftol_rel";
    case nlopt::XTOL_REACHED:
      return "design changed by less than xtol_rel";
    case nlopt::MAXEVAL_REACHED:
      return "evaluation budget used";
    case nlopt::MAXTIME_REACHED:
      return "time limit reached";
    default:
      return "NLopt result " + std::to_string(static_cast<int>(r));
  }
}

OptimiserStatus nlopt_status(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS:
    case nlopt::STOPVAL_REACHED:
    case nlopt::FTOL_REACHED:
    case nlopt::XTOL_REACHED:
      return OptimiserStatus::converged;
    case nlopt::MAXEVAL_REACHED:
      return OptimiserStatus::max_evaluations;
    case nlopt::MAXTIME_REACHED:
      return OptimiserStatus::max_time;
    default:
      return OptimiserStatus::failure;
  }
}

// What the NLopt callbacks need; lives on the stack of run_nlopt for one round.
struct NloptRound {
  Tracker* tracker = nullptr;
  nlopt::opt* opt = nullptr;
  bool penalised = false;
  double weight = 0.0;  // penalty weight w [objective units]
};
struct NloptConstraint {
  NloptRound* round = nullptr;
  std::size_t index = 0;
};

void stop_nlopt(nlopt::opt& opt) noexcept {
  try {
    opt.force_stop();
  } catch (...) {
    // force_stop only fails for an uninitialised opt; the run ends anyway.
  }
}

double nlopt_objective(unsigned n, const double* x, double* grad, void* data) noexcept {
  auto& round = *static_cast<NloptRound*>(data);
  Tracker& t = *round.tracker;
  if (grad != nullptr) std::fill(grad, grad + n, 0.0);
  try {
    const std::vector<double> design = t.design(x);
    // The budget is a hard limit: DIRECT checks NLopt's maxeval only once per
    // iteration and would overshoot it.
    if (t.over_budget(design)) t.interrupt(OptimiserStatus::max_evaluations);
    if (t.interrupted()) {
      stop_nlopt(*round.opt);
      return t.failure_value();
    }
    const Evaluation e = t.evaluate(design);
    if (!e.result.ok || !std::isfinite(e.objective)) return t.failure_value();
    double value = e.objective;
    if (round.penalised) {
      for (const double c : constraint_values(t.problem(), e)) {
        const double violation = std::max(0.0, c);
        value += round.weight * violation * violation;
      }
    }
    t.note_value(value);
    return value;
  } catch (...) {
    t.fail(std::current_exception());
    stop_nlopt(*round.opt);
    return t.failure_value();
  }
}

double nlopt_constraint(unsigned n, const double* x, double* grad, void* data) noexcept {
  auto& c = *static_cast<NloptConstraint*>(data);
  Tracker& t = *c.round->tracker;
  if (grad != nullptr) std::fill(grad, grad + n, 0.0);
  try {
    const std::vector<double> design = t.design(x);
    if (t.over_budget(design)) t.interrupt(OptimiserStatus::max_evaluations);
    if (t.interrupted()) {
      stop_nlopt(*c.round->opt);
      return 1.0;
    }
    return constraint_values(t.problem(), t.evaluate(design))[c.index];
  } catch (...) {
    t.fail(std::current_exception());
    stop_nlopt(*c.round->opt);
    return 1.0;
  }
}

double max_violation(const DesignProblem& problem, const Evaluation& e) {
  double worst = 0.0;
  for (const double c : constraint_values(problem, e)) worst = std::max(worst, c);
  return worst;
}

void run_nlopt(const DriverOptions& options, Tracker& t, OptimiserResult& result) {
  DesignProblem& problem = t.problem();
  const std::size_t n = problem.dimension();
  const std::size_t m = problem.constraint_count();
  const auto lo = problem.lower();
  const auto hi = problem.upper();
  const nlopt::algorithm algorithm = nlopt_algorithm(options.algorithm);
  const bool auglag = algorithm == nlopt::AUGLAG;
  const bool penalised = algorithm == nlopt::LN_BOBYQA || algorithm == nlopt::LN_SBPLX;

  std::string note;
  const double reference = reference_objective(t, options, note);
  t.set_reference(reference);
  double weight = options.penalty_weight * std::abs(reference);

  std::vector<double> x = t.start();
  const int rounds = penalised && m > 0 ? 1 + kPenaltyIncreases : 1;
  int rounds_run = 0;
  OptimiserStatus status = OptimiserStatus::not_run;
  std::string text;
  for (int round = 0; round < rounds; ++round) {
    if (t.interrupted()) {
      status = *t.interruption();
      text = interruption_text(status);
      break;
    }
    if (t.remaining_budget() <= 0) {
      status = OptimiserStatus::max_evaluations;
      text = "evaluation budget used";
      break;
    }
    // An own nlopt::opt per run and round: never shared between threads.
    nlopt::opt opt(algorithm, static_cast<unsigned>(n));
    NloptRound data{&t, &opt, penalised, weight};
    std::vector<NloptConstraint> constraints(m);
    opt.set_min_objective(nlopt_objective, &data);
    if (!penalised) {
      for (std::size_t i = 0; i < m; ++i) {
        constraints[i] = {&data, i};
        opt.add_inequality_constraint(nlopt_constraint, &constraints[i], 0.0);
      }
    }
    opt.set_lower_bounds(lo);
    opt.set_upper_bounds(hi);
    // Later penalty rounds start next to the answer: a smaller first step.
    const double fraction =
        std::max(options.initial_step * std::pow(0.1, round), 10.0 * options.xtol_rel);
    std::vector<double> step(n);
    for (std::size_t j = 0; j < n; ++j) step[j] = std::min(fraction, 0.5) * (hi[j] - lo[j]);
    opt.set_initial_step(step);
    // NLopt's DIRECT reads xtol_rel as the relative side of its smallest box
    // (volume xtol_rel^n); the locally biased DIRECT-L reaches it after a few
    // hundred evaluations, long before it has explored the box: DIRECT runs to
    // the evaluation budget or the time limit.
    if (algorithm != nlopt::GN_ORIG_DIRECT_L) {
      opt.set_xtol_rel(options.xtol_rel);
      opt.set_ftol_rel(options.ftol_rel);
    }
    opt.set_maxeval(t.remaining_budget());
    if (t.has_deadline()) opt.set_maxtime(std::max(t.remaining_time_s(), 1e-3));
    if (auglag) {
      nlopt::opt local(nlopt::LN_NELDERMEAD, static_cast<unsigned>(n));
      local.set_initial_step(step);
      local.set_xtol_rel(options.xtol_rel);
      local.set_ftol_rel(options.ftol_rel);
      opt.set_local_optimizer(local);
    }
    // NLopt's generator is per thread in the Debian build (thread-local state;
    // global in builds without TLS): seeded right before each run.
    if (algorithm == nlopt::GN_ISRES) nlopt::srand(options.seed);

    double value = 0.0;
    ++rounds_run;
    try {
      const nlopt::result r = opt.optimize(x, value);
      status = nlopt_status(r);
      text = nlopt_result_text(r);
    } catch (const nlopt::roundoff_limited&) {
      status = OptimiserStatus::roundoff_limited;
      text = "roundoff limited (the point is usable)";
    } catch (const nlopt::forced_stop&) {
      t.rethrow_if_failed();
      status = t.interruption().value_or(OptimiserStatus::forced_stop);
      text = interruption_text(status);
    } catch (const std::invalid_argument& e) {
      t.rethrow_if_failed();
      status = OptimiserStatus::failure;
      text = std::string("NLopt rejected its arguments (") + e.what() + ")";
    } catch (const std::runtime_error& e) {
      t.rethrow_if_failed();
      status = OptimiserStatus::failure;
      text = std::string("NLopt failed (") + e.what() + ")";
    }
    t.rethrow_if_failed();
    // Re-check the returned point (only if evaluated: no simulation after a stop).
    std::optional<Evaluation> returned;
    if (t.was_visited(x)) returned = t.evaluate_only(x);
    if (!penalised || m == 0) break;
    if (status != OptimiserStatus::converged && status != OptimiserStatus::roundoff_limited) break;
    if (!returned || max_violation(problem, *returned) <= problem.feasibility_tolerance()) break;
    if (round + 1 == rounds) break;
    weight *= kPenaltyGrowth;
  }

  result.status = status;
  std::ostringstream msg;
  msg << "NLopt " << (auglag ? "AUGLAG with LN_NELDERMEAD" : to_string(options.algorithm)) << ": "
      << text << " after " << t.requested() << " designs";
  if (penalised && m > 0) {
    msg << "; quadratic penalty, " << rounds_run << " round" << (rounds_run == 1 ? "" : "s")
        << ", final weight " << format_double(weight);
  }
  msg << note;
  result.message = msg.str();
}

// ---------------------------------------------------------------------------
// Ceres
//
// The design search as the bounded least-squares problem
//     min_x 1/2 [ f(x)/f_ref + w sum_i softplus_k(c_i(x))^2 ],  lower <= x <= upper,
// residuals r_0 = sqrt(f/f_ref), r_i = sqrt(w) softplus_k(c_i), w = penalty_weight,
// k = kSoftplusSharpness. This is a smooth exterior penalty method for
// min f subject to c_i <= 0: it reaches the constrained optimum only as
// w -> infinity; for finite w the minimiser of an active constraint with
// multiplier lambda_i sits where 2 w softplus(c_i) softplus'(c_i) = lambda_i / f_ref,
// i.e. on the infeasible side by about lambda_i / (2 w f_ref) when that exceeds
// ~1/k, and slightly on the feasible side (by a few 1/k, a few per cent of the
// limit, with an objective loss of lambda_i times that) for small multipliers,
// because softplus(0) = log(2)/k > 0. With no active constraint the penalty
// terms vanish to O(exp(-k|c|)) and the optimum is that of f. The driver
// therefore reports the best FEASIBLE point seen, and w must be large compared
// with the relative multipliers. f must be positive wherever it is evaluated
// (power, wear rate); a negative ratio fails the evaluation.
//
// Ceres works on u in [1, 2]^n, x_j = lower_j + (u_j - 1) (upper_j - lower_j):
// its central-difference step is relative_step_size * |u_j|, so in x it is
// between 1 and 2 times ceres_relative_step of the variable's range, whatever
// the units or the sign of x. The probes x +- h may lie slightly outside the
// bounds; the problem evaluates any x (a design the model rejects is a failed
// design with a large residual). Levenberg's damping, mu * I in u, replaces
// Ceres' default Marquardt scaling mu * diag(J^T J): with one objective
// residual and few active constraints J has rank < n, and the scaled damping
// makes each step component proportional to 1/J_i (a variable the objective
// hardly sees jumps to its bound). Trust region (Levenberg-Marquardt), dense QR,
// max_num_iterations = max_evaluations / (2n + 1) (one residual evaluation and
// 2n for the Jacobian per iteration), function_tolerance = ftol_rel,
// parameter_tolerance = xtol_rel; an IterationCallback ends the run on `stop`
// or the deadline, and the residual functor refuses to evaluate beyond the
// evaluation budget.

double softplus(double c) {
  const double kc = kSoftplusSharpness * c;
  return (std::max(kc, 0.0) + std::log1p(std::exp(-std::abs(kc)))) / kSoftplusSharpness;
}

// x_j = lower_j + (u_j - 1) range_j; the start's u maps back to the start exactly.
class DesignScaling {
 public:
  DesignScaling(const DesignProblem& problem, std::vector<double> start)
      : lower_(problem.lower()), start_(std::move(start)) {
    const auto hi = problem.upper();
    range_.resize(lower_.size());
    u0_.resize(lower_.size());
    for (std::size_t j = 0; j < lower_.size(); ++j) {
      range_[j] = hi[j] - lower_[j];
      u0_[j] = 1.0 + (start_[j] - lower_[j]) / range_[j];
    }
  }
  const std::vector<double>& u0() const { return u0_; }
  std::vector<double> design(const double* u) const {
    if (std::equal(u0_.begin(), u0_.end(), u)) return start_;
    std::vector<double> x(lower_.size());
    for (std::size_t j = 0; j < x.size(); ++j) x[j] = lower_[j] + (u[j] - 1.0) * range_[j];
    return x;
  }

 private:
  std::vector<double> lower_, range_, start_, u0_;
};

class CeresResiduals {
 public:
  CeresResiduals(Tracker& tracker, const DesignScaling& scaling, double reference, double weight)
      : tracker_(tracker),
        scaling_(scaling),
        reference_(reference),
        sqrt_weight_(std::sqrt(weight)) {}

  bool operator()(double const* const* parameters, double* residuals) const {
    Tracker& t = tracker_;
    try {
      if (t.failed()) return false;
      const std::vector<double> design = scaling_.design(parameters[0]);
      if (t.over_budget(design)) t.interrupt(OptimiserStatus::max_evaluations);
      if (t.interrupted()) return false;
      const Evaluation e = t.evaluate(design);
      const std::size_t m = t.problem().constraint_count();
      double ratio = t.failure_value() / reference_;
      if (e.result.ok && std::isfinite(e.objective)) {
        ratio = e.objective / reference_;
        t.note_value(e.objective);
      }
      if (!(ratio >= 0.0)) return false;
      residuals[0] = std::sqrt(ratio);
      const auto c = constraint_values(t.problem(), e);
      for (std::size_t i = 0; i < m; ++i) residuals[i + 1] = sqrt_weight_ * softplus(c[i]);
      return true;
    } catch (...) {
      t.fail(std::current_exception());
      return false;
    }
  }

 private:
  Tracker& tracker_;
  const DesignScaling& scaling_;
  double reference_;
  double sqrt_weight_;
};

class CeresMonitor : public ceres::IterationCallback {
 public:
  explicit CeresMonitor(Tracker& tracker) : tracker_(tracker) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    if (tracker_.failed() || tracker_.interrupted()) return ceres::SOLVER_ABORT;
    return ceres::SOLVER_CONTINUE;
  }

 private:
  Tracker& tracker_;
};

void run_ceres(const DriverOptions& options, Tracker& t, OptimiserResult& result) {
  DesignProblem& problem = t.problem();
  const std::size_t n = problem.dimension();
  const std::size_t m = problem.constraint_count();

  std::string note;
  const double reference = reference_objective(t, options, note);
  if (!(reference > 0.0)) {
    throw std::invalid_argument("ceres driver: the reference objective " +
                                format_double(reference) +
                                " must be positive (residual sqrt(objective / reference))");
  }
  t.set_reference(reference);

  const DesignScaling scaling(problem, t.start());
  std::vector<double> u = scaling.u0();

  ceres::NumericDiffOptions diff;
  diff.relative_step_size = options.ceres_relative_step;
  auto* cost = new ceres::DynamicNumericDiffCostFunction<CeresResiduals, ceres::CENTRAL>(
      new CeresResiduals(t, scaling, reference, options.penalty_weight), ceres::TAKE_OWNERSHIP,
      diff);
  cost->AddParameterBlock(static_cast<int>(n));
  cost->SetNumResiduals(static_cast<int>(m + 1));

  ceres::Problem least_squares;
  least_squares.AddResidualBlock(cost, nullptr, u.data());
  for (std::size_t j = 0; j < n; ++j) {
    least_squares.SetParameterLowerBound(u.data(), static_cast<int>(j), 1.0);
    least_squares.SetParameterUpperBound(u.data(), static_cast<int>(j), 2.0);
  }

  CeresMonitor monitor(t);
  ceres::Solver::Options solver;
  solver.minimizer_type = ceres::TRUST_REGION;
  solver.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.min_lm_diagonal = 1.0;  // D = I: Levenberg damping (see above)
  solver.max_lm_diagonal = 1.0;
  solver.max_num_iterations = std::max(1, options.max_evaluations / (2 * static_cast<int>(n) + 1));
  solver.function_tolerance = options.ftol_rel;
  solver.parameter_tolerance = options.xtol_rel;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  solver.minimizer_progress_to_stdout = false;
  if (t.has_deadline()) solver.max_solver_time_in_seconds = std::max(t.remaining_time_s(), 1e-3);
  solver.callbacks.push_back(&monitor);

  ceres::Solver::Summary summary;
  ceres::Solve(solver, &least_squares, &summary);
  t.rethrow_if_failed();

  if (t.interruption()) {
    result.status = *t.interruption();
  } else if (t.has_deadline() && t.remaining_time_s() <= 0.0) {
    result.status = OptimiserStatus::max_time;
  } else {
    switch (summary.termination_type) {
      case ceres::CONVERGENCE:
      case ceres::USER_SUCCESS:
        result.status = OptimiserStatus::converged;
        break;
      case ceres::NO_CONVERGENCE:
        result.status = OptimiserStatus::max_evaluations;
        break;
      default:
        result.status = OptimiserStatus::failure;
        break;
    }
  }
  // Re-check the returned point (only if evaluated).
  const std::vector<double> x = scaling.design(u.data());
  if (t.was_visited(x)) t.evaluate_only(x);

  std::ostringstream msg;
  msg << "Ceres: ";
  if (result.status == OptimiserStatus::forced_stop || result.status == OptimiserStatus::max_time ||
      (result.status == OptimiserStatus::max_evaluations && t.interruption())) {
    msg << interruption_text(result.status);  // Ceres' own message says "callback aborted"
  } else {
    msg << summary.message;
  }
  msg << "; " << std::max(0, summary.num_successful_steps) << " successful and "
      << std::max(0, summary.num_unsuccessful_steps) << " unsuccessful steps, " << t.requested()
      << " designs" << note;
  result.message = msg.str();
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

}  // namespace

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
  for (const Algorithm algorithm : driver_algorithms()) {
    if (text == to_string(algorithm)) return algorithm;
  }
  return std::nullopt;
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
  check_problem(problem);
  if (start.size() != problem.dimension()) {
    throw std::invalid_argument("run_driver: start has " + std::to_string(start.size()) +
                                " values, the problem " + std::to_string(problem.dimension()) +
                                " variables");
  }
  return run_one(problem, options, start, stop, deadline_of(options, Clock::now())).result;
}

OptimiserResult run_multistart(DesignProblem& problem, const DriverOptions& options,
                               const std::function<bool()>& stop) {
  options.validate();
  check_problem(problem);
  const auto t0 = Clock::now();
  const Deadline deadline = deadline_of(options, t0);
  const std::size_t n = problem.dimension();
  const auto starts = static_cast<std::size_t>(options.starts);
  const int simulations0 = problem.simulations();

  // Start points: the initial design, then starts - 1 space-filling points.
  std::vector<std::vector<double>> points{clipped(problem, problem.initial())};
  if (starts > 1) {
    const auto lo = problem.lower();
    const auto hi = problem.upper();
    for (auto unit : space_filling_points(starts - 1, n, options.seed)) {
      for (std::size_t j = 0; j < n; ++j) unit[j] = lo[j] + unit[j] * (hi[j] - lo[j]);
      points.push_back(clipped(problem, unit));
    }
  }

  // Each start is independent of the others' timing (its own optimiser, the
  // shared cache returns the same values), so results do not depend on jobs.
  std::vector<std::optional<RunOutcome>> outcomes(starts);
  std::atomic<bool> abort{false};
  std::mutex stop_mutex;  // the caller's stop is called from one thread at a time
  const std::function<bool()> any_stop = [&]() {
    if (abort.load()) return true;
    if (!stop) return false;
    const std::lock_guard<std::mutex> lock(stop_mutex);
    return stop();
  };
  parallel_for(static_cast<int>(starts), options.jobs, [&](int i) {
    const auto k = static_cast<std::size_t>(i);
    DriverOptions start_options = options;
    // ISRES: one seed per start, options.seed + k (start 0 is run_driver's run).
    start_options.seed = options.seed + static_cast<unsigned>(k);
    try {
      outcomes[k] = run_one(problem, start_options, points[k], any_stop, deadline);
    } catch (...) {
      abort = true;  // the running starts stop at their next evaluation
      throw;
    }
  });
  if (starts == 1 && outcomes[0]) return outcomes[0]->result;

  OptimiserResult result;
  result.driver = "multistart(" + std::to_string(starts) + ")x" + driver_name(options);
  std::set<std::vector<double>> visited;
  std::optional<std::size_t> best;
  std::map<std::string, int> statuses;  // by name: the message lists them alphabetically
  std::optional<OptimiserStatus> interruption;
  for (std::size_t k = 0; k < starts; ++k) {
    if (!outcomes[k]) continue;
    const OptimiserResult& r = outcomes[k]->result;
    visited.insert(outcomes[k]->visited.begin(), outcomes[k]->visited.end());
    ++statuses[to_string(r.status)];
    if (outcomes[k]->cut_short) interruption = outcomes[k]->cut_short;
    if (r.best && (!best || r.best->objective < outcomes[*best]->result.best->objective)) best = k;
  }

  std::ostringstream msg;
  msg << starts << " starts (";
  bool first = true;
  for (const auto& [status, count] : statuses) {
    msg << (first ? "" : ", ") << count << " " << status;
    first = false;
  }
  msg << ")";
  if (best) {
    const OptimiserResult& r = outcomes[*best]->result;
    result.status = r.status;
    result.best = r.best;
    result.active_constraints = r.active_constraints;
    result.sensitivities = r.sensitivities;
    msg << "; best from start " << *best << ": " << r.message;
  } else {
    result.status = OptimiserStatus::no_feasible_point;
    msg << "; no start found a feasible design";
  }
  // A multi-start cut short reports why, whatever its best start did.
  if (interruption && result.best) result.status = *interruption;
  result.message = msg.str();
  result.evaluations = static_cast<int>(visited.size());
  result.simulations = problem.simulations() - simulations0;
  result.wall_time_s = seconds_between(t0, Clock::now());
  return result;
}

}  // namespace pistonopt
