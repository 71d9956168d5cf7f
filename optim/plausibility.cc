#include "optim/plausibility.h"

#include <cmath>
#include <variant>

#include "model/number_format.h"
#include "optim/figures.h"
#include "optim/key_registry.h"

namespace pistonopt {

// The share of the cycle in boundary lubrication beyond which a result is
// reported as implausible for a lubricated compressor piston.
constexpr double kContactShareWarning = 0.5;
// The share of the indicated power lost in the piston's friction beyond which a
// result is reported as implausible: in a hermetic compressor all mechanical
// losses together are of the order of 10 % of the shaft power, the piston's
// part a few percent.
constexpr double kFrictionShareWarning = 0.2;

std::vector<std::string> input_warnings(const PistonModelOptions& options) {
  std::vector<std::string> warnings;
  for (const KeySpec& spec : key_registry()) {
    if (!spec.typical || !spec.read) continue;
    const KeyValue value = spec.read(options);
    const double* number = std::get_if<double>(&value);
    if (number == nullptr || !std::isfinite(*number)) continue;
    const auto [lower, upper] = *spec.typical;
    if (*number >= lower && *number <= upper) continue;
    warnings.push_back(spec.name + " = " + shortest(*number) +
                       " lies far outside what hermetic-compressor pistons use (" +
                       shortest(lower) + " to " + shortest(upper) + " " + spec.unit +
                       "): is the value in " + spec.unit + "?");
  }
  return warnings;
}

std::vector<std::string> result_warnings(const SimulationSummary& summary) {
  std::vector<std::string> warnings;
  if (!has_cycle_figures(summary)) return warnings;
  if (summary.contact_fraction > kContactShareWarning) {
    warnings.push_back("the minimum film is below 3 sigma of the roughness for " +
                       shortest(std::round(1000.0 * summary.contact_fraction) / 10.0) +
                       " % of the cycle (h_min " +
                       shortest(std::round(1e3 * summary.min_film_m * 1e6) / 1e3) +
                       " um): the piston runs in boundary lubrication; check the clearance, "
                       "roughness and viscosity units");
  }
  if (summary.indicated_power_W > 0.0 &&
      summary.power_total_W > kFrictionShareWarning * summary.indicated_power_W) {
    warnings.push_back(
        "the friction power (" + shortest(std::round(1e3 * summary.power_total_W) / 1e3) +
        " W) is " +
        shortest(std::round(1000.0 * summary.power_total_W / summary.indicated_power_W) / 10.0) +
        " % of the indicated power of the pressure cycle (" +
        shortest(std::round(1e3 * summary.indicated_power_W) / 1e3) +
        " W), where a compressor piston loses a few percent: check the viscosity, clearance and "
        "speed units");
  }
  return warnings;
}

std::vector<std::string> plausibility_warnings(const PistonModelOptions& options,
                                               const SimulationSummary& summary) {
  std::vector<std::string> warnings = input_warnings(options);
  for (auto& w : result_warnings(summary)) warnings.push_back(std::move(w));
  return warnings;
}

}  // namespace pistonopt
