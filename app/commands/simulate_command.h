// pistonopt simulate: one converged crank cycle of a config.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace pistonopt::cli {

struct SimulateArgs {
  std::string config;
  std::vector<std::string> sets;
  std::string out;
  bool plot = false;
  bool json = false;
  std::vector<double> pressure_at_deg;
};

// Declares the command and its options on `app`, bound to `args`.
CLI::App* add_simulate_command(CLI::App& app, SimulateArgs& args);

// Runs the parsed command; returns the exit code (cli_common.h).
int run_simulate_command(const SimulateArgs& args);

}  // namespace pistonopt::cli
