// libFuzzer target: the cylinder pressure table reader on arbitrary bytes,
// directly (read_pressure_table, then CylinderPressure::from_table with both
// interpolations) and through the config loader (pressure.source = "table").
// The reader must return or throw std::runtime_error, the loader
// ConfigError; a table that loads must give a finite, positive pressure at every
// crank angle (checked at 721 angles). Anything else is a bug.
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <stdexcept>
#include <string>

#include "model/cylinder_pressure.h"
#include "app/config.h"
#include "app/pressure_table.h"

namespace {

const std::string kTablePath = (std::filesystem::temp_directory_path() /
                                ("pistonopt_fuzz_table_" + std::to_string(::getpid()) + ".csv"))
                                   .string();

void check_table(const pistonopt::CylinderPressure& table) {
  for (int i = 0; i <= 720; ++i) {
    const double p = table.absolute_Pa(i * std::numbers::pi / 360.0);
    if (!std::isfinite(p) || !(p > 0.0)) std::abort();  // a table that loads must be usable
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  {
    std::ofstream out(kTablePath, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  for (const auto interpolation : {pistonopt::PressureInterpolation::monotone_cubic,
                                   pistonopt::PressureInterpolation::linear}) {
    try {
      const pistonopt::PressureSamples samples = pistonopt::read_pressure_table(kTablePath);
      check_table(pistonopt::CylinderPressure::from_table(samples.crank_deg, samples.absolute_Pa,
                                                          interpolation));
    } catch (const std::runtime_error&) {
    }
  }
  try {
    (void)pistonopt::load_config(PISTONOPT_SOURCE_DIR "/configs/base_table.toml",
                                 {"pressure.table=\"" + kTablePath + "\""});
  } catch (const pistonopt::ConfigError&) {
  }
  return 0;
}
