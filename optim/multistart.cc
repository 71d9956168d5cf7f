// run_multistart of optim/drivers.h: the local driver from the initial design
// and from starts - 1 space-filling points, in parallel, the best feasible
// answer over all starts.
#include <atomic>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "optim/driver_internal.h"
#include "optim/parallel.h"
#include "optim/sobol.h"

namespace pistonopt {
namespace {

using driver_detail::Clock;
using driver_detail::Deadline;
using driver_detail::RunOutcome;

// The initial design, then starts - 1 space-filling points (seeded), clipped
// into the bounds.
std::vector<std::vector<double>> start_points(const DesignProblem& problem,
                                              const DriverOptions& options) {
  const std::size_t n = problem.dimension();
  const auto starts = static_cast<std::size_t>(options.starts);
  std::vector<std::vector<double>> points{driver_detail::clipped(problem, problem.initial())};
  if (starts > 1) {
    const auto lo = problem.lower();
    const auto hi = problem.upper();
    for (auto unit : space_filling_points(starts - 1, n, options.seed)) {
      for (std::size_t j = 0; j < n; ++j) unit[j] = lo[j] + unit[j] * (hi[j] - lo[j]);
      points.push_back(driver_detail::clipped(problem, unit));
    }
  }
  return points;
}

// One run_one per start on options.jobs threads. Each start is independent of
// the others' timing (its own optimiser, the shared cache returns the same
// values), so the outcomes do not depend on jobs. An exception of any start
// stops the others at their next evaluation and reaches the caller.
std::vector<std::optional<RunOutcome>> run_starts(DesignProblem& problem,
                                                  const DriverOptions& options,
                                                  const std::vector<std::vector<double>>& points,
                                                  const std::function<bool()>& stop,
                                                  Deadline deadline) {
  std::vector<std::optional<RunOutcome>> outcomes(points.size());
  std::atomic<bool> abort{false};
  std::mutex stop_mutex;  // the caller's stop is called from one thread at a time
  const std::function<bool()> any_stop = [&]() {
    if (abort.load()) return true;
    if (!stop) return false;
    const std::lock_guard<std::mutex> lock(stop_mutex);
    return stop();
  };
  parallel_for(static_cast<int>(points.size()), options.jobs, [&](int i) {
    const auto k = static_cast<std::size_t>(i);
    DriverOptions start_options = options;
    // ISRES: one seed per start, options.seed + k (start 0 is run_driver's run).
    start_options.seed = options.seed + static_cast<unsigned>(k);
    try {
      outcomes[k] = driver_detail::run_one(problem, start_options, points[k], any_stop, deadline);
    } catch (...) {
      abort = true;  // the running starts stop at their next evaluation
      throw;
    }
  });
  return outcomes;
}

// "4 starts (1 converged, 3 max_evaluations)": the statuses by name, alphabetically.
std::string starts_text(const std::vector<std::optional<RunOutcome>>& outcomes) {
  std::map<std::string, int> statuses;
  for (const auto& outcome : outcomes) {
    if (outcome) ++statuses[to_string(outcome->result.status)];
  }
  std::ostringstream msg;
  msg << outcomes.size() << " starts (";
  bool first = true;
  for (const auto& [status, count] : statuses) {
    msg << (first ? "" : ", ") << count << " " << status;
    first = false;
  }
  msg << ")";
  return msg.str();
}

// The result of the best start (the least objective; the first on a tie), the
// designs of all starts, and the interruption of a run cut short.
OptimiserResult combine(const DriverOptions& options,
                        const std::vector<std::optional<RunOutcome>>& outcomes) {
  OptimiserResult result;
  result.driver =
      "multistart(" + std::to_string(outcomes.size()) + ")x" + driver_detail::driver_name(options);
  std::set<std::vector<double>> visited;
  std::optional<std::size_t> best;
  std::optional<OptimiserStatus> interruption;
  for (std::size_t k = 0; k < outcomes.size(); ++k) {
    if (!outcomes[k]) continue;
    const OptimiserResult& r = outcomes[k]->result;
    visited.insert(outcomes[k]->visited.begin(), outcomes[k]->visited.end());
    if (outcomes[k]->cut_short) interruption = outcomes[k]->cut_short;
    if (r.best && (!best || r.best->objective < outcomes[*best]->result.best->objective)) best = k;
  }
  std::string message = starts_text(outcomes);
  if (best) {
    const OptimiserResult& r = outcomes[*best]->result;
    result.status = r.status;
    result.best = r.best;
    result.active_constraints = r.active_constraints;
    result.sensitivities = r.sensitivities;
    message += "; best from start " + std::to_string(*best) + ": " + r.message;
  } else {
    result.status = OptimiserStatus::no_feasible_point;
    message += "; no start found a feasible design";
  }
  // A multi-start cut short reports why, whatever its best start did.
  if (interruption && result.best) result.status = *interruption;
  result.message = message;
  result.evaluations = static_cast<int>(visited.size());
  return result;
}

}  // namespace

OptimiserResult run_multistart(DesignProblem& problem, const DriverOptions& options,
                               const std::function<bool()>& stop) {
  options.validate();
  driver_detail::check_problem(problem);
  const auto t0 = Clock::now();
  const Deadline deadline = driver_detail::deadline_of(options, t0);
  const int simulations0 = problem.simulations();

  const std::vector<std::vector<double>> points = start_points(problem, options);
  const std::vector<std::optional<RunOutcome>> outcomes =
      run_starts(problem, options, points, stop, deadline);
  if (outcomes.size() == 1 && outcomes[0]) return outcomes[0]->result;

  OptimiserResult result = combine(options, outcomes);
  result.simulations = problem.simulations() - simulations0;
  result.wall_time_s = driver_detail::seconds_between(t0, Clock::now());
  return result;
}

}  // namespace pistonopt
