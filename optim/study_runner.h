// The runner of a parametric study: independent simulations of typed cases,
// in parallel. The study file is read by the app (app/study.h), which hands
// over each case's options (or why its config did not load).
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "model/piston_options.h"
#include "model/piston_simulation.h"

namespace pistonopt {

enum class CaseStatus {
  not_run,
  converged,          // the simulation reached the periodic steady state
  not_converged,      // SimulationStatus::not_converged; results are from the last cycle
  numerical_failure,  // SimulationStatus::numerical_failure
  invalid_config,     // the case's config did not load (ConfigError); not simulated
  failed,             // the simulation threw; message is what()
};
const char* to_string(CaseStatus status);

struct StudyCaseResult {
  CaseStatus status = CaseStatus::not_run;
  std::string message;          // reason for any status but converged
  PistonModelOptions options;   // the case's config (default-constructed if invalid)
  SimulationResult simulation;  // summary and last cycle, when the case was simulated

  bool converged() const { return status == CaseStatus::converged; }
  // Whether simulation holds a run (converged, not_converged or numerical_failure).
  bool simulated() const;
};

struct StudyResult {
  std::vector<StudyCaseResult> cases;  // by case index, whatever the order of completion
  int jobs = 0;                        // worker threads used
  double wall_time_s = 0.0;

  bool all_converged() const;
};

// One case to run: its options, or the reason its config did not load.
struct StudyCaseInput {
  std::optional<PistonModelOptions> options;
  std::string invalid_reason;  // when !options
};

// One case finished (or was found invalid before the run).
struct CaseProgress {
  std::size_t index = 0;     // case index
  std::size_t finished = 0;  // cases finished so far, this one included
  std::size_t total = 0;
  const StudyCaseResult* result = nullptr;
};
// Called from the worker threads, one call at a time (under a lock).
using CaseProgressCallback = std::function<void(const CaseProgress&)>;

// Simulates case `index` with its options (the default: simulate(options); an
// MPI run hands it to another rank). Called from the worker threads at once.
using CaseSimulator =
    std::function<SimulationResult(std::size_t index, const PistonModelOptions& options)>;

// Reports the invalid cases, then simulates the valid ones on `jobs` threads
// (<= 0: std::thread::hardware_concurrency()); each case is independent, so the
// results are the same for any number of jobs. A case that fails in any way is a
// result with its status and message; the others still run. An exception thrown
// by the progress callback stops the remaining cases and is rethrown.
StudyResult run_cases(const std::vector<StudyCaseInput>& cases, int jobs = 0,
                      const CaseProgressCallback& progress = {},
                      const CaseSimulator& simulator = {});

}  // namespace pistonopt
