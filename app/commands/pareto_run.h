// One run of `pistonopt pareto` without the command line: the design problem of
// an optimisation file with a [pareto] table (optim/optimise_config.h) over the
// piston simulation, its evaluations.csv (the history format of
// optim/history.h, appended as it goes, resumable) and the front
// (optim/pareto_front.h). The baseline (the initial design) is evaluation #1.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "app/commands/optimise.h"
#include "app/optimise_config.h"
#include "optim/pareto_front.h"

namespace pistonopt {

struct ParetoOutcome {
  ParetoFront front;
  Evaluation baseline;                  // the initial design
  std::vector<std::size_t> dominating;  // front designs that dominate the baseline (indices)
  std::vector<Evaluation> evaluations;  // every design known, in index order
  int simulations = 0;                  // simulations run by this process
  int preloaded = 0;                    // evaluations read from evaluations.csv (--resume)
  double wall_time_s = 0.0;
};

// options.history is evaluations.csv; options.progress gets every new
// evaluation; `lines` one line per solve or generation. Throws as run_optimise.
ParetoOutcome run_pareto(const OptimiseConfig& config, const OptimiseRunOptions& options,
                         const std::function<void(const std::string&)>& lines = {});

}  // namespace pistonopt
