#include "model/piston_options.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "model/field_relations.h"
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

void require_int_range(const std::string& field, int value, int lower, int upper) {
  if (value < lower || value > upper) {
    throw std::invalid_argument("PistonModelOptions." + field + " = " + std::to_string(value) +
                                " is invalid: must be in [" + std::to_string(lower) + ", " +
                                std::to_string(upper) + "]");
  }
}

double round_to(double value, int digits) {
  const double scale = std::pow(10.0, digits);
  return std::round(value * scale) / scale;
}

// The thinnest film of the centred piston along the thrust line (the relief of
// the ovality is 0 there), on 201 points: where a hot piston would touch first.
struct CentredFilm {
  double film_m = 0.0;
  double xi_m = 0.0;
};
CentredFilm least_centred_film(const PistonModelOptions& o) {
  CentredFilm least{std::numeric_limits<double>::infinity(), 0.0};
  for (int i = 0; i <= 200; ++i) {
    const double xi = o.piston.length_m * i / 200.0;
    const double h = centred_film_m(o, xi, 0.0);
    if (h < least.film_m) least = {h, xi};
  }
  return least;
}

// The stroke: the wristpin's travel between the dead centres [m].
double stroke_m(const PistonModelOptions& o) {
  const SliderCrank crank(o.crank);
  return crank.z_top_m() - crank.z_bottom_m();
}

using Relation = RelationOf<PistonModelOptions>;
#define F(member) PISTONOPT_FIELD(PistonModelOptions, member)

