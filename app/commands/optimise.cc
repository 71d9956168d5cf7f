#include "app/commands/optimise.h"

#include <chrono>
#include <memory>
#include <utility>

#include "app/fingerprint.h"
#include "app/history.h"
#include "optim/driver_library.h"
#include "optim/drivers.h"
#include "optim/near_optimal.h"
#include "optim/operating_map.h"
#include "optim/piston_evaluator.h"
#include "optim/sensitivity.h"

namespace pistonopt {

WarmStartEvaluator design_evaluator(const OptimiseConfig& config) {
  std::vector<double> initial;
  for (const auto& v : config.variables) initial.push_back(v.initial);
  // The baseline's orbit starts a design given no start: every design with
  // "baseline", one evaluated before any other with "nearest" (both defaults).
  const bool anchor = config.warm_start != WarmStartMode::none;
  if (!config.operating_points.empty()) {
    OperatingMapEvaluator map(config.operating_points, config.variables, config.over_points);
    if (anchor) map.set_warm_start_anchor(initial);
    return map;
  }
  PistonEvaluator piston(config.base_model, config.variables);
  if (anchor) piston.set_warm_start_anchor(initial);
  return piston;
}

RecordedProblem::RecordedProblem(const OptimiseConfig& config, const OptimiseRunOptions& options) {
  std::vector<std::string> keys;
  for (const auto& v : config.variables) keys.push_back(v.key);

  HistoryContents previous;
  if (options.resume) {
    if (options.history.empty()) throw HistoryError("resume needs a history file");
    previous = read_history(options.history, keys);
    check_fingerprint(options.history, run_fingerprint(config));
    if (!previous.note.empty() && options.note) options.note(previous.note);
  }

  WarmStartEvaluator evaluator = options.evaluator;
  if (!evaluator) evaluator = design_evaluator(config);
  if (warm_start_of(config, options.pareto) == WarmStartMode::nearest) {
    problem_ = std::make_unique<DesignProblem>(config.variables, config.objective,
                                               config.constraints, config.linear_constraints,
                                               FromNearest{std::move(evaluator)});
  } else {
    problem_ = std::make_unique<DesignProblem>(
        config.variables, config.objective, config.constraints, config.linear_constraints,
        DesignEvaluator([evaluator](const std::vector<double>& x) { return evaluator(x, {}); }));
  }
  problem_->preload(previous.evaluations);
  preloaded_ = static_cast<int>(previous.evaluations.size());
  if (preloaded_ > 0 && options.note) {
    options.note("resuming with " + std::to_string(preloaded_) + " evaluations from " +
                 options.history.string());
  }

  if (!options.history.empty()) {
    if (options.history.has_parent_path()) {
      std::filesystem::create_directories(options.history.parent_path());
    }
    // A row cut short by a killed run goes before new rows are appended.
    if (options.resume) std::filesystem::resize_file(options.history, previous.valid_bytes);
    if (!options.resume) write_fingerprint(options.history, run_fingerprint(config));
    history_ = std::make_unique<HistoryWriter>(
        options.history, history_layout(config.variables, config.operating_points), options.resume);
  }
  HistoryWriter* history = history_.get();
  problem_->set_observer([history, progress = options.progress](const Evaluation& e) {
    if (history != nullptr) history->append(e);
    if (progress) progress(e);
  });
}

OptimiseOutcome run_optimise(const OptimiseConfig& config, const OptimiseRunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  // Ceres is in the drivers plug-in: one that cannot be loaded stops the run
  // before anything is written.
  if (config.driver.algorithm == Algorithm::ceres) driver_library();
  RecordedProblem recorded(config, options);
  DesignProblem& problem = recorded.problem();
  const int preloaded = recorded.preloaded();

  // The baseline first: evaluation #1 of a fresh history.
  const Evaluation baseline = problem.evaluate(problem.initial());
  OptimiseOutcome outcome;
  outcome.result = run_multistart(problem, config.driver, options.stop);
  // The slopes at the optimum and what each active limit and bound costs
  // (2 evaluations per variable around it).
  OptimiserResult& result = outcome.result;
  const bool stopped = options.stop && options.stop();
  if (result.best && !stopped) {
    outcome.sensitivity =
        optimum_sensitivity(problem, *result.best, active_constraints(*result.best));
    if (outcome.sensitivity->ok) result.sensitivities = outcome.sensitivity->d_objective_d_limit;
  }
  outcome.evaluations = problem.evaluations();
  if (result.best) {
    outcome.near_optimal =
        near_optimal_set(outcome.evaluations, *result.best, config.near_optimal_fraction);
  }
  outcome.baseline = baseline;  // as stored (with its wall time)
  for (const auto& e : outcome.evaluations) {
    if (e.x == baseline.x) outcome.baseline = e;
  }
  outcome.simulations = problem.simulations();
  outcome.preloaded = preloaded;
  outcome.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return outcome;
}

}  // namespace pistonopt
