// The pieces of the drivers (optim/drivers.h) shared by their files, not part
// of the API: drivers.cc (names, options, run_driver and one run of one
// driver), nlopt_driver.cc, ceres_driver.cc, multistart.cc, and the Tracker of
// optim/best_tracker.h.
//
// How the drivers treat the design problem (see also README, "Drivers"):
// every driver evaluates through a Tracker and answers with the best feasible
// design it has seen. Values handed to an optimiser are always finite. A
// failed design (the simulation did not give a result) has no objective: the
// optimiser sees Tracker::failure_value(), worse than anything it has seen,
// and +1 (one limit's worth of violation) for every figure constraint; linear
// constraints keep their value. The evaluation budget counts distinct designs
// the optimiser asks for and is a hard limit; the reference design does not
// count. Exceptions thrown while evaluating (a failing history writer,
// bad_alloc) are caught in the optimiser's callback, the optimiser is stopped,
// and the exception is rethrown after it returns.
#pragma once

#include <functional>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "optim/best_tracker.h"
#include "optim/drivers.h"

namespace pistonopt::driver_detail {

// Six significant digits, for messages.
std::string format_double(double value);

// The constraint values an optimiser sees: finite, +1 for every figure
// constraint of a failed design, linear constraints from the geometry.
std::vector<double> constraint_values(const DesignProblem& problem, const Evaluation& e);

// x clipped into the problem's bounds.
std::vector<double> clipped(const DesignProblem& problem, const std::vector<double>& x);

// Throws std::invalid_argument for a problem without variables or with bounds
// that are not finite with lower < upper.
void check_problem(const DesignProblem& problem);

// The reference objective: the option, else the initial design's objective
// (evaluated through the tracker, so it counts as seen), else 1 (with a note
// for the message).
double reference_objective(Tracker& tracker, const DriverOptions& options, std::string& note);

// "time limit reached", "evaluation budget used" or "stopped on request".
std::string interruption_text(OptimiserStatus reason);

// "nlopt:LN_COBYLA", "nlopt:AUGLAG+LN_NELDERMEAD", "ceres".
std::string driver_name(const DriverOptions& options);

// The end of a run: the driver's status and message in `result` (the best
// point, counts and times are filled in by run_one).
void run_nlopt(const DriverOptions& options, Tracker& t, OptimiserResult& result);
void run_ceres(const DriverOptions& options, Tracker& t, OptimiserResult& result);

struct RunOutcome {
  OptimiserResult result;
  std::set<std::vector<double>> visited;
  std::optional<OptimiserStatus> cut_short;  // forced_stop or max_time when ended early
};

// One run of options.algorithm from `start` (clipped into the bounds), with
// the best feasible point it saw and its active constraints.
RunOutcome run_one(DesignProblem& problem, const DriverOptions& options,
                   const std::vector<double>& start, const std::function<bool()>& stop,
                   Deadline deadline);

// t0 + options.max_time_s, or none for no limit.
Deadline deadline_of(const DriverOptions& options, Clock::time_point t0);

}  // namespace pistonopt::driver_detail
