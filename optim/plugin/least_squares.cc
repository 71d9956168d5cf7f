// Ceres 2.1 for the least-squares driver (optim/ceres_driver.cc has the design
// problem's residuals): trust region (Levenberg-Marquardt) with Levenberg's
// damping mu * I, dense QR, central differences, silent, one thread; an
// IterationCallback ends the run when keep_going() says so.
#include <ceres/ceres.h>

#include <algorithm>

#include "optim/plugin/plugin_parts.h"

namespace pistonopt::plugin {
namespace {

class ResidualFunctor {
 public:
  explicit ResidualFunctor(const Residuals& residuals) : residuals_(residuals) {}
  bool operator()(double const* const* parameters, double* residuals) const {
    return residuals_(parameters[0], residuals);
  }

 private:
  const Residuals& residuals_;
};

class Monitor : public ceres::IterationCallback {
 public:
  explicit Monitor(const std::function<bool()>& keep_going) : keep_going_(keep_going) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    return keep_going_() ? ceres::SOLVER_CONTINUE : ceres::SOLVER_ABORT;
  }

 private:
  const std::function<bool()>& keep_going_;
};

ceres::Solver::Options solver_options(const LeastSquaresProblem& p, Monitor* monitor) {
  ceres::Solver::Options solver;
  solver.minimizer_type = ceres::TRUST_REGION;
  solver.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.min_lm_diagonal = 1.0;  // D = I: Levenberg damping
  solver.max_lm_diagonal = 1.0;
  solver.max_num_iterations = p.max_iterations;
  solver.function_tolerance = p.function_tolerance;
  solver.parameter_tolerance = p.parameter_tolerance;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  solver.minimizer_progress_to_stdout = false;
  if (p.time_limit_s) solver.max_solver_time_in_seconds = *p.time_limit_s;
  solver.callbacks.push_back(monitor);
  return solver;
}

LeastSquaresOutcome::End end_of(ceres::TerminationType type) {
  switch (type) {
    case ceres::CONVERGENCE:
    case ceres::USER_SUCCESS:
      return LeastSquaresOutcome::End::converged;
    case ceres::NO_CONVERGENCE:
      return LeastSquaresOutcome::End::iteration_limit;
    default:
      return LeastSquaresOutcome::End::failure;
  }
}

}  // namespace

LeastSquaresOutcome least_squares(const LeastSquaresProblem& p, const Residuals& residuals,
                                  const std::function<bool()>& keep_going) {
  const int n = static_cast<int>(p.start.size());
  ceres::NumericDiffOptions diff;
  diff.relative_step_size = p.relative_step;
  auto* cost = new ceres::DynamicNumericDiffCostFunction<ResidualFunctor, ceres::CENTRAL>(
      new ResidualFunctor(residuals), ceres::TAKE_OWNERSHIP, diff);
  cost->AddParameterBlock(n);
  cost->SetNumResiduals(p.residuals);

  LeastSquaresOutcome out;
  out.solution = p.start;
  ceres::Problem problem;
  problem.AddResidualBlock(cost, nullptr, out.solution.data());
  for (int j = 0; j < n; ++j) {
    problem.SetParameterLowerBound(out.solution.data(), j, p.lower);
    problem.SetParameterUpperBound(out.solution.data(), j, p.upper);
  }
  Monitor monitor(keep_going);
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options(p, &monitor), &problem, &summary);
  out.end = end_of(summary.termination_type);
  out.message = summary.message;
  out.successful_steps = std::max(0, summary.num_successful_steps);
  out.unsuccessful_steps = std::max(0, summary.num_unsuccessful_steps);
  return out;
}

std::string ceres_version() { return CERES_VERSION_STRING; }

}  // namespace pistonopt::plugin
