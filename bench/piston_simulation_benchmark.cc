// Converged piston cycles: the cost of one `pistonopt simulate` of the base case
// (configs/base.toml) from the loaded options to the periodic steady state
// (start-up cycle, shooting, last cycle), the unit of work of every design study.
//
// Each iteration runs pistonopt::simulate() from scratch (mesh, pattern analysis,
// all cycles); the config is loaded once, outside the timed loop. Counters:
//   cycles        crank cycles integrated per simulation (start-up, shooting, plain)
//   steps_per_s   crank steps integrated per second of CPU time
//   per_step      CPU time per crank step (the inverse of steps_per_s; seconds in
//                 the JSON output, printed with an SI prefix, e.g. 89us)
//   newton_per_step  Newton iterations of the equations of motion per crank step
// and the label says whether every run converged (and at which grid and step).
//
//   build/piston_simulation_benchmark --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true   (one command line)
#include <benchmark/benchmark.h>

#include <cstdint>
#include <cstdio>
#include <exception>
#include <numbers>
#include <string>
#include <vector>

#include "model/piston_simulation.h"
#include "optim/config.h"

namespace {

const std::string kBaseConfig = std::string(PISTONOPT_SOURCE_DIR) + "/configs/base.toml";

// The "thesis" grid of issue 2: 17 axial nodes x 11 circumferential nodes per patch.
const std::vector<std::string> kThesisGrid = {"numerics.axial_nodes=17",
                                              "numerics.circumferential_nodes=11"};

std::string grid_override(const char* key, int64_t value) {
  return std::string(key) + "=" + std::to_string(value);
}

// Runs simulate() once per iteration and reports the counters above; skips the
// benchmark with the loader's message if the options cannot be loaded.
void run_converged_cycles(benchmark::State& state, const std::vector<std::string>& overrides,
                          const std::string& what) {
  pistonopt::PistonModelOptions options;
  try {
    options = pistonopt::load_config(kBaseConfig, overrides);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }

  double steps = 0.0, newton = 0.0;
  int cycles = 0, runs = 0, converged_runs = 0, steps_per_cycle = 0;
  for (auto _ : state) {
    pistonopt::SimulationResult result = pistonopt::simulate(options);
    benchmark::DoNotOptimize(result.summary.power_total_W);
    benchmark::DoNotOptimize(result.steps.data());
    const pistonopt::SimulationSummary& s = result.summary;
    cycles = s.cycles;
    steps_per_cycle = s.steps_per_cycle;
    steps += static_cast<double>(s.cycles) * s.steps_per_cycle;
    newton += s.newton_iterations;
    ++runs;
    if (s.converged()) ++converged_runs;
    benchmark::ClobberMemory();
  }

  state.counters["cycles"] = cycles;
  state.counters["steps_per_s"] = benchmark::Counter(steps, benchmark::Counter::kIsRate);
  // kIsRate | kInvert: CPU seconds per crank step (printed with an SI prefix, "89us").
  state.counters["per_step"] =
      benchmark::Counter(steps, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["newton_per_step"] = steps > 0.0 ? newton / steps : 0.0;
  const int nodes_axial = options.numerics.axial_nodes;
  const int nodes_circ = options.numerics.circumferential_nodes;
  char label[160];
  std::snprintf(label, sizeof label, "%s %dx%d %d steps/cycle: %s (%d/%d)", what.c_str(),
                nodes_axial, nodes_circ, steps_per_cycle,
                converged_runs == runs ? "converged" : "NOT CONVERGED", converged_runs, runs);
  state.SetLabel(label);
}

// The acceptance case of issue 2: the base case at the thesis grid, converged.
void BM_BaseCaseConverged(benchmark::State& state) {
  run_converged_cycles(state, kThesisGrid, "base.toml thesis grid");
}
BENCHMARK(BM_BaseCaseConverged)->Unit(benchmark::kMillisecond)->Iterations(10);

// Grid sweep: range(0) axial nodes x range(1) circumferential nodes per patch.
void BM_BaseCaseGrid(benchmark::State& state) {
  run_converged_cycles(state,
                       {grid_override("numerics.axial_nodes", state.range(0)),
                        grid_override("numerics.circumferential_nodes", state.range(1))},
                       "base.toml");
}
BENCHMARK(BM_BaseCaseGrid)
    ->ArgNames({"axial", "circ"})
    ->Args({17, 11})
    ->Args({25, 16})
    ->Args({33, 21})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);

// Cavitation model at the thesis grid: range(0) = 0 half-Sommerfeld (the
// published base case, base.toml), 1 Reynolds (Swift-Stieber complementarity,
// the tool's default).
void BM_BaseCaseCavitation(benchmark::State& state) {
  std::vector<std::string> overrides = kThesisGrid;
  const bool reynolds = state.range(0) != 0;
  overrides.push_back(reynolds ? "model.cavitation=reynolds" : "model.cavitation=half_sommerfeld");
  run_converged_cycles(
      state, overrides,
      reynolds ? "base.toml cavitation=reynolds" : "base.toml cavitation=half_sommerfeld");
}
BENCHMARK(BM_BaseCaseCavitation)
    ->ArgName("reynolds")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("config", kBaseConfig);
  benchmark::AddCustomContext("thesis_grid", "numerics.axial_nodes=17 circumferential_nodes=11");
  try {
    const pistonopt::PistonModelOptions base = pistonopt::load_config(kBaseConfig);
    char grid[160];
    std::snprintf(grid, sizeof grid, "axial_nodes=%d circumferential_nodes=%d step_deg=%g",
                  base.numerics.axial_nodes, base.numerics.circumferential_nodes,
                  base.numerics.step_rad * 180.0 / std::numbers::pi);
    benchmark::AddCustomContext("base_numerics", grid);
    benchmark::AddCustomContext("base_cavitation",
                                base.model.cavitation == pistonopt::CavitationModel::reynolds
                                    ? "reynolds"
                                    : "half_sommerfeld");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  benchmark::AddCustomContext("work", "pistonopt::simulate() to the periodic steady state");
#ifdef NDEBUG
  benchmark::AddCustomContext("pistonopt_build", "NDEBUG (optimised)");
#else
  benchmark::AddCustomContext("pistonopt_build", "assertions on (not a Release build)");
#endif
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
