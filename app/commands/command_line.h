// The command line of pistonopt: its commands and options (CLI11), parsed and
// run. The only file that includes CLI11 is command_line.cc; the commands
// themselves (*_command.h) take their parsed options as plain structs.
#pragma once

namespace pistonopt::cli {

// Parses argv, runs the command it names and returns the exit code (cli_common.h):
// a bad command line prints the error and returns 2, --help prints and returns 0.
int run_command_line(int argc, char** argv);

}  // namespace pistonopt::cli
