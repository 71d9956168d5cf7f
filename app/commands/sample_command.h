// pistonopt sample: a design of experiments over the variables of an
// optimisation file ([sample]), with the global sensitivity of its figures.
#pragma once

#include <string>
#include <vector>

#include "app/commands/cli_common.h"

namespace pistonopt::cli {

using SampleArgs = RunFileArgs;

// Runs the parsed command; returns the exit code (cli_common.h).
int run_sample_command(const SampleArgs& args);

}  // namespace pistonopt::cli
