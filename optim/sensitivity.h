// Sensitivities of an optimum: the gradients of the objective and of the active
// constraints, and how much the optimal objective moves per unit of each active
// constraint's limit or bound, d(objective*)/d(limit), in the objective's unit
// per the limit's unit.
//
// At a constrained optimum x* the Karush-Kuhn-Tucker conditions hold:
//   grad f(x*) + sum_i lambda_i grad c_i(x*) + sum_j mu_j (+-e_j) = 0,
// over the active constraints c_i (c_i <= 0 satisfied) and the active bounds
// (+e_j at an upper, -e_j at a lower bound). The gradients are central
// differences of the evaluations (one-sided, inwards, where a step would leave
// the bounds); the multipliers solve the stationarity equations in least
// squares. A constraint value c = (F - limit) / scale (an upper limit) moves by
// -1/scale per unit of the limit, c = (limit - F) / scale (a lower limit) by
// +1/scale, so d f* / d limit = -lambda / scale, respectively +lambda / scale;
// a linear constraint a.x <= b counts b as its limit; an upper bound x_j <= u
// moves f* by -mu_j per unit of u, a lower bound by +mu_j per unit of l. The
// evaluations go through the problem (its cache, its observer), 2 per variable.
#pragma once

#include <cstddef>
#include <vector>

#include "optim/design_problem.h"

namespace pistonopt {

struct SensitivityOptions {
  double relative_step = 1e-3;     // difference step, fraction of each variable's range
  double active_tolerance = 1e-3;  // |c_i| below this: active; |x - bound| / range likewise
};

// What the optimum says beyond its point: the local slopes and what each limit
// costs. Every slope is per unit of the design variable's key (e.g. W per mm).
struct OptimumSensitivity {
  bool ok = false;  // false when a difference evaluation failed (then nothing else is set)
  std::vector<double> objective_gradient;  // d f / d x_j
  // Per active constraint, in `active` order: the gradient of the constrained
  // quantity (the figure, or a.x of a linear constraint) in its unit, and
  // d f* / d limit in the objective's unit per the limit's unit.
  std::vector<std::size_t> active;  // the constraints' indices in the problem
  std::vector<std::vector<double>> constraint_gradients;
  std::vector<double> d_objective_d_limit;
  // Per design variable: +1 at its upper bound, -1 at its lower bound, 0 free;
  // at a bound, d f* / d bound (what moving that bound by one unit would change
  // the optimal objective by), else NaN.
  std::vector<int> bound_side;
  std::vector<double> d_objective_d_bound;
};

// The sensitivities of `optimum` with the constraints `active` (indices into
// the problem's constraints: figure constraints first, then linear ones).
// Evaluates 2 designs per variable through the problem.
OptimumSensitivity optimum_sensitivity(DesignProblem& problem, const Evaluation& optimum,
                                       const std::vector<std::size_t>& active,
                                       const SensitivityOptions& options = {});

// The indices of the constraints active at an evaluation.
std::vector<std::size_t> active_constraints(const Evaluation& e, double tolerance = 1e-3);

}  // namespace pistonopt
