#include "optim/sensitivity.h"

#include <Eigen/Dense>
#include <cmath>
#include <limits>

namespace pistonopt {
namespace {

// d c / d limit of constraint i (see the header).
double constraint_per_limit(const DesignProblem& problem, std::size_t i) {
  const auto& figures = problem.figure_constraints();
  if (i < figures.size()) {
    const FigureConstraint& c = figures[i];
    return c.upper ? -1.0 / c.value_scale() : 1.0 / c.value_scale();
  }
  return -1.0 / problem.linear_constraints()[i - figures.size()].scale;
}

}  // namespace

std::vector<std::size_t> active_constraints(const Evaluation& e, double tolerance) {
  std::vector<std::size_t> active;
  for (std::size_t i = 0; i < e.constraints.size(); ++i) {
    if (std::abs(e.constraints[i]) <= tolerance) active.push_back(i);
  }
  return active;
}

OptimumSensitivity optimum_sensitivity(DesignProblem& problem, const Evaluation& optimum,
                                       const std::vector<std::size_t>& active,
                                       const SensitivityOptions& options) {
  const std::size_t n = problem.dimension();
  const std::vector<double> lower = problem.lower(), upper = problem.upper();
  OptimumSensitivity out;

  // Gradients of the objective (row 0) and of the active constraints' values c.
  Eigen::MatrixXd gradient(active.size() + 1, n);
  std::vector<int> bound_sign(n, 0);  // +1 at an upper bound, -1 at a lower one
  for (std::size_t j = 0; j < n; ++j) {
    const double range = upper[j] - lower[j];
    const double h = options.relative_step * range;
    const double x = optimum.x[j];
    if (upper[j] - x <= options.active_tolerance * range) bound_sign[j] = 1;
    if (x - lower[j] <= options.active_tolerance * range) bound_sign[j] = -1;
    std::vector<double> forward = optimum.x, backward = optimum.x;
    forward[j] = std::min(x + h, upper[j]);
    backward[j] = std::max(x - h, lower[j]);
    const Evaluation f = problem.evaluate(forward);
    const Evaluation b = problem.evaluate(backward);
    if (!f.result.ok || !b.result.ok || !(forward[j] > backward[j])) return out;
    const double step = forward[j] - backward[j];
    gradient(0, static_cast<Eigen::Index>(j)) = (f.objective - b.objective) / step;
    for (std::size_t k = 0; k < active.size(); ++k) {
      gradient(static_cast<Eigen::Index>(k + 1), static_cast<Eigen::Index>(j)) =
          (f.constraints.at(active[k]) - b.constraints.at(active[k])) / step;
    }
  }

  // Stationarity: [grad c_active, +-e_bounds] [lambda; mu] = -grad f.
  std::size_t bounds = 0;
  for (const int sign : bound_sign) bounds += sign != 0 ? 1 : 0;
  Eigen::MatrixXd system(n, active.size() + bounds);
  for (std::size_t k = 0; k < active.size(); ++k) {
    system.col(static_cast<Eigen::Index>(k)) =
        gradient.row(static_cast<Eigen::Index>(k + 1)).transpose();
  }
  std::size_t column = active.size();
  for (std::size_t j = 0; j < n; ++j) {
    if (bound_sign[j] == 0) continue;
    system.col(static_cast<Eigen::Index>(column)).setZero();
    system(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(column)) = bound_sign[j];
    ++column;
  }
  const Eigen::VectorXd multipliers =
      system.cols() > 0
          ? Eigen::VectorXd(system.colPivHouseholderQr().solve(-gradient.row(0).transpose()))
          : Eigen::VectorXd();

  out.ok = true;
  out.active = active;
  for (std::size_t j = 0; j < n; ++j) {
    out.objective_gradient.push_back(gradient(0, static_cast<Eigen::Index>(j)));
  }
  for (std::size_t k = 0; k < active.size(); ++k) {
    // c moves by constraint_per_limit per unit of the limit and by its
    // negative per unit of the constrained quantity.
    const double per_limit = constraint_per_limit(problem, active[k]);
    std::vector<double> g;
    for (std::size_t j = 0; j < n; ++j) {
      g.push_back(-gradient(static_cast<Eigen::Index>(k + 1), static_cast<Eigen::Index>(j)) /
                  per_limit);
    }
    out.constraint_gradients.push_back(std::move(g));
    const double lambda = multipliers(static_cast<Eigen::Index>(k));
    out.d_objective_d_limit.push_back(
        std::isfinite(lambda) ? lambda * per_limit : std::numeric_limits<double>::quiet_NaN());
  }
  column = active.size();
  for (std::size_t j = 0; j < n; ++j) {
    out.bound_side.push_back(bound_sign[j]);
    double d = std::numeric_limits<double>::quiet_NaN();
    if (bound_sign[j] != 0) d = -multipliers(static_cast<Eigen::Index>(column++)) * bound_sign[j];
    out.d_objective_d_bound.push_back(d);
  }
  return out;
}

}  // namespace pistonopt
