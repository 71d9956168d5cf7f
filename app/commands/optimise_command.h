// pistonopt optimise: the least objective over the design variables of an optimisation file.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "app/commands/cli_common.h"

namespace pistonopt::cli {

using OptimiseArgs = RunFileArgs;  // --jobs: starts at the same time

// Declares the command and its options on `app`, bound to `args`.
CLI::App* add_optimise_command(CLI::App& app, OptimiseArgs& args);

// Runs the parsed command; returns the exit code (cli_common.h).
int run_optimise_command(const OptimiseArgs& args);

}  // namespace pistonopt::cli
