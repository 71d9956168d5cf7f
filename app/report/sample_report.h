// The outputs of `pistonopt sample` beside evaluations.csv (every design, the
// history format of app/history.h):
//   sensitivity.csv  saltelli: figure, variable, first, first_low, first_high,
//                    total, total_low, total_high (Sobol indices and their
//                    bootstrap intervals); morris: figure, variable, mu,
//                    mu_star, sigma (per whole range of the variable), effects;
//                    not written by sobol, lhs and grid
//   sample.json      method, variables, counts, each figure's range over the
//                    designs and its sensitivity (what --json prints)
//   sensitivity.png  --plot: one panel per figure, bars per variable
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "app/optimise_config.h"
#include "app/output.h"
#include "optim/design_sample.h"

namespace pistonopt {

std::string sensitivity_csv(const OptimiseConfig& config, const SampleOutcome& outcome);
std::string sample_json(const OptimiseConfig& config, const SampleOutcome& outcome);
// For the terminal: the counts, each figure's range and its sensitivity table,
// and which variable dominates it.
std::string sample_text(const OptimiseConfig& config, const SampleOutcome& outcome);

// Writes sample.json and (saltelli, morris) sensitivity.csv; returns the paths.
std::vector<std::filesystem::path> write_sample_results(const std::filesystem::path& dir,
                                                        const OptimiseConfig& config,
                                                        const SampleOutcome& outcome);
// sensitivity.png with app/plots/sensitivity.gp (saltelli, morris only).
PlotReport write_sample_plot(const std::filesystem::path& dir, const OptimiseConfig& config,
                             const SampleOutcome& outcome);

}  // namespace pistonopt