// The relations between the fields, in the order validate() checks them (those
// of SliderCrankOptions and IdealCycleOptions are beside their own validate()).
const std::vector<Relation>& relations() {
  static const std::vector<Relation> table = [] {
    using Sum = SumOf<PistonModelOptions>;
    using O = PistonModelOptions;
    const Relation::Test groove = [](const O& o) { return o.groove.enabled; };
    std::vector<Relation> t;
    // The piston's own geometry.
    t.push_back(Relation(F(piston.cm_from_skirt_m)).above(0.0).below(F(piston.length_m)));
    t.push_back(Relation(F(piston.wristpin_from_skirt_m)).above(0.0).below(F(piston.length_m)));
    t.push_back(Relation(F(piston.clearance_m))
                    .above(0.0)
                    .below(Sum::half(F(piston.diameter_m)))
                    .because("(less than the piston radius)"));
    // Profile: the crown of a barrel on the piston.
    t.push_back(Relation(F(profile.barrel_from_skirt_m))
                    .at_least(0.0)
                    .at_most(F(piston.length_m))
                    .when("when {profile.barrel_m} > 0",
                          [](const O& o) { return o.profile.barrel_m > 0.0; }));
    // Thermal growth: the hot piston still fits the hot bore.
    t.push_back(Relation::predicate(
        F(thermal.piston_temperature_C),
        {F(thermal.bore_temperature_C), F(thermal.reference_temperature_C),
         F(thermal.piston_expansion_per_K), F(thermal.bore_expansion_per_K),
         F(thermal.head_excess_K), F(piston.clearance_m)},
        "low enough with {thermal.bore_temperature_C}, {thermal.reference_temperature_C}, "
        "{thermal.piston_expansion_per_K}, {thermal.bore_expansion_per_K}, "
        "{thermal.head_excess_K} and {piston.clearance_m} for the hot piston to fit the hot bore",
        [](const O& o) { return !o.thermal.enabled || least_centred_film(o).film_m > 0.0; },
        [](const O& o) {
          const CentredFilm least = least_centred_film(o);
          return "low enough for the hot piston to fit the hot bore (the running clearance is " +
                 shortest(round_to(running_clearance_m(o) * 1e6, 4)) + " um; the centred film " +
                 shortest(round_to(least.film_m * 1e6, 4)) + " um at " +
                 shortest(round_to(least.xi_m * 1e3, 4)) +
                 " mm from the skirt end: the clearance closes)";
        }));
    // Groove: both lands must have positive length, so the groove touches neither end.
    t.push_back(Relation(F(groove.edge_from_skirt_m))
                    .above(0.0)
                    .below(F(piston.length_m))
                    .when("", groove)
                    .because("(the skirt land must have a positive length)"));
    t.push_back(Relation(F(groove.width_m)).above(0.0).when("", groove));
    t.push_back(Relation(F(groove.width_m))
                    .compared(Sum(F(groove.edge_from_skirt_m)) + F(groove.width_m))
                    .below(F(piston.length_m))
                    .when("", groove)
                    .because("(the groove must not reach the head end)"));
    // Bore: the whole piston in it at top dead centre, part of it at bottom
    // dead centre.
    const Relation::Test bore_given = [](const O& o) { return o.bore.length_m > 0.0; };
    t.push_back(Relation(F(bore.length_m))
                    .at_least(F(piston.length_m))
                    .when("when given", bore_given)
                    .because("(the whole piston is in the bore at top dead centre)"));
    t.push_back(Relation::predicate(
        F(bore.length_m), {F(crank.crank_radius_m), F(crank.rod_length_m), F(crank.offset_m)},
        "longer than the stroke of {crank.crank_radius_m}, {crank.rod_length_m} and "
        "{crank.offset_m} (part of the piston stays in the bore at bottom dead centre)",
        [](const O& o) { return !(o.bore.length_m > 0.0) || o.bore.length_m > stroke_m(o); },
        [](const O& o) {
          return "longer than the stroke (" + shortest(round_to(stroke_m(o) * 1e3, 4)) +
                 " mm: part of the piston stays in the bore at bottom dead centre)";
        }));
    // Surface: sigma = sqrt(piston^2 + bore^2) when those are given.
    t.push_back(
        Relation(F(surface.roughness_m))
            .near(Sum::root_sum_square(F(surface.piston_roughness_m), F(surface.bore_roughness_m)),
                  1e-3)
            .when("when {surface.piston_roughness_m} and {surface.bore_roughness_m} are given",
                  [](const O& o) {
                    return o.surface.piston_roughness_m > 0.0 || o.surface.bore_roughness_m > 0.0;
                  }));
    // Numerics: both ends and, with a groove, both groove edges are nodes.
    t.push_back(Relation(F(numerics.axial_nodes)).at_least(3.0).at_most(ModelLimits::kMaxNodes));
    t.push_back(Relation(F(numerics.axial_nodes))
                    .at_least(4.0)
                    .at_most(ModelLimits::kMaxNodes)
                    .when("with a groove", groove)
                    .because("(both piston ends and both groove edges are nodes)"));
    // Intervals on the skirt land: 0 (half of the land intervals) or leaving at least
    // one interval for the head land.
    t.push_back(Relation(F(numerics.skirt_land_intervals))
                    .at_least(0.0)
                    .at_most(Sum(F(numerics.axial_nodes)) - 3.0)
                    .when("with a groove", groove));
    t.push_back(Relation(F(numerics.skirt_land_intervals)).at_least(0.0));
    // The memory of the grid, estimated before anything is allocated.
    constexpr double kGiB = 1024.0 * 1024.0 * 1024.0;
    const std::string memory = shortest(ModelLimits::kMaxSimulationBytes / kGiB) + " GiB";
    t.push_back(Relation::predicate(
        F(numerics.axial_nodes), {F(numerics.circumferential_nodes)},
        "small enough with {numerics.circumferential_nodes} for the grid to need at most " + memory,
        [](const O& o) { return simulation_memory_bytes(o) <= ModelLimits::kMaxSimulationBytes; },
        [memory](const O& o) {
          return "small enough for the grid to need at most " + memory + " (" +
                 std::to_string(o.numerics.axial_nodes) + " x " +
                 std::to_string(o.numerics.circumferential_nodes) + " nodes need about " +
                 shortest(std::round(10 * simulation_memory_bytes(o) / kGiB) / 10) +
                 " GiB; e.g. 513 x 321 nodes need about 2 GiB)";
        }));
    // A whole number of crank steps per cycle.
    t.push_back(Relation::predicate(
        F(numerics.step_rad), {}, "a divisor of 360 deg",
        [](const O& o) {
          const double steps = 2.0 * std::numbers::pi / o.numerics.step_rad;
          return std::abs(steps - std::round(steps)) <= 1e-9 * steps;
        },
        [](const O& o) {
          return "a divisor of 360 deg (360 deg / step = " +
                 ten_digits(2.0 * std::numbers::pi / o.numerics.step_rad) +
                 " is not an integer; e.g. 0.25, 0.5, 1 or 2 deg)";
        }));
    return t;
  }();
  return table;
}

#undef F

}  // namespace

double simulation_memory_bytes(const PistonModelOptions& options) {
  const double axial = options.numerics.axial_nodes;
  const double circumferential = options.numerics.circumferential_nodes;
  const double unknowns = 2.0 * axial * circumferential;
  const double half_bandwidth = std::min(axial, circumferential);
  return unknowns * (3400.0 + 8.0 * (half_bandwidth + 1.0));
}

