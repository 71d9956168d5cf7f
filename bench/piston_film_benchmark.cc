// One film evaluation, PistonFilm::evaluate (model/piston_film.h): film and
// squeeze rate at every node, assembly and factorisation of the Reynolds system
// (and, with cavitation=reynolds, the active-set iterations), contact, friction
// and the load integrals; with the Jacobian also the four derivative
// right-hand sides and their back-substitution. This is the inner kernel of every
// Newton iteration of a crank step.
//
// The base case (configs/base.toml) at one fixed, moderately eccentric and tilted
// pose during compression (no asperity contact: h_min ~ 1.2 um > 3 sigma):
//   x_cm = 1 um, phi = 0.1 mrad, x_cm' = 0.2 mm/s, phi' = -0.03 rad/s,
//   U = 2.5 m/s, p_head = 3 bar gauge.
// Arguments: axial nodes, circumferential nodes per patch, jacobian (0/1),
// reynolds (0 = half-Sommerfeld as in base.toml, 1 = Swift-Stieber
// complementarity). At a fixed pose the complementarity iteration is warm-started
// from the previous call's active set, so it converges at once: this measures
// the best case of the Reynolds cavitation, not its cost after a real step.
// Counters: unknowns (free pressure nodes of the half domain), evals_per_s
// (evaluations per second of CPU time) and unknowns_per_s (unknowns x evals/s).
//
//   build/piston_film_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cstdio>
#include <exception>
#include <string>

#include "bench/bench_main.h"
#include "model/piston_film.h"
#include "app/config.h"

namespace {

const std::string kBaseConfig = std::string(PISTONOPT_SOURCE_DIR) + "/configs/base.toml";

const pistonopt::Pose kPose{1.0e-6, 1.0e-4};  // x_cm [m], phi [rad]
const pistonopt::Pose kRate{2.0e-4, -0.03};   // x_cm' [m/s], phi' [rad/s]
constexpr double kSlidingVelocity_m_s = 2.5;  // U
constexpr double kHeadPressure_Pa = 3.0e5;    // gauge

void BM_FilmEvaluate(benchmark::State& state) {
  const int axial = static_cast<int>(state.range(0));
  const int circ = static_cast<int>(state.range(1));
  const bool jacobian = state.range(2) != 0;
  const bool reynolds = state.range(3) != 0;
  pistonopt::PistonModelOptions options;
  try {
    options = pistonopt::load_config(
        kBaseConfig, {reynolds ? "model.cavitation=reynolds" : "model.cavitation=half_sommerfeld"});
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  pistonopt::PistonFilm film(options, pistonopt::MeshOptions{axial, circ, 0});
  // Warm-up call outside the loop: first factorisation and, with reynolds, the
  // active set the timed calls start from.
  const pistonopt::FilmLoad& first =
      film.evaluate(kPose, kRate, kSlidingVelocity_m_s, kHeadPressure_Pa, jacobian);
  if (!first.ok) {
    state.SkipWithError("the cavitation iteration failed at the benchmark pose");
    return;
  }

  bool all_ok = true;
  for (auto _ : state) {
    const pistonopt::FilmLoad& load =
        film.evaluate(kPose, kRate, kSlidingVelocity_m_s, kHeadPressure_Pa, jacobian);
    benchmark::DoNotOptimize(load.load.data());
    benchmark::DoNotOptimize(load.d_pose.data());
    benchmark::DoNotOptimize(load.d_rate.data());
    all_ok = all_ok && load.ok;
    benchmark::ClobberMemory();
  }

  const double unknowns = film.reynolds().unknowns();
  state.counters["unknowns"] = unknowns;
  state.counters["evals_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["unknowns_per_s"] = benchmark::Counter(
      unknowns * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  char label[160];
  std::snprintf(label, sizeof label,
                "%dx%d %s %s, F=%.1f N, M=%.3g N m, h_min=%.2f um, active-set its %d%s", axial,
                circ, jacobian ? "with Jacobian" : "no Jacobian",
                reynolds ? "reynolds" : "half_sommerfeld", film.last_load().load[0],
                film.last_load().load[1], film.last_load().min_film_m * 1e6,
                film.reynolds().active_set_iterations(), all_ok ? "" : " (FAILED)");
  state.SetLabel(label);
}

void film_arguments(benchmark::internal::Benchmark* b) {
  b->ArgNames({"axial", "circ", "jacobian", "reynolds"});
  const int grids[][2] = {{17, 11}, {33, 21}, {65, 41}};
  for (int reynolds = 0; reynolds <= 1; ++reynolds)
    for (const auto& g : grids)
      for (int jacobian = 0; jacobian <= 1; ++jacobian) b->Args({g[0], g[1], jacobian, reynolds});
}
BENCHMARK(BM_FilmEvaluate)->Apply(film_arguments)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("config", kBaseConfig);
  benchmark::AddCustomContext("pose", "x_cm=1um phi=0.1mrad x_cm'=0.2mm/s phi'=-0.03rad/s");
  benchmark::AddCustomContext("load", "U=2.5m/s p_head=3bar gauge");
  benchmark::AddCustomContext("work", "PistonFilm::evaluate, one call per iteration");
  return pistonopt_bench::run_benchmarks();
}
