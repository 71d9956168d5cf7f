#include "model/kinematics.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "model/field_relations.h"
#include "model/number_format.h"

namespace pistonopt {
namespace {

[[noreturn]] void throw_field(const char* field, double value, const std::string& allowed) {
  throw std::invalid_argument("SliderCrankOptions." + std::string(field) + " = " + shortest(value) +
                              " is invalid: must be " + allowed);
}

double wrap_to_two_pi(double angle_rad) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  double wrapped = std::fmod(angle_rad, two_pi);
  if (wrapped < 0.0) wrapped += two_pi;
  if (wrapped >= two_pi) wrapped = 0.0;
  return wrapped;
}

using CrankRelation = RelationOf<SliderCrankOptions>;
#define F(member) PISTONOPT_FIELD(SliderCrankOptions, member)

// The relations between the fields, in the order validate() checks them.
const std::vector<CrankRelation>& relations() {
  static const std::vector<CrankRelation> table = [] {
    using Sum = SumOf<SliderCrankOptions>;
    std::vector<CrankRelation> t;
    // l > r + |s| keeps |sin(beta)| = |s + r sin(alpha)| / l < 1 at every crank angle.
    t.push_back(CrankRelation(F(rod_length_m))
                    .above(Sum(F(crank_radius_m)) + Sum::magnitude(F(offset_m)))
                    .because("(the crank must turn through 360 deg)"));
    t.push_back(CrankRelation(F(rod_cm_from_big_end_m)).at_least(0.0).at_most(F(rod_length_m)));
    return t;
  }();
  return table;
}

#undef F

}  // namespace

std::vector<FieldRelation> slider_crank_relations() {
  std::vector<FieldRelation> statements;
  for (const auto& relation : relations()) statements.push_back(relation.statement());
  return statements;
}

void SliderCrankOptions::validate() const {
  if (!std::isfinite(crank_radius_m) || !(crank_radius_m > 0.0)) {
    throw_field("crank_radius_m", crank_radius_m, "finite and > 0");
  }
  if (!std::isfinite(offset_m)) throw_field("offset_m", offset_m, "finite");
  if (!std::isfinite(rod_length_m)) throw_field("rod_length_m", rod_length_m, "finite");
  if (!std::isfinite(speed_rad_s) || !(speed_rad_s > 0.0)) {
    throw_field("speed_rad_s", speed_rad_s, "finite and > 0");
  }
  if (!std::isfinite(rod_mass_kg) || !(rod_mass_kg >= 0.0)) {
    throw_field("rod_mass_kg", rod_mass_kg, "finite and >= 0");
  }
  check_relations(relations(), *this, "SliderCrankOptions");
}

SliderCrank::SliderCrank(const SliderCrankOptions& options) : options_(options) {
  options_.validate();
}

CrankState SliderCrank::evaluate(double alpha_rad) const {
  const double r = options_.crank_radius_m;
  const double l = options_.rod_length_m;
  const double s = options_.offset_m;
  const double w = options_.speed_rad_s;
  const double sin_a = std::sin(alpha_rad);
  const double cos_a = std::cos(alpha_rad);

  CrankState state;
  state.alpha_rad = alpha_rad;
  const double sin_b = (s + r * sin_a) / l;
  const double cos_b = std::sqrt((1.0 - sin_b) * (1.0 + sin_b));  // > 0 by validate()
  state.beta_rad = std::asin(sin_b);
  state.beta_dot = r * w * cos_a / (l * cos_b);
  const double bd = state.beta_dot;
  state.beta_ddot = (l * bd * bd * sin_b - r * w * w * sin_a) / (l * cos_b);
  state.z_m = r * cos_a + l * cos_b;
  state.velocity_m_s = -r * w * sin_a - l * bd * sin_b;
  state.acceleration_m_s2 = -r * w * w * cos_a - l * (bd * bd * cos_b + state.beta_ddot * sin_b);
  return state;
}

double SliderCrank::rod_mass_at_pin_kg() const {
  return options_.rod_mass_kg * options_.rod_cm_from_big_end_m / options_.rod_length_m;
}

double SliderCrank::lateral_pin_force_N(const CrankState& state, double gas_force_N,
                                        double piston_mass_kg) const {
  // Axial balance of piston + lumped rod mass: m_B z'' = -F_gas + C cos(beta); the rod
  // pushes the piston along the rod axis, whose lateral component is -C sin(beta).
  const double m_b = piston_mass_kg + rod_mass_at_pin_kg();
  const double compression_N =
      (m_b * state.acceleration_m_s2 + gas_force_N) / std::cos(state.beta_rad);
  return -compression_N * std::sin(state.beta_rad);
}

// Dead centres: crank and rod are collinear. With the crank centre at the origin, the
// crankpin at (r sin(alpha), r cos(alpha)) and the wristpin on the line x = -s (from
// sin(beta) = (s + r sin(alpha)) / l), the wristpin is at distance l + r (TDC) or
// l - r (BDC) from the crank centre, the crankpin pointing towards it (TDC) or away
// from it (BDC):
//   TDC: z = sqrt((l + r)^2 - s^2), sin(alpha) = -s / (l + r), cos(alpha) > 0;
//   BDC: z = sqrt((l - r)^2 - s^2), sin(alpha) =  s / (l - r), cos(alpha) < 0.
double SliderCrank::z_top_m() const {
  const double a = options_.rod_length_m + options_.crank_radius_m;
  const double s = options_.offset_m;
  return std::sqrt((a - s) * (a + s));
}

double SliderCrank::z_bottom_m() const {
  const double a = options_.rod_length_m - options_.crank_radius_m;
  const double s = options_.offset_m;
  return std::sqrt((a - s) * (a + s));
}

double SliderCrank::alpha_top_rad() const {
  const double a = options_.rod_length_m + options_.crank_radius_m;
  return wrap_to_two_pi(-std::asin(options_.offset_m / a));
}

double SliderCrank::alpha_bottom_rad() const {
  const double a = options_.rod_length_m - options_.crank_radius_m;
  return wrap_to_two_pi(std::numbers::pi - std::asin(options_.offset_m / a));
}

}  // namespace pistonopt
