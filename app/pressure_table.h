// The cylinder-pressure table of a config: a CSV file of crank angle [deg] and
// absolute pressure [bar], read once by the loader into SI samples
// (PressureSamples) that the model interpolates (CylinderPressure::from_table).
#pragma once

#include <string>

#include "model/cylinder_pressure.h"

namespace pistonopt {

// Reads the table: two columns separated by a comma or blanks; lines starting
// with '#' and one optional non-numeric header line are skipped; a last point
// at the first angle + 360 deg repeating the first pressure is dropped. The
// samples are those CylinderPressure::from_table accepts. Throws
// std::runtime_error naming the file and line on any malformed content.
PressureSamples read_pressure_table(const std::string& path);

}  // namespace pistonopt
