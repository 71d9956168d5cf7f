#include "app/commands/command_line.h"

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "app/cluster/pool.h"
#include "app/cluster/ranks.h"
#include "app/commands/cli_common.h"
#include "app/commands/keys.h"
#include "app/commands/optimise_command.h"
#include "app/commands/pareto_command.h"
#include "app/commands/sample_command.h"
#include "app/commands/simulate_command.h"
#include "app/commands/study_command.h"
#include "app/commands/worker_command.h"
#include "app/install_dirs.h"
#include "app/version.h"
#include "optim/driver_library.h"
#include "optim/names.h"

namespace pistonopt::cli {
namespace {

// Declares config, --set, -o/--out, --jobs, --resume, --plot and --json on `command`.
void add_run_file_options(CLI::App& command, RunFileArgs& args, const RunFileHelp& help) {
  command.add_option("config", args.config, help.config)->required();
  command
      .add_option("--set", args.sets,
                  "override a config key in every evaluation, after the file's own set "
                  "(repeatable)")
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");
  command.add_option("-o,--out", args.out, help.out);
  command.add_option("--jobs", args.jobs, help.jobs)->check(CLI::Range(1, 4096))->type_name("N");
  command.add_flag("--resume", args.resume,
                   std::string("continue from DIR/") + help.history +
                       " (needs --out): its designs are not simulated again");
  command.add_flag("--plot", args.plot, help.plot);
  command.add_flag("--json", args.json,
                   "print the result as one JSON object on stdout (and no progress on stderr)");
}

CLI::App* add_simulate_command(CLI::App& app, SimulateArgs& args) {
  CLI::App* simulate =
      app.add_subcommand("simulate", "simulate one converged piston cycle from a config");
  simulate->add_option("config", args.config, "TOML configuration file")->required();
  simulate
      ->add_option("--set", args.sets,
                   "override a config key, e.g. --set piston.clearance_um=4 (repeatable)")
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");
  simulate->add_option("-o,--out", args.out,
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
  simulate
      ->add_option("--map-at", args.map_at_deg,
                   "with --plot, draw the maps of the film on the unwrapped piston at this crank "
                   "angle [deg] in [0, 360] (repeatable; default: top dead centre, the minimum "
                   "film, the peak side force and mid-stroke)")
      ->allow_extra_args(false)
      ->type_name("DEG");
  simulate->add_flag("--vtk", args.vtk,
                     "write the piston surface with its film, pressure, contact pressure and "
                     "shear stress at every crank step of the cycle for ParaView into the --out "
                     "DIR as vtk/piston.pvd and vtk/piston_NNNN.vtp");
  simulate
      ->add_option("--vtk-stride", args.vtk_stride,
                   "with --vtk, every N-th crank step only (default 1: every step)")
      ->each([&args](const std::string&) { args.vtk_stride_given = true; })
      ->type_name("N");
  return simulate;
}

CLI::App* add_study_command(CLI::App& app, StudyArgs& args) {
  CLI::App* study = app.add_subcommand(
      "study", "run the cases of a parametric study file in parallel and tabulate them");
  study->add_option("config", args.study, "TOML study file (see configs/study.toml)")->required();
  study
      ->add_option("--set", args.sets,
                   "override a config key in every case, after the study's own set and before "
                   "the case's (repeatable)")
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");
  study->add_option(
      "-o,--out", args.out,
      "write study.csv, study.md, study.json and <case>/{summary.json,cycle.csv} into DIR");
  study
      ->add_option("--jobs", args.jobs,
                   "cases run at the same time (default: the number of hardware threads)")
      ->check(CLI::Range(1, 4096))
      ->type_name("N");
  study->add_flag("--plot", args.plot,
                  "draw per-group overlay PNGs with gnuplot into the --out DIR");
  study->add_flag("--json", args.json,
                  "print {\"cases\": [...]} as JSON on stdout (and no progress on stderr)");
  return study;
}

CLI::App* add_optimise_command(CLI::App& app, OptimiseArgs& args) {
  CLI::App* optimise = app.add_subcommand(
      "optimise", "search the design variables of an optimisation file for the least objective");
  optimise->alias("optimize");
  add_run_file_options(
      *optimise, args,
      {"TOML optimisation file (see configs/optimise.toml)",
       "write history.csv (as it goes), report.md, optimise.json and best.toml into DIR",
       "starts of a multi-start run at the same time (default: driver.jobs)",
       "draw the convergence history and the films of the optimum against the baseline with "
       "gnuplot into the --out DIR",
       "history.csv"});
  return optimise;
}

CLI::App* add_pareto_command(CLI::App& app, ParetoArgs& args) {
  CLI::App* pareto = app.add_subcommand(
      "pareto", "trace the Pareto front of the objective against a second figure ([pareto])");
  add_run_file_options(
      *pareto, args,
      {"TOML optimisation file with a [pareto] table (see configs/pareto.toml)",
       "write evaluations.csv (as it goes), pareto.csv, pareto.json and pareto.md into DIR",
       "solves (epsilon) or evaluations (nsga2) at the same time (default: [pareto] jobs)",
       "draw the front (pareto.png) with gnuplot into the --out DIR", "evaluations.csv"});
  pareto->add_option("--method", args.method, "epsilon or nsga2 (default: [pareto] method)")
      ->check(CLI::IsMember({"epsilon", "nsga2"}))
      ->type_name("METHOD");
  return pareto;
}

CLI::App* add_sample_command(CLI::App& app, SampleArgs& args) {
  CLI::App* sample = app.add_subcommand(
      "sample", "evaluate a design of experiments and the sensitivity of its figures ([sample])");
  add_run_file_options(
      *sample, args,
      {"TOML optimisation file with a [sample] table (see configs/sample.toml)",
       "write evaluations.csv (as it goes), sample.json and sensitivity.csv into DIR",
       "designs at the same time (default: [sample] jobs)",
       "draw the sensitivity bars (sensitivity.png) with gnuplot into the --out DIR",
       "evaluations.csv"});
  return sample;
}

// When the command line failed to parse because its first word names no
// command: the error naming it, the closest command and the commands there are.
std::optional<std::string> unknown_command_error(const CLI::App& app) {
  if (!app.get_subcommands().empty()) return std::nullopt;
  const std::vector<std::string> rest = app.remaining();
  if (rest.empty() || rest.front().starts_with('-')) return std::nullopt;
  std::vector<std::string> commands;
  std::string allowed;
  for (const CLI::App* command : app.get_subcommands({})) {
    commands.push_back(command->get_name());
    allowed += (allowed.empty() ? "" : ", ") + command->get_name();
  }
  return "error: unknown command " + rest.front() + suggestion(rest.front(), commands) +
         "; the commands are " + allowed + "\n";
}

}  // namespace

int run_command_line(int argc, char** argv) {
  // In an MPI job every rank parses the same command line; rank 0 runs the
  // command, the others serve it evaluations (app/cluster/pool.h).
  std::optional<cluster::Session> session;
  try {
    session.emplace(argc, argv);
  } catch (const cluster::ClusterError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitError;
  }
  add_driver_library_candidates(plugin_places(kDriverPluginName));
  CLI::App app{"pistonopt: piston lubrication simulator of a hermetic compressor"};
  app.require_subcommand(1);
  // Asked only for --version: it loads the drivers plug-in for its libraries' versions.
  app.set_version_flag(
      "--version",
      [] {
        std::string version = version_text();
        version.pop_back();  // CLI11 ends it with a newline
        return version;
      },
      "print the version, the commit, the compiler and the libraries, and exit");
  // Command-line errors read like every other bad input: "error: ...".
  app.failure_message([](const CLI::App* command, const CLI::Error& e) {
    return "error: " + CLI::FailureMessage::simple(command, e);
  });

  bool keys_markdown = false;
  CLI::App* keys = app.add_subcommand(
      "keys", "list the config keys: type, allowed values, default (the key registry)");
  keys->add_flag("--markdown", keys_markdown,
                 "print them as Markdown tables (docs/configuration.md is this output)");
  SimulateArgs simulate_args;
  CLI::App* simulate = add_simulate_command(app, simulate_args);
  StudyArgs study_args;
  CLI::App* study = add_study_command(app, study_args);
  OptimiseArgs optimise_args;
  CLI::App* optimise = add_optimise_command(app, optimise_args);
  ParetoArgs pareto_args;
  CLI::App* pareto = add_pareto_command(app, pareto_args);
  SampleArgs sample_args;
  CLI::App* sample = add_sample_command(app, sample_args);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (cluster::rank() > 0) return e.get_exit_code() == 0 ? kExitOk : kExitBadInput;
    if (const std::optional<std::string> message = unknown_command_error(app)) {
      std::cerr << *message;
      return kExitBadInput;
    }
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }

