// pistonopt simulate: one converged crank cycle of a config.
#pragma once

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
  // Crank angles of the film maps of --plot; empty: the default maps
  // (default_map_angles, app/field_maps.h).
  std::vector<double> map_at_deg;
};

// Runs the parsed command; returns the exit code (cli_common.h).
int run_simulate_command(const SimulateArgs& args);

}  // namespace pistonopt::cli
