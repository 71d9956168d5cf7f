// Optimisation drivers ("Optimiser variants" of docs/performance.md): every algorithm of
// pistonopt::driver_algorithms() (optim/drivers.h) on the design problem of
// configs/optimise.toml (groove edge, groove width, wristpin; least friction
// power with film, wear and land limits), through pistonopt::run_optimise() as
// `pistonopt optimise` runs it, on a coarse grid (9 x 5 nodes, 2 degree steps:
// 10-20 ms per simulation, the grid of tests/optimise_test.cc): the whole program
// takes about 30 s (README, "Optimiser variants").
//
// Every run is made once, before the first benchmark reports (with a
// --benchmark_filter too: the band needs all of them): a reference run (COBYLA
// with tight tolerances, xtol_rel = 1e-6, ftol_rel = 1e-9, from the initial
// design and 3 scrambled-Sobol starts) and then each driver with the file's
// tolerances (xtol_rel = 1e-3, ftol_rel = 1e-5, initial_step = 0.1) and a
// budget of kLocalBudget designs (kGlobalBudget for GN_ORIG_DIRECT_L and
// GN_ISRES). The best known optimum f* is the least objective of any feasible
// design evaluated by any of these runs, the reference included; the band is
// f <= f* (1 + kBand). Each benchmark then reports one iteration whose (manual)
// time is the wall time of that driver's run_optimise(), baseline included,
// and the counters
//   evals_to_band   simulations (the baseline is #1) until the first feasible
//                   design in the band; -1: never reached
//   time_to_band_s  wall time from the start of run_optimise() until then; -1: never
//   evals_to_tight  the same for the band of kTightBand = 0.05 %
//   final_W         objective of the driver's answer (its best feasible design);
//                   0 when it has none
//   final_gap       final_W / f* - 1
//   feasible        1 when the driver's answer exists and is feasible
//   evaluations     simulations of the whole run (baseline included)
//   cpu_s           CPU time of that run (the CPU column is 0: the runs are made
//                   before the timing loop)
//   best_W          f*, the same in every row
// and the label gives the driver's status and the run that found f*. The runs
// are made once per process: --benchmark_repetitions repeats the report, not
// the runs (run the program again for another sample of the times; the
// evaluation counts and objectives are deterministic).
//
//   build/design_drivers_benchmark
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <exception>
#include <limits>
#include <string>
#include <vector>

#include "bench/bench_main.h"
#include "optim/drivers.h"
#include "app/commands/optimise.h"
#include "app/optimise_config.h"

