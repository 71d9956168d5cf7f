#include "app/commands/pareto_run.h"

#include <chrono>

#include "optim/driver_library.h"
#include "optim/pareto.h"

namespace pistonopt {

ParetoOutcome run_pareto(const OptimiseConfig& config, const OptimiseRunOptions& options,
                         const std::function<void(const std::string&)>& lines) {
  const auto start = std::chrono::steady_clock::now();
  // NSGA-II and the hypervolume are in the drivers plug-in: one that cannot be
  // loaded stops the run before anything is written.
  driver_library();
  OptimiseRunOptions front_options = options;
  front_options.pareto = true;
  RecordedProblem recorded(config, front_options);
  DesignProblem& problem = recorded.problem();

  ParetoOutcome outcome;
  outcome.baseline = problem.evaluate(problem.initial());
  ParetoRunHooks hooks;
  hooks.stop = options.stop;
  hooks.progress = lines;
  outcome.front = compute_pareto_front(problem, config.pareto, config.driver, hooks);
  outcome.evaluations = problem.evaluations();
  for (const auto& e : outcome.evaluations) {
    if (e.x == outcome.baseline.x) outcome.baseline = e;  // as stored (with its wall time)
  }
  if (outcome.baseline.feasible) {
    const std::vector<double> base = {outcome.baseline.objective,
                                      second_objective(config.pareto, outcome.baseline)};
    for (std::size_t i = 0; i < outcome.front.front.size(); ++i) {
      const std::vector<double> point = {outcome.front.front[i].objective,
                                         second_objective(config.pareto, outcome.front.front[i])};
      if (dominates(point, base)) outcome.dominating.push_back(i);
    }
  }
  outcome.simulations = problem.simulations();
  outcome.preloaded = recorded.preloaded();
  outcome.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return outcome;
}

}  // namespace pistonopt
