// pistonopt: command-line front end.
//
//   pistonopt simulate CONFIG [--set KEY=VALUE]... [--out DIR] [--plot] [--json]
//   pistonopt study STUDY [--set KEY=VALUE]... [--out DIR] [--plot] [--json] [--jobs N]
//
// Exit codes: 0 converged (every case of a study); 1 unexpected error; 2 bad
// command line, configuration or study file (nothing written); 3 the run (or a
// case of the study) did not reach the periodic steady state (results are still
// printed and written).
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
#include "optim/study.h"
#include "optim/study_output.h"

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

// Checks --out and the options that need it; prints the error and returns false.
bool check_out_dir(const std::string& out, bool plot) {
  if (plot && out.empty()) {
    std::cerr << "error: --plot needs --out DIR (the PNGs are written there)\n";
    return false;
  }
  if (!out.empty()) {
    std::error_code ec;
    if (fs::exists(out, ec) && !fs::is_directory(out, ec)) {
      std::cerr << "error: --out " << out << " exists and is not a directory\n";
      return false;
    }
  }
  return true;
}

int run_simulate(const SimulateArgs& args) {
  if (!check_out_dir(args.out, args.plot)) return kExitBadInput;
  if (!args.pressure_at_deg.empty() && args.out.empty()) {
    std::cerr << "error: --pressure-at needs --out DIR (the fields are written there)\n";
    return kExitBadInput;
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

struct StudyArgs {
  std::string study;
  std::vector<std::string> sets;
  std::string out;
  bool plot = false;
  bool json = false;
  int jobs = 0;
};

int run_study(const StudyArgs& args) {
  if (!check_out_dir(args.out, args.plot)) return kExitBadInput;

  pistonopt::Study study;
  try {
    study = pistonopt::load_study(args.study, args.sets);
  } catch (const pistonopt::StudyError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  }

  pistonopt::StudyProgressCallback progress;
  if (!args.json) {
    std::cerr << "study " << args.study << ": " << study.cases.size() << " cases in "
              << study.groups.size() << " groups\n";
    progress = [](const pistonopt::StudyProgress& p) {
      const pistonopt::StudyCaseResult& r = *p.result;
      std::string line = "[" + std::to_string(p.finished) + "/" + std::to_string(p.total) + "] " +
                         p.study_case->name + "  " + pistonopt::to_string(r.status);
      if (r.simulated()) {
        char time[32];
        std::snprintf(time, sizeof time, "  (%d cycles, %.1f s)", r.simulation.summary.cycles,
                      r.simulation.summary.wall_time_s);
        line += time;
      }
      if (!r.converged() && !r.message.empty()) line += ": " + r.message;
      std::cerr << line << "\n" << std::flush;
    };
  }
  const pistonopt::StudyResult result = pistonopt::run_study(study, args.jobs, progress);
  if (!args.json) {
    std::fprintf(stderr, "%zu cases on %d threads in %.1f s\n", study.cases.size(), result.jobs,
                 result.wall_time_s);
  }

  if (args.json) {
    std::cout << pistonopt::study_json(study, result) << std::flush;
  } else {
    std::cout << pistonopt::study_table_text(study, result) << std::flush;
  }

  if (!args.out.empty()) {
    const fs::path dir(args.out);
    pistonopt::write_study_results(dir, study, result);
    if (!args.json) {
      std::cerr << "wrote " << (dir / "study.csv").string() << ", study.md, study.json and "
                << study.cases.size() << " case directories <case>/{summary.json,cycle.csv}\n";
    }
    if (args.plot) {
      const pistonopt::PlotReport plots = pistonopt::write_study_plots(dir, study, result);
      if (!plots.ok) std::cerr << "warning: " << plots.message << "\n";
      for (const auto& file : plots.files) {
        if (!args.json) std::cerr << "wrote " << file.string() << "\n";
      }
    }
  }

  std::size_t failed = 0;
  for (const auto& r : result.cases) failed += r.converged() ? 0 : 1;
  if (failed > 0) {
    std::cerr << "pistonopt: " << failed << " of " << study.cases.size()
              << " cases did not converge:";
    for (std::size_t i = 0; i < study.cases.size(); ++i) {
      if (!result.cases[i].converged()) {
        std::cerr << " " << study.cases[i].name << " ("
                  << pistonopt::to_string(result.cases[i].status) << ")";
      }
    }
    std::cerr << "\n";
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

  StudyArgs study_args;
  CLI::App* study = app.add_subcommand(
      "study", "run the cases of a parametric study file in parallel and tabulate them");
  study->add_option("config", study_args.study, "TOML study file (see configs/study.toml)")
      ->required();
  study
      ->add_option("--set", study_args.sets,
                   "override a config key in every case, after the study's own set and before "
                   "the case's (repeatable)")
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");
  study->add_option(
      "--out", study_args.out,
      "write study.csv, study.md, study.json and <case>/{summary.json,cycle.csv} into DIR");
  study
      ->add_option("--jobs", study_args.jobs,
                   "cases run at the same time (default: the number of hardware threads)")
      ->check(CLI::Range(1, 4096))
      ->type_name("N");
  study->add_flag("--plot", study_args.plot,
                  "draw per-group overlay PNGs with gnuplot into the --out DIR");
  study->add_flag("--json", study_args.json,
                  "print {\"cases\": [...]} as JSON on stdout (and no progress on stderr)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }

  try {
    if (simulate->parsed()) return run_simulate(args);
    if (study->parsed()) return run_study(study_args);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitError;
  }
  return kExitError;
}
