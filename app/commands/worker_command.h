// What a worker rank (any rank but 0) of an MPI job does in the command rank
// 0 runs (app/cluster/pool.h): it loads the same inputs, writes and prints
// nothing, and evaluates rank 0's requests until rank 0 stops it. Inputs it
// cannot load are told to rank 0, which reports them.
#pragma once

#include "app/commands/cli_common.h"
#include "app/commands/study_command.h"

namespace pistonopt::cli {

// optimise, pareto and sample: the designs of the file.
int serve_run_file(const RunFileArgs& args);
// study: its cases.
int serve_study(const StudyArgs& args);

}  // namespace pistonopt::cli
