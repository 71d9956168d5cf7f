// pistonopt pareto: the Pareto front of the objective against a second figure.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "app/commands/cli_common.h"

namespace pistonopt::cli {

struct ParetoArgs : RunFileArgs {
  std::string method;  // empty: [pareto] method
};

// Declares the command and its options on `app`, bound to `args`.
CLI::App* add_pareto_command(CLI::App& app, ParetoArgs& args);

// Runs the parsed command; returns the exit code (cli_common.h).
int run_pareto_command(const ParetoArgs& args);

}  // namespace pistonopt::cli
