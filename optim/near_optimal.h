// How flat an optimum is: the near-optimal set of the designs an optimisation
// evaluated. A feasible design is near-optimal when its objective is within
// `fraction` of the optimum's (f <= f* + fraction |f*|); for each design
// variable the set gives the range such designs span. A wide range says the
// objective hardly cares where that variable sits near the optimum: a single
// optimal value would mislead.
#pragma once

#include <vector>

#include "optim/design_problem.h"

namespace pistonopt {

struct VariableRange {
  double lower = 0.0;
  double upper = 0.0;
};

struct NearOptimalSet {
  double fraction = 0.0;              // the relative tolerance on the objective
  double objective_limit = 0.0;       // f* + fraction |f*|
  int designs = 0;                    // near-optimal designs (the optimum included)
  std::vector<VariableRange> ranges;  // per design variable, in the problem's order
};

// The near-optimal set of `evaluations` around `optimum` (one of them, or any
// feasible evaluation with the problem's variables). fraction >= 0.
NearOptimalSet near_optimal_set(const std::vector<Evaluation>& evaluations,
                                const Evaluation& optimum, double fraction);

}  // namespace pistonopt
