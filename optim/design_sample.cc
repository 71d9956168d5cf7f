#include "optim/design_sample.h"

#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "optim/parallel.h"

namespace pistonopt {
namespace {

std::vector<int> grid_levels(const SampleOptions& options, int dimension) {
  if (options.levels.size() == 1) {
    return std::vector<int>(static_cast<std::size_t>(dimension), options.levels.front());
  }
  if (options.levels.size() != static_cast<std::size_t>(dimension)) {
    throw std::invalid_argument("sample: grid levels has " + std::to_string(options.levels.size()) +
                                " entries for " + std::to_string(dimension) +
                                " variables (give one or one each)");
  }
  return options.levels;
}

UnitPoints unit_designs(const SampleOptions& options, int dimension) {
  switch (options.method) {
    case SamplingMethod::sobol:
      return sobol_points(dimension, options.designs, options.seed);
    case SamplingMethod::lhs:
      return latin_hypercube_points(dimension, options.designs, options.seed);
    case SamplingMethod::grid:
      return grid_points(grid_levels(options, dimension));
    case SamplingMethod::saltelli:
      return saltelli_points(dimension, options.designs, options.seed);
    case SamplingMethod::morris:
      return morris_points(dimension, options.designs, options.morris_levels, options.seed).points;
  }
  return {};
}

// The unit-cube points in the variables' units.
std::vector<std::vector<double>> scaled(UnitPoints points,
                                        const std::vector<DesignVariable>& variables) {
  for (auto& x : points) {
    for (std::size_t i = 0; i < variables.size(); ++i) {
      x[i] = variables[i].lower + x[i] * (variables[i].upper - variables[i].lower);
    }
  }
  return points;
}

// The figure for the estimators: NaN for a design that failed.
double estimator_value(const Evaluation& e, const std::string& figure) {
  return e.result.ok ? figure_of(e, figure) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

long sample_size(const SampleOptions& options, int dimension) {
  const long d = dimension;
  switch (options.method) {
    case SamplingMethod::sobol:
    case SamplingMethod::lhs:
      return options.designs;
    case SamplingMethod::grid: {
      long total = 1;
      for (const int l : grid_levels(options, dimension)) total *= l;
      return total;
    }
    case SamplingMethod::saltelli:
      return options.designs * (d + 2);
    case SamplingMethod::morris:
      return options.designs * (d + 1);
  }
  return 0;
}

std::vector<std::vector<double>> sample_designs(const SampleOptions& options,
                                                const std::vector<DesignVariable>& variables) {
  return scaled(unit_designs(options, static_cast<int>(variables.size())), variables);
}

SampleOutcome run_sample(DesignProblem& problem, const SampleOptions& options,
                         const std::vector<std::string>& figures, const SampleHooks& hooks) {
  const int dimension = static_cast<int>(problem.dimension());
  // A Morris sample keeps its design: the effects need the paths' step order.
  const MorrisDesign morris =
      options.method == SamplingMethod::morris
          ? morris_points(dimension, options.designs, options.morris_levels, options.seed)
          : MorrisDesign{};
  const std::vector<std::vector<double>> designs =
      options.method == SamplingMethod::morris ? scaled(morris.points, problem.variables())
                                               : sample_designs(options, problem.variables());
  const int n = static_cast<int>(designs.size());
  SampleOutcome outcome;
  outcome.designs.resize(designs.size());
  std::vector<char> evaluated(designs.size(), 0);
  std::atomic<int> done{0};
  parallel_for(n, options.jobs, [&](int k) {
    if (hooks.stop && hooks.stop()) return;
    const auto slot = static_cast<std::size_t>(k);
    outcome.designs[slot] = problem.evaluate(designs[slot]);
    evaluated[slot] = 1;
    if (hooks.done) hooks.done(++done, n);
  });
  for (std::size_t k = 0; k < designs.size(); ++k) {
    if (!evaluated[k]) outcome.stopped = true;
    if (evaluated[k] && !outcome.designs[k].result.ok) ++outcome.failed;
  }
  if (outcome.stopped) return outcome;  // no indices from part of a design

  if (options.method != SamplingMethod::saltelli && options.method != SamplingMethod::morris) {
    return outcome;
  }
  for (const std::string& figure : figures) {
    FigureSensitivity s;
    s.figure = figure;
    std::vector<double> values;
    for (const auto& e : outcome.designs) values.push_back(estimator_value(e, figure));
    try {
      if (options.method == SamplingMethod::saltelli) {
        s.sobol = sobol_indices(values, dimension, options.designs,
                                {options.bootstrap, options.confidence, options.seed});
      } else {
        s.morris = morris_effects(morris, values);
      }
    } catch (const std::invalid_argument& e) {
      s.error = e.what();
    }
    outcome.sensitivity.push_back(std::move(s));
  }
  return outcome;
}

}  // namespace pistonopt
