// Loads a model config, simulates its converged cycle and prints the cycle-mean
// friction power (hydrodynamic and boundary), the exit code saying whether the
// run converged.
//
//   friction_power configs/base.toml
#include <cstdio>
#include <exception>

#include "app/config.h"               // pistonopt::load_config: TOML file -> model options
#include "model/piston_simulation.h"  // pistonopt::simulate

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s CONFIG\n", argv[0]);
    return 2;
  }
  try {
    const pistonopt::PistonModelOptions options = pistonopt::load_config(argv[1]);
    const pistonopt::SimulationSummary summary = pistonopt::simulate(options).summary;
    std::printf("friction power: %.6g W\n", summary.power_total_W);
    return summary.converged() ? 0 : 3;
  } catch (const std::exception& e) {  // a bad config names the file, line and key
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}
