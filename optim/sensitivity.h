// Sensitivities of an optimum to its active constraints: how much the optimal
// objective moves per unit of a constraint's limit, d(objective*)/d(limit), in
// the objective's unit per the limit's unit.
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
// a linear constraint a.x <= b counts b as its limit. The evaluations go
// through the problem (its cache, its observer), 2 per variable at most.
#pragma once

#include <cstddef>
#include <vector>

#include "optim/design_problem.h"

namespace pistonopt {

struct SensitivityOptions {
  double relative_step = 1e-3;     // difference step, fraction of each variable's range
  double active_tolerance = 1e-3;  // |c_i| below this: active; |x - bound| / range likewise
};

// d(objective*) / d(limit) of each constraint in `active` (indices into the
// problem's constraints: figure constraints first, then linear ones), in that
// order. NaN for all of them when a difference evaluation fails.
std::vector<double> limit_sensitivities(DesignProblem& problem, const Evaluation& optimum,
                                        const std::vector<std::size_t>& active,
                                        const SensitivityOptions& options = {});

// The indices of the constraints active at an evaluation.
std::vector<std::size_t> active_constraints(const Evaluation& e, double tolerance = 1e-3);

}  // namespace pistonopt
