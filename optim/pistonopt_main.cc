// pistonopt: command-line front end.
//
//   pistonopt simulate CONFIG [--set KEY=VALUE]... [--out DIR] [--plot] [--json]
//
// Exit codes: 0 converged; 1 unexpected error; 2 bad command line or bad
// configuration (nothing written); 3 the run did not reach the periodic steady
// state (results are still printed and written).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <system_error>
#include <vector>

#include "model/piston_simulation.h"
#include "optim/config.h"
#include "optim/output.h"

namespace {

namespace fs = std::filesystem;

constexpr int kExitOk = 0;
constexpr int kExitError = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitNotConverged = 3;

struct SimulateArgs {
  std::string config;
  std::vector<std::string> sets;
  std::string out;
  bool plot = false;
  bool json = false;
  std::vector<double> pressure_at_deg;
};

int run_simulate(const SimulateArgs& args) {
  if (args.plot && args.out.empty()) {
    std::cerr << "error: --plot needs --out DIR (the PNGs are written there)\n";
    return kExitBadInput;
  }
  if (!args.pressure_at_deg.empty() && args.out.empty()) {
    std::cerr << "error: --pressure-at needs --out DIR (the fields are written there)\n";
    return kExitBadInput;
  }
  if (!args.out.empty()) {
    std::error_code ec;
    if (fs::exists(args.out, ec) && !fs::is_directory(args.out, ec)) {
      std::cerr << "error: --out " << args.out << " exists and is not a directory\n";
      return kExitBadInput;
    }
  }

  pistonopt::PistonModelOptions options;
  try {
    options = pistonopt::load_config(args.config, args.sets);
  } catch (const pistonopt::ConfigError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  }

  pistonopt::SimulationRequest request;
  request.snapshot_crank_deg = args.pressure_at_deg;
  if (!args.json) {
    request.progress = [](const pistonopt::SimulationProgress& p) {
      std::fprintf(stderr, "cycle %3d  %-8s  periodic residual %.3e\n", p.cycle, p.phase.c_str(),
                   p.periodic_residual);
    };
  }
  const pistonopt::SimulationResult result = pistonopt::simulate(options, request);
  const pistonopt::SimulationSummary& summary = result.summary;

  if (args.json) {
    std::cout << pistonopt::summary_json(summary) << std::flush;
  } else {
    std::cout << pistonopt::summary_text(summary) << std::flush;
  }

  if (!args.out.empty()) {
    const fs::path dir(args.out);
    for (const auto& file : pistonopt::write_results(dir, result)) {
      if (!args.json) std::cerr << "wrote " << file.string() << "\n";
    }
    for (const auto& snap : result.snapshots) {
      const fs::path file = pistonopt::write_pressure_field(dir, snap);
      if (!args.json) std::cerr << "wrote " << file.string() << "\n";
    }
    if (args.plot) {
      const std::string title = fs::path(args.config).stem().string();
      const pistonopt::PlotReport plots = pistonopt::write_plots(dir, result, options, title);
      if (!plots.ok) std::cerr << "warning: " << plots.message << "\n";
      for (const auto& file : plots.files) {
        if (!args.json) std::cerr << "wrote " << file.string() << "\n";
      }
    }
  }

  if (!summary.converged()) {
    std::cerr << "pistonopt: the run did not reach the periodic steady state ("
              << pistonopt::to_string(summary.status)
              << (summary.message.empty() ? "" : ": " + summary.message) << ")\n";
    return kExitNotConverged;
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pistonopt: piston lubrication simulator of a hermetic compressor"};
  app.require_subcommand(1);

  SimulateArgs args;
  CLI::App* simulate =
      app.add_subcommand("simulate", "simulate one converged piston cycle from a config");
  simulate->add_option("config", args.config, "TOML configuration file")->required();
  simulate
      ->add_option("--set", args.sets,
                   "override a config key, e.g. --set piston.clearance_um=4 (repeatable)")
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");
  simulate->add_option("--out", args.out,
                       "write summary.json and cycle.csv (and the plots) into DIR");
  simulate->add_flag("--plot", args.plot, "draw PNG plots with gnuplot into the --out DIR");
  simulate->add_flag("--json", args.json, "print the summary as one JSON object on stdout");
  simulate
      ->add_option("--pressure-at", args.pressure_at_deg,
                   "write the film pressure field at this crank angle [deg] into the --out DIR "
                   "as pressure_<deg>deg.csv (repeatable; the nearest crank step is used)")
      ->check(CLI::Range(-3600.0, 3600.0))
      ->allow_extra_args(false)
      ->type_name("DEG");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }

  try {
    if (simulate->parsed()) return run_simulate(args);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitError;
  }
  return kExitError;
}
