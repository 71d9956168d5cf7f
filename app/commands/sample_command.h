// pistonopt sample: a design of experiments over the variables of an
// optimisation file ([sample]), with the global sensitivity of its figures.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "app/commands/cli_common.h"

namespace pistonopt::cli {

using SampleArgs = RunFileArgs;

// Declares the command and its options on `app`, bound to `args`.
CLI::App* add_sample_command(CLI::App& app, SampleArgs& args);

// Runs the parsed command; returns the exit code (cli_common.h).
int run_sample_command(const SampleArgs& args);

}  // namespace pistonopt::cli
