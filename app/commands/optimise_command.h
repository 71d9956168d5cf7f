// pistonopt optimise: the least objective over the design variables of an optimisation file.
#pragma once

#include <string>
#include <vector>

#include "app/commands/cli_common.h"

namespace pistonopt::cli {

using OptimiseArgs = RunFileArgs;  // --jobs: starts at the same time

// Runs the parsed command; returns the exit code (cli_common.h).
int run_optimise_command(const OptimiseArgs& args);

}  // namespace pistonopt::cli
