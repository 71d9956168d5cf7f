// The Ceres driver of optim/drivers.h (Ceres 2.1).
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
// evaluation budget. Ceres itself is called in the drivers plug-in
// (optim/driver_library.h, optim/plugin/least_squares.cc).

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "optim/driver_internal.h"
#include "optim/driver_library.h"

namespace pistonopt::driver_detail {
namespace {

// softplus_k(c) = log(1 + exp(k c)) / k, a smooth max(0, c) whose rounding
// extends over about 1/k = 1 % of a limit.
constexpr double kSoftplusSharpness = 100.0;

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

// r_0 = sqrt(f / f_ref), r_i = sqrt(w) softplus(c_i); false for a design that
// cannot be evaluated (a failed tracker, the budget used, an interruption).
class CeresResiduals {
 public:
  CeresResiduals(Tracker& tracker, const DesignScaling& scaling, double reference, double weight)
      : tracker_(tracker),
        scaling_(scaling),
        reference_(reference),
        sqrt_weight_(std::sqrt(weight)) {}

  bool operator()(const double* u, double* residuals) const {
    Tracker& t = tracker_;
    try {
      if (t.failed()) return false;
      const std::vector<double> design = scaling_.design(u);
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

// The reference objective f_ref (positive: the residual is sqrt(f / f_ref)),
// set as the tracker's reference.
double positive_reference(const DriverOptions& options, Tracker& t, std::string& note) {
  const double reference = reference_objective(t, options, note);
  if (!(reference > 0.0)) {
    throw std::invalid_argument("ceres driver: the reference objective " +
                                format_double(reference) +
                                " must be positive (residual sqrt(objective / reference))");
  }
  t.set_reference(reference);
  return reference;
}

LeastSquaresProblem least_squares_problem(const DriverOptions& options, const Tracker& t,
                                          std::vector<double> u0, std::size_t m) {
  LeastSquaresProblem p;
  const std::size_t n = u0.size();
  p.start = std::move(u0);
  p.residuals = static_cast<int>(m + 1);
  p.lower = 1.0;
  p.upper = 2.0;
  p.relative_step = options.ceres_relative_step;
  p.max_iterations = std::max(1, options.max_evaluations / (2 * static_cast<int>(n) + 1));
  p.function_tolerance = options.ftol_rel;
  p.parameter_tolerance = options.xtol_rel;
  if (t.has_deadline()) p.time_limit_s = std::max(t.remaining_time_s(), 1e-3);
  return p;
}

OptimiserStatus ceres_status(const Tracker& t, const LeastSquaresOutcome& outcome) {
  if (t.interruption()) return *t.interruption();
  if (t.has_deadline() && t.remaining_time_s() <= 0.0) return OptimiserStatus::max_time;
  switch (outcome.end) {
    case LeastSquaresOutcome::End::converged:
      return OptimiserStatus::converged;
    case LeastSquaresOutcome::End::iteration_limit:
      return OptimiserStatus::max_evaluations;
    case LeastSquaresOutcome::End::failure:
      break;
  }
  return OptimiserStatus::failure;
}

std::string ceres_message(OptimiserStatus status, const Tracker& t,
                          const LeastSquaresOutcome& outcome, const std::string& note) {
  std::ostringstream msg;
  msg << "Ceres: ";
  if (status == OptimiserStatus::forced_stop || status == OptimiserStatus::max_time ||
      (status == OptimiserStatus::max_evaluations && t.interruption())) {
    msg << interruption_text(status);  // Ceres' own message says "callback aborted"
  } else {
    msg << outcome.message;
  }
  msg << "; " << outcome.successful_steps << " successful and " << outcome.unsuccessful_steps
      << " unsuccessful steps, " << t.requested() << " designs" << note;
  return msg.str();
}

}  // namespace

void run_ceres(const DriverOptions& options, Tracker& t, OptimiserResult& result) {
  const DriverLibrary& library = driver_library();
  DesignProblem& problem = t.problem();
  std::string note;
  const double reference = positive_reference(options, t, note);
  const DesignScaling scaling(problem, t.start());
  const CeresResiduals residuals(t, scaling, reference, options.penalty_weight);
  const std::function<bool()> keep_going = [&t] { return !(t.failed() || t.interrupted()); };
  const LeastSquaresOutcome outcome = library.least_squares(
      least_squares_problem(options, t, scaling.u0(), problem.constraint_count()),
      [&residuals](const double* u, double* r) { return residuals(u, r); }, keep_going);
  t.rethrow_if_failed();

  result.status = ceres_status(t, outcome);
  // Re-check the returned point (only if evaluated).
  const std::vector<double> x = scaling.design(outcome.solution.data());
  if (t.was_visited(x)) t.evaluate_only(x);
  result.message = ceres_message(result.status, t, outcome, note);
}

}  // namespace pistonopt::driver_detail
