// Using pistonopt as a library: load a model config once, sweep one design
// key through the key registry (no TOML text per design), simulate each design
// and print physical figures from the figure table.
//
//   build/examples/groove_sweep configs/base.toml groove.width_mm 2 8 7
//
// prints one line per design: the key's value, the total friction power and
// the minimum film, and the status when a design does not converge.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "app/config.h"
#include "model/piston_simulation.h"
#include "optim/figures.h"
#include "optim/key_registry.h"
#include "optim/model_config.h"

int main(int argc, char** argv) {
  if (argc != 6) {
    std::fprintf(stderr, "usage: %s CONFIG KEY FROM TO COUNT\n", argv[0]);
    return 2;
  }
  try {
    const std::string key = argv[2];
    const double from = std::stod(argv[3]), to = std::stod(argv[4]);
    const int count = std::stoi(argv[5]);
    const pistonopt::KeySpec* spec = pistonopt::find_key(key);
    if (spec == nullptr || spec->type != pistonopt::KeyType::real || count < 2) {
      std::fprintf(stderr, "error: %s is not a float config key, or COUNT < 2\n", key.c_str());
      return 2;
    }
    // The base config and its pressure table are read once.
    const pistonopt::ModelConfig base = pistonopt::load_model_config(argv[1]);
    std::printf("%-14s  %-18s  %s\n", (key.substr(key.find('.') + 1)).c_str(), "power_total_W",
                "min_film_um");
    for (int i = 0; i < count; ++i) {
      const double value = from + (to - from) * i / (count - 1);
      pistonopt::ModelConfig design = base;
      design.set(key, value, "design");  // checked against the key's range
      const pistonopt::SimulationSummary s =
          pistonopt::simulate(pistonopt::build_options(design)).summary;
      using pistonopt::Figure;
      std::printf("%-14.6g  %-18.6g  %.6g  %s\n", value,
                  pistonopt::figure_value(Figure::power_total, s),
                  pistonopt::figure_value(Figure::min_film, s),
                  s.converged() ? "" : pistonopt::to_string(s.status));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  return 0;
}
