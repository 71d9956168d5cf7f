// Warnings for a run that is valid but not what a hermetic-compressor piston
// looks like, most often a unit slip (a viscosity given in mPa s under the
// Pa_s key, a clearance in mm under the um key). Inputs: every key whose
// registry entry states a typical band (KeySpec::typical) and lies outside it.
// Results: a minimum film below 3 sigma of the roughness for most of the cycle
// (the piston runs in boundary lubrication), a friction power above 20 % of the
// indicated power of the pressure cycle. A warning never changes a figure
// or an exit code; the commands print them on stderr and list them in their
// JSON (`warnings`).
#pragma once

#include <string>
#include <vector>

#include "model/piston_options.h"
#include "model/piston_simulation.h"

namespace pistonopt {

std::vector<std::string> input_warnings(const PistonModelOptions& options);

// The result's warnings (none without a completed cycle).
std::vector<std::string> result_warnings(const SimulationSummary& summary);

// Both, inputs first.
std::vector<std::string> plausibility_warnings(const PistonModelOptions& options,
                                               const SimulationSummary& summary);

}  // namespace pistonopt
