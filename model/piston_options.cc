#include "model/piston_options.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "model/number_format.h"

namespace pistonopt {
namespace {

[[noreturn]] void throw_field(const std::string& field, double value, const std::string& allowed) {
  throw std::invalid_argument("PistonModelOptions." + field + " = " + shortest(value) +
                              " is invalid: must be " + allowed);
}

void require_positive(const std::string& field, double value) {
  if (!std::isfinite(value) || !(value > 0.0)) throw_field(field, value, "finite and > 0");
}

void require_non_negative(const std::string& field, double value) {
  if (!std::isfinite(value) || !(value >= 0.0)) throw_field(field, value, "finite and >= 0");
}

// Strictly inside (0, upper); upper_name names the bound in the message.
void require_inside(const std::string& field, double value, double upper,
                    const std::string& upper_name) {
  if (!std::isfinite(value) || !(value > 0.0) || !(value < upper)) {
    throw_field(field, value, "strictly inside (0, " + upper_name + " = " + shortest(upper) + ")");
  }
}

void require_int_range(const std::string& field, int value, int lower, int upper) {
  if (value < lower || value > upper) {
    throw std::invalid_argument("PistonModelOptions." + field + " = " + std::to_string(value) +
                                " is invalid: must be in [" + std::to_string(lower) + ", " +
                                std::to_string(upper) + "]");
  }
}

}  // namespace

double simulation_memory_bytes(const PistonModelOptions& options) {
  const double axial = options.numerics.axial_nodes;
  const double circumferential = options.numerics.circumferential_nodes;
  const double unknowns = 2.0 * axial * circumferential;
  const double half_bandwidth = std::min(axial, circumferential);
  return unknowns * (3400.0 + 8.0 * (half_bandwidth + 1.0));
}

void PistonModelOptions::validate() const {
  constexpr double deg = std::numbers::pi / 180.0;
  constexpr double kGiB = 1024.0 * 1024.0 * 1024.0;

  // Piston.
  require_positive("piston.diameter_m", piston.diameter_m);
  require_positive("piston.length_m", piston.length_m);
  require_positive("piston.mass_kg", piston.mass_kg);
  require_positive("piston.inertia_kg_m2", piston.inertia_kg_m2);
  const double length = piston.length_m;
  require_inside("piston.cm_from_skirt_m", piston.cm_from_skirt_m, length, "piston.length_m");
  require_inside("piston.wristpin_from_skirt_m", piston.wristpin_from_skirt_m, length,
                 "piston.length_m");
  require_positive("piston.clearance_m", piston.clearance_m);
  if (!(piston.clearance_m < 0.5 * piston.diameter_m)) {
    throw_field("piston.clearance_m", piston.clearance_m,
                "< piston radius = " + shortest(0.5 * piston.diameter_m));
  }

  // Groove: both lands must have positive length, so the groove touches neither end.
  if (groove.enabled) {
    require_inside("groove.edge_from_skirt_m", groove.edge_from_skirt_m, length, "piston.length_m");
    require_positive("groove.width_m", groove.width_m);
    const double head_edge = groove.edge_from_skirt_m + groove.width_m;
    if (!(head_edge < length)) {
      throw std::invalid_argument(
          "PistonModelOptions.groove.edge_from_skirt_m + groove.width_m = " + shortest(head_edge) +
          " is invalid: must be < piston.length_m = " + shortest(length) +
          " (the groove must not reach the head end)");
    }
    require_positive("groove.depth_m", groove.depth_m);
  }

  crank.validate();

  require_positive("lubricant.viscosity_Pa_s", lubricant.viscosity_Pa_s);

  // Surface.
  require_positive("surface.roughness_m", surface.roughness_m);
  require_non_negative("surface.piston_roughness_m", surface.piston_roughness_m);
  require_non_negative("surface.bore_roughness_m", surface.bore_roughness_m);
  if (surface.piston_roughness_m > 0.0 || surface.bore_roughness_m > 0.0) {
    const double combined = std::hypot(surface.piston_roughness_m, surface.bore_roughness_m);
    if (std::abs(combined - surface.roughness_m) > 1e-3 * combined) {
      throw_field("surface.roughness_m", surface.roughness_m,
                  "sqrt(piston_roughness_m^2 + bore_roughness_m^2) = " + std::to_string(combined) +
                      " when those are given");
    }
  }
  if (!std::isfinite(surface.pattern_ratio) ||
      !(surface.pattern_ratio >= ModelLimits::kMinPatternRatio) ||
      !(surface.pattern_ratio <= ModelLimits::kMaxPatternRatio)) {
    throw_field("surface.pattern_ratio", surface.pattern_ratio,
                "in [1/9, 9] (range of the Patir-Cheng flow-factor tables)");
  }
  require_positive("surface.composite_modulus_Pa", surface.composite_modulus_Pa);
  require_positive("surface.sigma_eta_beta", surface.sigma_eta_beta);
  require_positive("surface.sigma_over_beta", surface.sigma_over_beta);
  require_non_negative("surface.boundary_friction", surface.boundary_friction);
  require_non_negative("surface.wear_coefficient", surface.wear_coefficient);
  require_positive("surface.hardness_Pa", surface.hardness_Pa);

  // Model.
  const double half_angle = model.patch_half_angle_rad;
  if (!std::isfinite(half_angle) || !(half_angle > 0.0) ||
      !(half_angle <= ModelLimits::kMaxPatchHalfAngleDeg * deg * (1 + 1e-12))) {
    throw_field("model.patch_half_angle_rad", half_angle, "in (0, pi/2] (0 to 90 deg)");
  }

  // Numerics.
  // Both ends and, with a groove, both groove edges are nodes.
  require_int_range("numerics.axial_nodes", numerics.axial_nodes, groove.enabled ? 4 : 3,
                    ModelLimits::kMaxNodes);
  require_int_range("numerics.circumferential_nodes", numerics.circumferential_nodes,
                    ModelLimits::kMinCircumferentialNodes, ModelLimits::kMaxNodes);
  const double step = numerics.step_rad;
  const double max_step = ModelLimits::kMaxStepDeg * deg;
  if (!std::isfinite(step) || !(step > 0.0) || !(step <= max_step * (1 + 1e-12))) {
    throw_field(
        "numerics.step_rad", step,
        "in (0, " + shortest(ModelLimits::kMaxStepDeg) + " deg] = (0, " + shortest(max_step) + "]");
  }
  const double steps_per_cycle = 2.0 * std::numbers::pi / step;
  if (!(steps_per_cycle <= ModelLimits::kMaxStepsPerCycle * (1 + 1e-12))) {
    throw_field("numerics.step_rad", step,
                ">= " + shortest(ModelLimits::kMinStepDeg) + " deg (at most " +
                    std::to_string(ModelLimits::kMaxStepsPerCycle) + " steps per cycle)");
  }
  if (std::abs(steps_per_cycle - std::round(steps_per_cycle)) > 1e-9 * steps_per_cycle) {
    throw_field(
        "numerics.step_rad", step,
        "a divisor of 2 pi (360 deg / step = " + shortest(steps_per_cycle) + " is not an integer)");
  }
  // Intervals on the skirt land: 0 (proportional to the land lengths) or leaving at
  // least one interval for the head land.
  if (groove.enabled) {
    require_int_range("numerics.skirt_land_intervals", numerics.skirt_land_intervals, 0,
                      numerics.axial_nodes - 3);
  } else if (numerics.skirt_land_intervals < 0) {
    require_int_range("numerics.skirt_land_intervals", numerics.skirt_land_intervals, 0,
                      ModelLimits::kMaxNodes);
  }
  if (!(simulation_memory_bytes(*this) <= ModelLimits::kMaxSimulationBytes)) {
    throw std::invalid_argument(
        "PistonModelOptions.numerics: a grid of " + std::to_string(numerics.axial_nodes) + " x " +
        std::to_string(numerics.circumferential_nodes) + " nodes needs about " +
        shortest(simulation_memory_bytes(*this) / kGiB) + " GiB, more than the " +
        shortest(ModelLimits::kMaxSimulationBytes / kGiB) + " GiB allowed");
  }
  require_positive("numerics.periodic_tolerance", numerics.periodic_tolerance);
  if (numerics.max_cycles < 1) {
    throw std::invalid_argument("PistonModelOptions.numerics.max_cycles = " +
                                std::to_string(numerics.max_cycles) + " is invalid: must be >= 1");
  }
  if (numerics.max_shooting_iterations < 0) {
    throw std::invalid_argument("PistonModelOptions.numerics.max_shooting_iterations = " +
                                std::to_string(numerics.max_shooting_iterations) +
                                " is invalid: must be >= 0");
  }
  if (numerics.coarse_start_factor < 1) {
    throw std::invalid_argument("PistonModelOptions.numerics.coarse_start_factor = " +
                                std::to_string(numerics.coarse_start_factor) +
                                " is invalid: must be >= 1");
  }
  const double floor = numerics.film_floor_fraction;
  if (!std::isfinite(floor) || !(floor > 0.0) || !(floor <= ModelLimits::kMaxFilmFloorFraction)) {
    throw_field("numerics.film_floor_fraction", floor,
                "in (0, " + shortest(ModelLimits::kMaxFilmFloorFraction) + "]");
  }

  // Pressure.
  require_positive("pressure.shell_Pa", pressure.shell_Pa);
  if (pressure.source == PressureSource::table) {
    if (pressure.table.crank_deg.size() < 3 ||
        pressure.table.crank_deg.size() != pressure.table.absolute_Pa.size()) {
      throw std::invalid_argument(
          "PistonModelOptions.pressure.table has " +
          std::to_string(pressure.table.crank_deg.size()) + " angles and " +
          std::to_string(pressure.table.absolute_Pa.size()) +
          " pressures: at least 3 of each, as many of both, are needed when pressure.source = "
          "table");
    }
  } else {
    pressure.ideal.validate();
  }
}

}  // namespace pistonopt