double ProfileOptions::relief_m(double xi, double theta, double length_m) const {
  double r = taper_m * xi / length_m;
  if (barrel_m > 0.0) {
    const double reach =
        xi < barrel_from_skirt_m ? barrel_from_skirt_m : length_m - barrel_from_skirt_m;
    if (reach > 0.0) {
      const double s = (xi - barrel_from_skirt_m) / reach;
      r += barrel_m * s * s;
    }
  }
  if (ovality_m > 0.0) {
    const double sine = std::sin(theta);
    r += ovality_m * sine * sine;
  }
  return r;
}

double running_clearance_m(const PistonModelOptions& o) {
  const ThermalOptions& t = o.thermal;
  if (!t.enabled) return o.piston.clearance_m;
  const double radius = 0.5 * o.piston.diameter_m;
  return o.piston.clearance_m +
         radius * (t.bore_expansion_per_K * (t.bore_temperature_C - t.reference_temperature_C) -
                   t.piston_expansion_per_K * (t.piston_temperature_C - t.reference_temperature_C));
}

double centred_film_m(const PistonModelOptions& o, double xi, double theta) {
  const double length = o.piston.length_m;
  double h = running_clearance_m(o) + o.profile.relief_m(xi, theta, length);
  if (o.thermal.enabled) {
    h -= 0.5 * o.piston.diameter_m * o.thermal.piston_expansion_per_K * o.thermal.head_excess_K *
         xi / length;
  }
  return h;
}

double uncovered_length_m(const PistonModelOptions& o, double z_top_m, double z_m) {
  if (!(o.bore.length_m > 0.0)) return 0.0;
  // The skirt end at z - xi_pin, the bore's end at the crown's TDC position
  // z_top + L - xi_pin less the bore's length.
  const double uncovered = z_top_m + o.piston.length_m - o.bore.length_m - z_m;
  return std::clamp(uncovered, 0.0, o.piston.length_m);
}

std::vector<FieldRelation> piston_model_relations() {
  std::vector<FieldRelation> statements;
  for (const auto& relation : relations()) statements.push_back(relation.statement());
  for (const auto& relation : slider_crank_relations()) {
    statements.push_back(relation.within("crank."));
  }
  for (const auto& relation : ideal_cycle_relations()) {
    statements.push_back(relation.within("pressure.ideal."));
  }
  return statements;
}

void PistonModelOptions::validate() const {
  constexpr double deg = std::numbers::pi / 180.0;
  constexpr const char* kOwner = "PistonModelOptions";

  // Piston.
  require_positive("piston.diameter_m", piston.diameter_m);
  require_positive("piston.length_m", piston.length_m);
  require_positive("piston.mass_kg", piston.mass_kg);
  require_positive("piston.inertia_kg_m2", piston.inertia_kg_m2);
  if (groove.enabled) require_positive("groove.depth_m", groove.depth_m);
  require_non_negative("profile.taper_m", profile.taper_m);
  require_non_negative("profile.barrel_m", profile.barrel_m);
  require_non_negative("profile.ovality_m", profile.ovality_m);
  if (thermal.enabled) {
    for (const auto& [field, value] :
         {std::pair{"thermal.piston_temperature_C", thermal.piston_temperature_C},
          std::pair{"thermal.bore_temperature_C", thermal.bore_temperature_C},
          std::pair{"thermal.reference_temperature_C", thermal.reference_temperature_C}}) {
      if (!std::isfinite(value) || !(value > -273.15)) {
        throw_field(field, value, "finite and above absolute zero (-273.15 degC)");
      }
    }
    require_non_negative("thermal.piston_expansion_per_K", thermal.piston_expansion_per_K);
    require_non_negative("thermal.bore_expansion_per_K", thermal.bore_expansion_per_K);
    if (!std::isfinite(thermal.head_excess_K)) {
      throw_field("thermal.head_excess_K", thermal.head_excess_K, "finite");
    }
  }
  require_non_negative("bore.length_m", bore.length_m);
  if (!std::isfinite(profile.barrel_from_skirt_m)) {
    throw_field("profile.barrel_from_skirt_m", profile.barrel_from_skirt_m, "finite");
  }

  try {
    crank.validate();
  } catch (const FieldRelationError& e) {
    throw e.within(kOwner, "crank.");
  }

  require_positive("lubricant.viscosity_Pa_s", lubricant.viscosity_Pa_s);

  // Surface.
  require_positive("surface.roughness_m", surface.roughness_m);
  require_non_negative("surface.piston_roughness_m", surface.piston_roughness_m);
  require_non_negative("surface.bore_roughness_m", surface.bore_roughness_m);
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
    try {
      pressure.ideal.validate();
    } catch (const FieldRelationError& e) {
      throw e.within(kOwner, "pressure.ideal.");
    }
  }

  check_relations(relations(), *this, kOwner);
}

}  // namespace pistonopt
