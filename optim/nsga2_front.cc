// NSGA-II (pagmo2) for the Pareto front of optim/pareto_front.h.
#include <cmath>
#include <optional>
#include <pagmo/algorithms/nsga2.hpp>
#include <pagmo/bfe.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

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

struct NsgaProblem {
  DesignProblem* problem = nullptr;
  const ParetoOptions* options = nullptr;

  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    return penalised(*options, problem->evaluate(x), problem->feasibility_tolerance());
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {problem->lower(), problem->upper()};
  }
  pagmo::vector_double::size_type get_nobj() const { return 2; }
  std::string get_name() const { return "pistonopt design problem"; }
};

// Batch evaluation on `jobs` threads of our own (not TBB's pool), so --jobs
// means what it says; the values do not depend on the thread that computes them.
struct JobsBfe {
  int jobs = 1;
  pagmo::vector_double operator()(const pagmo::problem& p, const pagmo::vector_double& dvs) const {
    const NsgaProblem* udp = p.extract<NsgaProblem>();
    if (udp == nullptr) throw std::invalid_argument("JobsBfe: not a pistonopt problem");
    const std::size_t dim = p.get_nx();
    const int n = static_cast<int>(dvs.size() / dim);
    pagmo::vector_double out(static_cast<std::size_t>(n) * 2);
    parallel_for(n, jobs, [&](int i) {
      const auto first = dvs.begin() + static_cast<std::ptrdiff_t>(i * dim);
      const pagmo::vector_double f =
          udp->fitness(pagmo::vector_double(first, first + static_cast<std::ptrdiff_t>(dim)));
      out[static_cast<std::size_t>(2 * i)] = f[0];
      out[static_cast<std::size_t>(2 * i + 1)] = f[1];
    });
    return out;
  }
  std::string get_name() const { return "pistonopt threads"; }
};

}  // namespace

void run_nsga2(DesignProblem& problem, const ParetoOptions& options, const ParetoRunHooks& hooks,
               ParetoFront& out) {
  NsgaProblem udp;
  udp.problem = &problem;
  udp.options = &options;
  const pagmo::problem prob{udp};
  const pagmo::bfe batch{JobsBfe{options.jobs}};
  const double dim = static_cast<double>(problem.dimension());
  // Deb's usual settings: crossover 0.9 with index 20, one mutated variable per
  // design on average with index 20.
  pagmo::nsga2 algorithm(1u, 0.9, 20.0, 1.0 / dim, 20.0, options.seed);
  algorithm.set_bfe(batch);
  pagmo::population population(
      prob, batch, static_cast<pagmo::population::size_type>(options.population), options.seed);
  // The baseline design replaces the first random one, so the front is at least
  // as good as the starting design.
  const std::vector<double> initial = problem.initial();
  population.set_xf(0, initial, udp.fitness(initial));
  for (int g = 0; g < options.generations; ++g) {
    if (hooks.stop && hooks.stop()) {
      out.stopped = true;
      break;
    }
    population = algorithm.evolve(population);
    out.generations = g + 1;
    if (hooks.progress) {
      const auto front = feasible_front(problem.evaluations(), options);
      hooks.progress("generation " + std::to_string(g + 1) + "/" +
                     std::to_string(options.generations) + ": " +
                     std::to_string(problem.simulations()) + " simulations, " +
                     std::to_string(front.size()) + " non-dominated feasible designs");
    }
  }
}

}  // namespace pistonopt::pareto_detail
