// The NLopt driver of optim/drivers.h (NLopt 2.7.1, C++ API).
//
// Algorithms with native inequality constraints get one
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

#include <algorithm>
#include <cmath>
#include <nlopt.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "optim/driver_internal.h"

namespace pistonopt::driver_detail {
namespace {

// Penalty continuation of LN_BOBYQA / LN_SBPLX (see above).
constexpr int kPenaltyIncreases = 4;
constexpr double kPenaltyGrowth = 10.0;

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

// How one round of NLopt ended.
struct RoundEnd {
  OptimiserStatus status = OptimiserStatus::not_run;
  std::string text;  // for the message
};

// Bounds, first steps, tolerances and limits of round `round` (0-based) of
// `opt`, its local optimiser (AUGLAG) and its seed (GN_ISRES).
void configure_round(nlopt::opt& opt, const DriverOptions& options, Tracker& t, int round) {
  const DesignProblem& problem = t.problem();
  const std::size_t n = problem.dimension();
  const auto lo = problem.lower();
  const auto hi = problem.upper();
  const nlopt::algorithm algorithm = opt.get_algorithm();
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
  if (algorithm == nlopt::AUGLAG) {
    nlopt::opt local(nlopt::LN_NELDERMEAD, static_cast<unsigned>(n));
    local.set_initial_step(step);
    local.set_xtol_rel(options.xtol_rel);
    local.set_ftol_rel(options.ftol_rel);
    opt.set_local_optimizer(local);
  }
  // NLopt's generator is per thread in the Debian build (thread-local state;
  // global in builds without TLS): seeded right before each run.
  if (algorithm == nlopt::GN_ISRES) nlopt::srand(options.seed);
}

// Runs `opt` from x (replaced by the point it returns); NLopt's result or
// exception as a status. Rethrows what an evaluation threw.
RoundEnd optimise(nlopt::opt& opt, Tracker& t, std::vector<double>& x) {
  RoundEnd end;
  double value = 0.0;
  try {
    const nlopt::result r = opt.optimize(x, value);
    end = {nlopt_status(r), nlopt_result_text(r)};
  } catch (const nlopt::roundoff_limited&) {
    end = {OptimiserStatus::roundoff_limited, "roundoff limited (the point is usable)"};
  } catch (const nlopt::forced_stop&) {
    t.rethrow_if_failed();
    const OptimiserStatus status = t.interruption().value_or(OptimiserStatus::forced_stop);
    end = {status, interruption_text(status)};
  } catch (const std::invalid_argument& e) {
    t.rethrow_if_failed();
    end = {OptimiserStatus::failure,
           std::string("NLopt rejected its arguments (") + e.what() + ")"};
  } catch (const std::runtime_error& e) {
    t.rethrow_if_failed();
    end = {OptimiserStatus::failure, std::string("NLopt failed (") + e.what() + ")"};
  }
  t.rethrow_if_failed();
  return end;
}

// One round: an own nlopt::opt (never shared between threads) with the
// problem's constraints, or the quadratic penalty of weight `weight`, from x.
RoundEnd run_round(const DriverOptions& options, nlopt::algorithm algorithm, bool penalised,
                   double weight, int round, Tracker& t, std::vector<double>& x) {
  const std::size_t m = t.problem().constraint_count();
  nlopt::opt opt(algorithm, static_cast<unsigned>(t.problem().dimension()));
  NloptRound data{&t, &opt, penalised, weight};
  std::vector<NloptConstraint> constraints(m);
  opt.set_min_objective(nlopt_objective, &data);
  if (!penalised) {
    for (std::size_t i = 0; i < m; ++i) {
      constraints[i] = {&data, i};
      opt.add_inequality_constraint(nlopt_constraint, &constraints[i], 0.0);
    }
  }
  configure_round(opt, options, t, round);
  return optimise(opt, t, x);
}

}  // namespace

void run_nlopt(const DriverOptions& options, Tracker& t, OptimiserResult& result) {
  DesignProblem& problem = t.problem();
  const std::size_t m = problem.constraint_count();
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
  RoundEnd end;
  for (int round = 0; round < rounds; ++round) {
    if (t.interrupted()) {
      end = {*t.interruption(), interruption_text(*t.interruption())};
      break;
    }
    if (t.remaining_budget() <= 0) {
      end = {OptimiserStatus::max_evaluations, "evaluation budget used"};
      break;
    }
    ++rounds_run;
    end = run_round(options, algorithm, penalised, weight, round, t, x);
    // Re-check the returned point (only if evaluated: no simulation after a stop).
    std::optional<Evaluation> returned;
    if (t.was_visited(x)) returned = t.evaluate_only(x);
    if (!penalised || m == 0) break;
    if (end.status != OptimiserStatus::converged &&
        end.status != OptimiserStatus::roundoff_limited) {
      break;
    }
    if (!returned || max_violation(problem, *returned) <= problem.feasibility_tolerance()) break;
    if (round + 1 == rounds) break;
    weight *= kPenaltyGrowth;
  }

  result.status = end.status;
  std::ostringstream msg;
  msg << "NLopt " << (auglag ? "AUGLAG with LN_NELDERMEAD" : to_string(options.algorithm)) << ": "
      << end.text << " after " << t.requested() << " designs";
  if (penalised && m > 0) {
    msg << "; quadratic penalty, " << rounds_run << " round" << (rounds_run == 1 ? "" : "s")
        << ", final weight " << format_double(weight);
  }
  msg << note;
  result.message = msg.str();
}

}  // namespace pistonopt::driver_detail
