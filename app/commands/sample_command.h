// pistonopt sample: a design of experiments over the variables of an
// optimisation file ([sample]), with the global sensitivity of its figures.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace pistonopt::cli {

struct SampleArgs {
  std::string config;
  std::vector<std::string> sets;
  std::string out;
  int jobs = 0;  // 0: [sample] jobs
  bool resume = false;
  bool plot = false;
  bool json = false;
};

// Declares the command and its options on `app`, bound to `args`.
CLI::App* add_sample_command(CLI::App& app, SampleArgs& args);

// Runs the parsed command; returns the exit code (cli_common.h).
int run_sample_command(const SampleArgs& args);

}  // namespace pistonopt::cli
