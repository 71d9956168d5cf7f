// pistonopt: command-line front end.
//
//   pistonopt keys [--markdown]
//   pistonopt simulate CONFIG [--set KEY=VALUE]... [--out DIR] [--plot] [--json]
//   pistonopt study STUDY [--set KEY=VALUE]... [--out DIR] [--plot] [--json] [--jobs N]
//   pistonopt optimise CONFIG [--set KEY=VALUE]... [--out DIR] [--resume] [--jobs N] [--json]
//                             [--plot]
//   pistonopt pareto CONFIG [--set KEY=VALUE]... [--out DIR] [--method epsilon|nsga2]
//                           [--jobs N] [--resume] [--plot] [--json]
//   pistonopt sample CONFIG [--set KEY=VALUE]... [--out DIR] [--jobs N] [--resume] [--plot]
//                           [--json]
//
// Exit codes: 0 converged (every case of a study; optimise: a feasible optimum was
// found); 1 unexpected error; 2 bad command line, configuration, study or
// optimisation file (nothing written); 3 the run (or a case of the study) did not
// reach the periodic steady state (results are still printed and written);
// optimise: no feasible design was found (the report is still written); pareto:
// the front is empty; sample: stopped before its last design.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "app/commands/cli_common.h"
#include "app/commands/keys.h"
#include "app/commands/optimise_command.h"
#include "app/commands/pareto_command.h"
#include "app/commands/sample_command.h"
#include "app/commands/simulate_command.h"
#include "app/commands/study_command.h"

int main(int argc, char** argv) {
  using namespace pistonopt::cli;
  CLI::App app{"pistonopt: piston lubrication simulator of a hermetic compressor"};
  app.require_subcommand(1);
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
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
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
