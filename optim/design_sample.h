// A sample of the design space: the points of a design of experiments
// (design_sampling.h) scaled to the variables' bounds, each evaluated through
// the design problem (cached, recorded, failures kept with their reason), and
// the global sensitivity of each named figure to the variables
// (sobol_indices.h): Sobol indices for a Saltelli sample, Morris effects for a
// Morris sample. The other methods (sobol, lhs, grid) only sample.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "optim/design_problem.h"
#include "optim/design_sampling.h"
#include "optim/sobol_indices.h"

namespace pistonopt {

struct SampleOptions {
  SamplingMethod method = SamplingMethod::sobol;
  // sobol, lhs: the number of designs; saltelli: the base rows N (N (d + 2)
  // designs); morris: the trajectories r (r (d + 1) designs). Unused by grid.
  int designs = 256;
  std::vector<int> levels;  // grid: values per variable (one entry: the same for all)
  int morris_levels = 4;    // morris: the grid of the trajectories (even)
  std::uint64_t seed = 1;
  int jobs = 1;          // designs evaluated at the same time
  int bootstrap = 1000;  // saltelli: resamples of the confidence intervals
  double confidence = 0.95;
};

// How many designs `options` makes for `dimension` variables.
long sample_size(const SampleOptions& options, int dimension);

// The designs in the variables' units, in the method's order; throws
// std::invalid_argument for a bad count or levels.
std::vector<std::vector<double>> sample_designs(const SampleOptions& options,
                                                const std::vector<DesignVariable>& variables);

// The sensitivity of one figure: Sobol indices (saltelli) or Morris effects.
struct FigureSensitivity {
  std::string figure;
  SobolIndices sobol;                // saltelli
  std::vector<MorrisEffect> morris;  // morris: per variable, in the figure's unit per range
  std::string error;                 // why there are no indices (e.g. the figure is constant)
};

struct SampleOutcome {
  std::vector<Evaluation> designs;             // in the method's order (cached designs included)
  std::vector<FigureSensitivity> sensitivity;  // one per figure (saltelli and morris)
  int failed = 0;                              // designs without figures
  bool stopped = false;                        // `stop` ended the run early
};

struct SampleHooks {
  std::function<bool()> stop;                     // polled before each design
  std::function<void(int done, int total)> done;  // after each design (any thread)
};

// Evaluates every design of sample_designs(options, problem.variables()) and,
// for saltelli and morris, the sensitivity of each of `figures`. A design that
// fails is a NaN in the estimators (sobol_indices.h says how it is dropped).
SampleOutcome run_sample(DesignProblem& problem, const SampleOptions& options,
                         const std::vector<std::string>& figures, const SampleHooks& hooks = {});

}  // namespace pistonopt
