// Optimisation drivers over a DesignProblem (optim/design_problem.h):
//  - NLopt (C++ API, 2.7.1): LN_COBYLA (default), LN_BOBYQA, LN_SBPLX,
//    LN_NELDERMEAD (constraints through AUGLAG), GN_ORIG_DIRECT_L, GN_ISRES;
//  - Ceres (2.1): the design search as a bounded least-squares problem with
//    numeric (central-difference) derivatives and smooth constraint penalties;
//  - multi-start: the local driver from the initial point plus starts - 1
//    space-filling points (seeded), in parallel on `jobs` threads.
// Every driver keeps the best feasible point it has seen itself (NLopt's COBYLA
// may return the last point), re-checks the returned point's feasibility, and
// turns NLopt's roundoff_limited / forced_stop into a status with a usable point.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "optim/design_problem.h"

namespace pistonopt {

// The drivers; to_string gives the names of the optimisation files ("LN_COBYLA", ...).
enum class Algorithm {
  ln_cobyla,         // "LN_COBYLA"
  ln_bobyqa,         // "LN_BOBYQA"
  ln_sbplx,          // "LN_SBPLX"
  ln_neldermead,     // "LN_NELDERMEAD" (through AUGLAG)
  gn_orig_direct_l,  // "GN_ORIG_DIRECT_L"
  gn_isres,          // "GN_ISRES"
  ceres,             // "ceres"
};
const char* to_string(Algorithm algorithm);
// The algorithm named `text` (as to_string writes it), if any.
std::optional<Algorithm> parse_algorithm(std::string_view text);
// Every algorithm, in declaration order.
const std::vector<Algorithm>& driver_algorithms();

struct DriverOptions {
  Algorithm algorithm = Algorithm::ln_cobyla;
  double initial_step = 0.1;  // initial step, fraction of each variable's range
  double xtol_rel = 1e-4;     // relative tolerance on the design
  double ftol_rel = 1e-6;     // relative tolerance on the objective
  int max_evaluations = 200;  // per start
  double max_time_s = 0.0;    // wall-clock limit of the whole run; 0: none
  int starts = 1;             // multi-start: 1 = the initial point only
  unsigned seed = 1;          // space-filling points of the multi-start
  int jobs = 1;               // starts run in parallel
  // Ceres least squares: residuals sqrt(objective / reference) and
  // sqrt(weight) * softplus-smoothed constraint violations.
  double ceres_relative_step = 1e-3;  // central-difference step, fraction of each range
  double penalty_weight = 100.0;
  double reference_objective = 0.0;  // 0: the initial design's objective
  // Validates; throws std::invalid_argument naming the field.
  void validate() const;
};

// One local run from `start` (clipped into the bounds). `stop` is polled between
// evaluations; returning true ends the run with status forced_stop.
OptimiserResult run_driver(DesignProblem& problem, const DriverOptions& options,
                           const std::vector<double>& start,
                           const std::function<bool()>& stop = {});

// The initial point plus options.starts - 1 scrambled-Sobol (or LHS) points,
// seeded by options.seed, each a run_driver; the best feasible over all starts.
// The start points depend only on the seed, so results are the same for any
// options.jobs.
OptimiserResult run_multistart(DesignProblem& problem, const DriverOptions& options,
                               const std::function<bool()>& stop = {});

}  // namespace pistonopt