  const bool spreads =
      study->parsed() || optimise->parsed() || pareto->parsed() || sample->parsed();
  if (cluster::rank() > 0) {
    if (study->parsed()) return serve_study(study_args);
    if (optimise->parsed()) return serve_run_file(optimise_args);
    if (pareto->parsed()) return serve_run_file(pareto_args);
    if (sample->parsed()) return serve_run_file(sample_args);
    return kExitOk;  // rank 0 runs it alone
  }
  std::optional<cluster::Workers> workers;  // stops the other ranks when the command ends
  if (cluster::ranks() > 1) {
    if (spreads) {
      workers.emplace();
    } else {
      std::cerr << "note: only study, optimise, pareto and sample spread their work over MPI "
                   "ranks; this command runs on rank 0 alone\n";
    }
  }

  try {
    if (keys->parsed()) return pistonopt::run_keys(keys_markdown, std::cout);
    if (simulate->parsed()) return run_simulate_command(simulate_args);
    if (study->parsed()) return run_study_command(study_args);
    if (optimise->parsed()) return run_optimise_command(optimise_args);
    if (pareto->parsed()) return run_pareto_command(pareto_args);
    if (sample->parsed()) return run_sample_command(sample_args);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitError;
  }
  return kExitError;
}

}  // namespace pistonopt::cli