namespace {

const std::string kOptimiseConfig = std::string(PISTONOPT_SOURCE_DIR) + "/configs/optimise.toml";

// The coarse grid (after the file's "numerics.grid = thesis", which it replaces).
const std::vector<std::string> kCoarseGrid = {"numerics.grid = custom", "numerics.axial_nodes = 9",
                                              "numerics.circumferential_nodes = 5",
                                              "numerics.step_deg = 2"};

constexpr double kBand = 5e-3;       // within 0.5 % of the best known optimum
constexpr double kTightBand = 5e-4;  // and within 0.05 %
constexpr int kLocalBudget = 150;    // designs per driver run (max_evaluations)
constexpr int kGlobalBudget = 300;   // GN_ORIG_DIRECT_L and GN_ISRES

struct Sample {
  int index = 0;        // evaluation index (the baseline is 1)
  double time_s = 0.0;  // since the start of run_optimise()
  double objective = 0.0;
  bool feasible = false;
};

struct Run {
  std::string name;
  std::vector<Sample> samples;
  pistonopt::OptimiseOutcome outcome;
  double wall_s = 0.0;
  double cpu_s = 0.0;  // CPU time of the process during the run (single-threaded)
  std::string error;   // the exception of a failed run
};

bool is_global(pistonopt::Algorithm algorithm) {
  return std::string(pistonopt::to_string(algorithm)).rfind("GN_", 0) == 0;
}

Run run_one(const std::string& name, const pistonopt::OptimiseConfig& config) {
  Run run;
  run.name = name;
  const std::clock_t cpu_start = std::clock();
  const auto start = std::chrono::steady_clock::now();
  pistonopt::OptimiseRunOptions options;
  options.progress = [&run, start](const pistonopt::Evaluation& e) {
    const double t =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    run.samples.push_back({e.index, t, e.objective, e.feasible});
  };
  try {
    run.outcome = pistonopt::run_optimise(config, options);
  } catch (const std::exception& e) {
    run.error = e.what();
  }
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.cpu_s = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  return run;
}

struct Study {
  std::string error;  // the config did not load
  Run reference;
  std::vector<Run> drivers;                               // in the order of driver_algorithms()
  double best = std::numeric_limits<double>::infinity();  // f*
  std::string best_from;                                  // the run that found it
};

const Study& study() {
  static const Study s = [] {
    Study r;
    pistonopt::OptimiseConfig base;
    try {
      base = pistonopt::load_optimise_config(kOptimiseConfig, kCoarseGrid);
    } catch (const std::exception& e) {
      r.error = e.what();
      return r;
    }
    pistonopt::OptimiseConfig reference = base;
    reference.driver.algorithm = pistonopt::Algorithm::ln_cobyla;
    reference.driver.xtol_rel = 1e-6;
    reference.driver.ftol_rel = 1e-9;
    reference.driver.max_evaluations = 200;
    reference.driver.starts = 4;
    reference.driver.jobs = 1;
    r.reference = run_one("reference (COBYLA, tight, 4 starts)", reference);
    for (const pistonopt::Algorithm algorithm : pistonopt::driver_algorithms()) {
      pistonopt::OptimiseConfig config = base;
      config.driver.algorithm = algorithm;
      config.driver.max_evaluations = is_global(algorithm) ? kGlobalBudget : kLocalBudget;
      config.driver.starts = 1;
      config.driver.jobs = 1;
      r.drivers.push_back(run_one(pistonopt::to_string(algorithm), config));
    }
    auto consider = [&r](const Run& run) {
      for (const Sample& x : run.samples) {
        if (x.feasible && x.objective < r.best) {
          r.best = x.objective;
          r.best_from = run.name;
        }
      }
    };
    consider(r.reference);
    for (const Run& run : r.drivers) consider(run);
    return r;
  }();
  return s;
}

// The first feasible design of the run within f* (1 + band), or null.
const Sample* first_within(const Run& run, double best, double band) {
  for (const Sample& x : run.samples) {
    if (x.feasible && x.objective <= best * (1.0 + band)) return &x;
  }
  return nullptr;
}

void report(benchmark::State& state, const Run& run, double best, const std::string& best_from) {
  for (auto _ : state) state.SetIterationTime(run.wall_s);
  if (!run.error.empty()) {
    state.SkipWithError(run.error.c_str());
    return;
  }
  const Sample* reached = first_within(run, best, kBand);
  const Sample* tight = first_within(run, best, kTightBand);
  const pistonopt::OptimiserResult& result = run.outcome.result;
  const bool feasible = result.best.has_value() && result.best->feasible;
  const double final_w = result.best ? result.best->objective : 0.0;
  state.counters["evals_to_band"] = reached != nullptr ? reached->index : -1;
  state.counters["time_to_band_s"] = reached != nullptr ? reached->time_s : -1.0;
  state.counters["evals_to_tight"] = tight != nullptr ? tight->index : -1;
  state.counters["final_W"] = final_w;
  state.counters["final_gap"] = result.best ? final_w / best - 1.0 : 0.0;
  state.counters["feasible"] = feasible ? 1 : 0;
  state.counters["evaluations"] = run.outcome.simulations;
  state.counters["cpu_s"] = run.cpu_s;
  state.counters["best_W"] = best;
  char label[240];
  std::snprintf(label, sizeof label, "%s: %s%s; f* from %s", result.driver.c_str(),
                pistonopt::to_string(result.status),
                reached != nullptr ? "" : ", never in the band", best_from.c_str());
  state.SetLabel(label);
}

// The run of driver_algorithms()[i].
void BM_Driver(benchmark::State& state, std::size_t i) {
  const Study& s = study();
  if (!s.error.empty()) {
    state.SkipWithError(s.error.c_str());
    return;
  }
  report(state, s.drivers.at(i), s.best, s.best_from);
}

// The reference run itself, for comparison.
void BM_Reference(benchmark::State& state) {
  const Study& s = study();
  if (!s.error.empty()) {
    state.SkipWithError(s.error.c_str());
    return;
  }
  report(state, s.reference, s.best, s.best_from);
}

// Registered from main, not with BENCHMARK(): driver_algorithms() returns a
// namespace-scope vector of optim/drivers.cc, which may still be empty while
// this file's static initialisers run.
void register_benchmarks() {
  const std::vector<pistonopt::Algorithm>& algorithms = pistonopt::driver_algorithms();
  for (std::size_t i = 0; i < algorithms.size(); ++i) {
    benchmark::RegisterBenchmark(
        (std::string("BM_Driver/") + pistonopt::to_string(algorithms[i])).c_str(), BM_Driver, i)
        ->Unit(benchmark::kSecond)
        ->Iterations(1)
        ->UseManualTime();
  }
  benchmark::RegisterBenchmark("BM_Reference", BM_Reference)
      ->Unit(benchmark::kSecond)
      ->Iterations(1)
      ->UseManualTime();
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  register_benchmarks();
  benchmark::AddCustomContext("config", kOptimiseConfig);
  std::string grid;
  for (const std::string& o : kCoarseGrid) grid += (grid.empty() ? "" : ", ") + o;
  benchmark::AddCustomContext("overrides", grid);
  benchmark::AddCustomContext("budget", "max_evaluations " + std::to_string(kLocalBudget) +
                                            " (GN_*: " + std::to_string(kGlobalBudget) +
                                            "), the file's tolerances, 1 start");
  benchmark::AddCustomContext(
      "band",
      "first feasible design within 0.5 % of f*, the best feasible objective of all "
      "runs (the reference: COBYLA xtol_rel 1e-6 ftol_rel 1e-9, 4 starts x 200)");
  benchmark::AddCustomContext("work", "pistonopt::run_optimise(), wall time, one run each");
  return pistonopt_bench::run_benchmarks();
}
