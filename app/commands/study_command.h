// pistonopt study: the cases of a parametric study, in parallel, tabulated.
#pragma once

#include <string>
#include <vector>

namespace pistonopt::cli {

struct StudyArgs {
  std::string study;
  std::vector<std::string> sets;
  std::string out;
  bool plot = false;
  bool json = false;
  int jobs = 0;
};

// Runs the parsed command; returns the exit code (cli_common.h).
int run_study_command(const StudyArgs& args);

}  // namespace pistonopt::cli
