// pistonopt: command-line front end.
//
//   pistonopt --version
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
// -o is --out, optimize is optimise; a misspelt command names the closest one.
//
// Exit codes: 0 converged (every case of a study; optimise: a feasible optimum was
// found); 1 unexpected error; 2 bad command line, configuration, study or
// optimisation file (nothing written); 3 the run (or a case of the study) did not
// reach the periodic steady state (results are still printed and written);
// optimise: no feasible design was found (the report is still written); pareto:
// the front is empty; sample: stopped before its last design.
#include "app/commands/command_line.h"

int main(int argc, char** argv) { return pistonopt::cli::run_command_line(argc, argv); }
