// The coarse Pareto problem of the piston's Pareto tests (pareto_run_test,
// pareto_fault_test): configs/base.toml on a 9 x 5 grid at 2 deg with rough
// surfaces (sigma 0.6 um, contact in reach), groove width x oil viscosity,
// total power as the objective. Each test appends its [driver] and [pareto].
#pragma once

#include <string>

#include "app/output.h"

namespace pistonopt_test {

inline std::string coarse_pareto_problem() {
  return "base = " + pistonopt::json_quote(std::string(PISTONOPT_SOURCE_DIR "/configs/base.toml")) +
         "\n"
         "set = [\"numerics.axial_nodes = 9\", \"numerics.circumferential_nodes = 5\",\n"
         "       \"numerics.step_deg = 2\", \"surface.roughness_um = 0.6\",\n"
         "       \"surface.piston_roughness_um = 0.4242640687\",\n"
         "       \"surface.bore_roughness_um = 0.4242640687\"]\n"
         "[[variable]]\nkey = \"groove.width_mm\"\nlower = 1.0\nupper = 8.0\n"
         "[[variable]]\nkey = \"lubricant.viscosity_Pa_s\"\nlower = 0.0005\nupper = 0.003\n"
         "[objective]\nfigure = \"power_total_W\"\n";
}

}  // namespace pistonopt_test
