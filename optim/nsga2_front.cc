// NSGA-II (pagmo2, in the drivers plug-in: optim/driver_library.h) for the
// Pareto front of optim/pareto_front.h.
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "optim/driver_library.h"
#include "optim/parallel.h"
#include "optim/pareto_internal.h"

namespace pistonopt::pareto_detail {
namespace {

// Penalised objectives: a feasible design keeps its two objectives; any other
// gets kInfeasible * (1 + total violation) in both, so every feasible design
// dominates every infeasible one and less violation dominates more (a failed
// simulation counts 1000 limits' worth).
constexpr double kInfeasible = 1e20;
constexpr double kFailedViolation = 1e3;

std::vector<double> penalised(const ParetoOptions& options, const Evaluation& e, double tolerance) {
  const std::optional<double> second = second_figure(options, e);
  if (e.feasible && second) {
    return {e.objective, options.maximise ? -*second : *second};
  }
  double violation = (e.result.ok && second) ? 0.0 : kFailedViolation;
  for (const double c : e.constraints) {
    if (c > tolerance && std::isfinite(c)) violation += c;
  }
  const double f = kInfeasible * (1.0 + violation);
  return {f, f};
}

// The penalised objectives of designs stacked row by row, on `jobs` threads of
// our own (not TBB's pool), so --jobs means what it says; the values do not
// depend on the thread that computes them.
std::vector<double> batch_fitness(DesignProblem& problem, const ParetoOptions& options,
                                  const std::vector<double>& designs) {
  const std::size_t dim = problem.dimension();
  const int n = static_cast<int>(designs.size() / dim);
  std::vector<double> out(static_cast<std::size_t>(n) * 2);
  parallel_for(n, options.jobs, [&](int i) {
    const auto first = designs.begin() + static_cast<std::ptrdiff_t>(i * dim);
    const std::vector<double> x(first, first + static_cast<std::ptrdiff_t>(dim));
    const std::vector<double> f =
        penalised(options, problem.evaluate(x), problem.feasibility_tolerance());
    out[static_cast<std::size_t>(2 * i)] = f[0];
    out[static_cast<std::size_t>(2 * i + 1)] = f[1];
  });
  return out;
}

}  // namespace

void run_nsga2(DesignProblem& problem, const ParetoOptions& options, const ParetoRunHooks& hooks,
               ParetoFront& out) {
  const DriverLibrary& library = driver_library();
  Nsga2Problem spec;
  spec.lower = problem.lower();
  spec.upper = problem.upper();
  spec.population = options.population;
  spec.generations = options.generations;
  spec.seed = options.seed;
  // The baseline design replaces the first random one, so the front is at least
  // as good as the starting design.
  spec.first_design = problem.initial();
  Nsga2Hooks nsga_hooks;
  nsga_hooks.stop = hooks.stop;
  nsga_hooks.generation = [&](int generations) {
    out.generations = generations;
    if (!hooks.progress) return;
    const auto front = feasible_front(problem.evaluations(), options);
    hooks.progress("generation " + std::to_string(generations) + "/" +
                   std::to_string(options.generations) + ": " +
                   std::to_string(problem.simulations()) + " simulations, " +
                   std::to_string(front.size()) + " non-dominated feasible designs");
  };
  const Nsga2Outcome outcome = library.nsga2(
      spec,
      [&](const std::vector<double>& designs) { return batch_fitness(problem, options, designs); },
      nsga_hooks);
  out.stopped = outcome.stopped;
}

}  // namespace pistonopt::pareto_detail
