// pistonopt pareto: the Pareto front of the objective against a second figure.
#pragma once

#include <string>
#include <vector>

#include "app/commands/cli_common.h"

namespace pistonopt::cli {

struct ParetoArgs : RunFileArgs {
  std::string method;  // empty: [pareto] method
};

// Runs the parsed command; returns the exit code (cli_common.h).
int run_pareto_command(const ParetoArgs& args);

}  // namespace pistonopt::cli
