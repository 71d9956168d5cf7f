// pistonopt optimise: the least objective over the design variables of an optimisation file.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace pistonopt::cli {

struct OptimiseArgs {
  std::string config;
  std::vector<std::string> sets;
  std::string out;
  bool resume = false;
  int jobs = 0;  // 0: the file's driver.jobs
  bool json = false;
  bool plot = false;
};

// Declares the command and its options on `app`, bound to `args`.
CLI::App* add_optimise_command(CLI::App& app, OptimiseArgs& args);

// Runs the parsed command; returns the exit code (cli_common.h).
int run_optimise_command(const OptimiseArgs& args);

}  // namespace pistonopt::cli
