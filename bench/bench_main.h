// The end of every benchmark program's main(): the context lines every table
// carries (compiler and whether pistonopt was built optimised), then the run.
#pragma once

#include <benchmark/benchmark.h>

namespace pistonopt_bench {

inline int run_benchmarks() {
  benchmark::AddCustomContext("compiler", __VERSION__);
#ifdef NDEBUG
  benchmark::AddCustomContext("pistonopt_build", "NDEBUG (optimised)");
#else
  benchmark::AddCustomContext("pistonopt_build", "assertions on (not a Release build)");
#endif
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace pistonopt_bench
