#include "model/cylinder_pressure.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "model/field_relations.h"
#include "model/number_format.h"

namespace pistonopt {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kDegToRad = std::numbers::pi / 180.0;

// A table may be closed by repeating its first point at a0 + 360 deg: the angle must match
// to kEndpointAngleTolDeg and the pressure to kEndpointRelTol (relative).
constexpr double kEndpointAngleTolDeg = 1e-9;
constexpr double kEndpointRelTol = 1e-9;

// Knot spacing of the ideal-cycle table [deg]; the valve events are added as knots.
constexpr double kIdealCycleStepDeg = 0.1;

[[noreturn]] void throw_ideal_field(const char* field, double value, const std::string& allowed) {
  throw std::invalid_argument("IdealCycleOptions." + std::string(field) + " = " + shortest(value) +
                              " is invalid: must be " + allowed);
}

using IdealRelation = RelationOf<IdealCycleOptions>;
#define F(member) PISTONOPT_FIELD(IdealCycleOptions, member)

// The relations between the fields, in the order validate() checks them.
const std::vector<IdealRelation>& ideal_relations() {
  static const std::vector<IdealRelation> table = [] {
    std::vector<IdealRelation> t;
    t.push_back(IdealRelation(F(discharge_Pa)).above(F(suction_Pa)));
    t.push_back(IdealRelation(F(suction_valve_drop_Pa)).at_least(0.0).below(F(suction_Pa)));
    return t;
  }();
  return table;
}

#undef F

// Periodic wrap of alpha into [a0, a0 + 2 pi).
double wrap_from(double alpha_rad, double a0_rad) {
  double u = std::fmod(alpha_rad - a0_rad, kTwoPi);
  if (u < 0.0) u += kTwoPi;
  if (u >= kTwoPi) u = 0.0;
  return a0_rad + u;
}

// Slopes of the periodic monotone piecewise cubic: zero at local extrema, otherwise the
// weighted harmonic mean of the adjacent secants (Fritsch & Butland 1984, as in Moler's
// pchip), which satisfies the monotonicity conditions of Fritsch & Carlson (1980) "Monotone
// piecewise cubic interpolation", SIAM J. Numer. Anal. 17:238-246.
std::vector<double> periodic_monotone_slopes(const std::vector<double>& x,
                                             const std::vector<double>& y) {
  const std::size_t n = x.size();
  std::vector<double> h(n), d(n), m(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t next = (k + 1) % n;
    h[k] = (k + 1 < n ? x[k + 1] : x[0] + kTwoPi) - x[k];
    d[k] = (y[next] - y[k]) / h[k];
  }
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t prev = (k + n - 1) % n;
    if (d[prev] * d[k] <= 0.0) {
      m[k] = 0.0;
    } else {
      const double w1 = 2.0 * h[k] + h[prev];
      const double w2 = h[k] + 2.0 * h[prev];
      m[k] = (w1 + w2) / (w1 / d[prev] + w2 / d[k]);
    }
  }
  return m;
}

}  // namespace

bool reaches_full_cycle(double first_deg, double deg) {
  return deg - first_deg >= 360.0 - kEndpointAngleTolDeg;
}

bool is_closing_point(double first_deg, double first_Pa, double deg, double pressure_Pa) {
  return std::abs(deg - (first_deg + 360.0)) <= kEndpointAngleTolDeg &&
         std::abs(pressure_Pa - first_Pa) <= kEndpointRelTol * std::abs(first_Pa);
}

std::vector<FieldRelation> ideal_cycle_relations() {
  std::vector<FieldRelation> statements;
  for (const auto& relation : ideal_relations()) statements.push_back(relation.statement());
  return statements;
}

void IdealCycleOptions::validate() const {
  if (!std::isfinite(suction_Pa) || !(suction_Pa > 0.0)) {
    throw_ideal_field("suction_Pa", suction_Pa, "finite and > 0");
  }
  if (!std::isfinite(discharge_Pa)) throw_ideal_field("discharge_Pa", discharge_Pa, "finite");
  // Between isothermal (n = 1) and the isentropic exponent of a monatomic gas (5/3).
  if (!std::isfinite(polytropic_exponent) || !(polytropic_exponent >= kMinPolytropicExponent) ||
      !(polytropic_exponent <= kMaxPolytropicExponent)) {
    throw_ideal_field("polytropic_exponent", polytropic_exponent, "in [1, 5/3]");
  }
  if (!std::isfinite(clearance_volume_fraction) || !(clearance_volume_fraction > 0.0) ||
      !(clearance_volume_fraction < 1.0)) {
    throw_ideal_field("clearance_volume_fraction", clearance_volume_fraction, "in (0, 1)");
  }
  if (!std::isfinite(discharge_valve_overpressure_Pa) ||
      !(discharge_valve_overpressure_Pa >= 0.0)) {
    throw_ideal_field("discharge_valve_overpressure_Pa", discharge_valve_overpressure_Pa,
                      "finite and >= 0");
  }
  check_relations(ideal_relations(), *this, "IdealCycleOptions");
}

CylinderPressure CylinderPressure::from_table(const std::vector<double>& angle_deg,
                                              const std::vector<double>& pressure_Pa,
                                              PressureInterpolation interpolation) {
  if (angle_deg.size() != pressure_Pa.size()) {
    throw std::invalid_argument("cylinder pressure table: " + std::to_string(angle_deg.size()) +
                                " angles but " + std::to_string(pressure_Pa.size()) + " pressures");
  }
  std::size_t n = angle_deg.size();
  for (std::size_t i = 0; i < n; ++i) {
    const std::string where = "cylinder pressure table point " + std::to_string(i) + ": ";
    if (!std::isfinite(angle_deg[i])) {
      throw std::invalid_argument(where + "angle " + shortest(angle_deg[i]) + " deg is not finite");
    }
    if (!std::isfinite(pressure_Pa[i]) || !(pressure_Pa[i] > 0.0)) {
      throw std::invalid_argument(where + "pressure " + shortest(pressure_Pa[i]) +
                                  " Pa must be finite and > 0 (absolute)");
    }
    if (i > 0 && !(angle_deg[i] > angle_deg[i - 1])) {
      throw std::invalid_argument(where + "angle " + shortest(angle_deg[i]) +
                                  " deg does not increase (previous " + shortest(angle_deg[i - 1]) +
                                  " deg)");
    }
  }
  if (n >= 2 && reaches_full_cycle(angle_deg[0], angle_deg[n - 1])) {
    if (is_closing_point(angle_deg[0], pressure_Pa[0], angle_deg[n - 1], pressure_Pa[n - 1])) {
      --n;  // periodic duplicate of the first point
    } else {
      throw std::invalid_argument(
          "cylinder pressure table spans " + shortest(angle_deg[n - 1] - angle_deg[0]) +
          " deg >= 360 deg; only a closing point at first angle + 360 deg with the first "
          "pressure is allowed");
    }
  }
  if (n < 3) {
    throw std::invalid_argument("cylinder pressure table has " + std::to_string(n) +
                                " distinct points; at least 3 are needed");
  }

  CylinderPressure table;
  table.interpolation_ = interpolation;
  table.angle_rad_.resize(n);
  table.value_Pa_.assign(pressure_Pa.begin(), pressure_Pa.begin() + static_cast<std::ptrdiff_t>(n));
  for (std::size_t i = 0; i < n; ++i) table.angle_rad_[i] = angle_deg[i] * kDegToRad;
  if (interpolation == PressureInterpolation::monotone_cubic) {
    table.slope_ = periodic_monotone_slopes(table.angle_rad_, table.value_Pa_);
  }
  return table;
}

CylinderPressure CylinderPressure::ideal_cycle(const IdealCycleOptions& options,
                                               const SliderCrank& kinematics, double bore_area_m2) {
  options.validate();
  if (!std::isfinite(bore_area_m2) || !(bore_area_m2 > 0.0)) {
    throw std::invalid_argument("ideal cycle: bore_area_m2 = " + shortest(bore_area_m2) +
                                " is invalid: must be finite and > 0");
  }
  const double n_poly = options.polytropic_exponent;
  const double p_high = options.discharge_Pa + options.discharge_valve_overpressure_Pa;
  const double p_low = options.suction_Pa - options.suction_valve_drop_Pa;

  const double z_top = kinematics.z_top_m();
  const double stroke = z_top - kinematics.z_bottom_m();
  const double v_clear = options.clearance_volume_fraction * bore_area_m2 * stroke;
  const double v_bdc = v_clear + bore_area_m2 * stroke;
  const auto volume = [&](double alpha) {
    const double v = v_clear + bore_area_m2 * (z_top - kinematics.evaluate(alpha).z_m);
    return std::clamp(v, v_clear, v_bdc);  // rounding near the dead centres
  };

  // Volumes at which the suction valve opens (end of re-expansion) and the discharge valve
  // opens (end of compression).
  const double v_suction_open = v_clear * std::pow(p_high / p_low, 1.0 / n_poly);
  const double v_discharge_open = v_bdc * std::pow(p_low / p_high, 1.0 / n_poly);
  if (!(v_suction_open < v_bdc)) {
    throw std::invalid_argument(
        "ideal cycle: the clearance volume re-expands past bottom dead centre (no suction); "
        "reduce IdealCycleOptions.clearance_volume_fraction = " +
        shortest(options.clearance_volume_fraction) +
        " or the pressure ratio discharge_Pa / suction_Pa");
  }

  const double a_top = kinematics.alpha_top_rad();
  double a_bdc = kinematics.alpha_bottom_rad();
  if (a_bdc <= a_top) a_bdc += kTwoPi;
  const double a_end = a_top + kTwoPi;

  // The volume is monotone between the dead centres; find V(alpha) = target by bisection.
  const auto solve_volume = [&](double lo, double hi, double target) {
    const bool increasing = volume(hi) > volume(lo);
    for (int it = 0; it < 200 && hi - lo > 1e-15 * a_end; ++it) {
      const double mid = 0.5 * (lo + hi);
      if ((volume(mid) < target) == increasing) {
        lo = mid;
      } else {
        hi = mid;
      }
    }
    return 0.5 * (lo + hi);
  };
  const double a_suction_open = solve_volume(a_top, a_bdc, v_suction_open);
  const double a_discharge_open = solve_volume(a_bdc, a_end, v_discharge_open);

  const auto pressure = [&](double alpha) {
    const double v = volume(alpha);
    if (alpha <= a_bdc) {  // expansion stroke
      return v < v_suction_open ? p_high * std::pow(v_clear / v, n_poly) : p_low;
    }
    return v > v_discharge_open ? p_low * std::pow(v_bdc / v, n_poly) : p_high;
  };

  std::vector<double> knots;
  const auto add_segment = [&](double from, double to) {
    const auto steps =
        static_cast<std::size_t>(std::ceil((to - from) / (kIdealCycleStepDeg * kDegToRad)));
    for (std::size_t i = 0; i < steps; ++i) {
      knots.push_back(from + (to - from) * static_cast<double>(i) / static_cast<double>(steps));
    }
  };
  add_segment(a_top, a_bdc);
  add_segment(a_bdc, a_end);
  knots.push_back(a_suction_open);
  knots.push_back(a_discharge_open);
  std::sort(knots.begin(), knots.end());
  knots.erase(std::unique(knots.begin(), knots.end(),
                          [](double a, double b) { return std::abs(b - a) < 1e-9; }),
              knots.end());

  CylinderPressure cycle;
  cycle.interpolation_ = PressureInterpolation::linear;  // the cycle has kinks
  cycle.angle_rad_ = std::move(knots);
  cycle.value_Pa_.reserve(cycle.angle_rad_.size());
  for (const double alpha : cycle.angle_rad_) cycle.value_Pa_.push_back(pressure(alpha));
  return cycle;
}

double CylinderPressure::absolute_Pa(double alpha_rad) const {
  const std::size_t n = angle_rad_.size();
  if (n == 0) throw std::logic_error("CylinderPressure::absolute_Pa on an empty table");
  const double t = wrap_from(alpha_rad, angle_rad_.front());
  const auto upper = std::upper_bound(angle_rad_.begin(), angle_rad_.end(), t);
  const std::size_t k = static_cast<std::size_t>(upper - angle_rad_.begin()) - 1;
  const std::size_t next = k + 1 < n ? k + 1 : 0;
  const double x0 = angle_rad_[k];
  const double h = (k + 1 < n ? angle_rad_[k + 1] : angle_rad_.front() + kTwoPi) - x0;
  const double y0 = value_Pa_[k];
  const double y1 = value_Pa_[next];
  const double u = std::clamp((t - x0) / h, 0.0, 1.0);
  if (interpolation_ == PressureInterpolation::linear) return y0 + u * (y1 - y0);

  // Cubic Hermite basis on [x0, x0 + h].
  const double u2 = u * u;
  const double u3 = u2 * u;
  const double h00 = 2.0 * u3 - 3.0 * u2 + 1.0;
  const double h10 = u3 - 2.0 * u2 + u;
  const double h01 = -2.0 * u3 + 3.0 * u2;
  const double h11 = u3 - u2;
  return h00 * y0 + h10 * h * slope_[k] + h01 * y1 + h11 * h * slope_[next];
}

double CylinderPressure::max_Pa() const {
  // Both interpolants stay within the values of the knots they join.
  if (value_Pa_.empty()) throw std::logic_error("CylinderPressure::max_Pa on an empty table");
  return *std::max_element(value_Pa_.begin(), value_Pa_.end());
}

double CylinderPressure::min_Pa() const {
  if (value_Pa_.empty()) throw std::logic_error("CylinderPressure::min_Pa on an empty table");
  return *std::min_element(value_Pa_.begin(), value_Pa_.end());
}

double indicated_power_W(const CylinderPressure& pressure, const SliderCrank& crank,
                         double bore_area_m2, double speed_rad_s, int intervals) {
  if (intervals < 3) throw std::invalid_argument("indicated_power_W: intervals must be >= 3");
  const double da = 2.0 * std::numbers::pi / intervals;
  double work = 0.0;  // A * closed integral of p dz [J]
  double p0 = pressure.absolute_Pa(0.0), z0 = crank.evaluate(0.0).z_m;
  const double p_first = p0, z_first = z0;
  for (int k = 1; k <= intervals; ++k) {
    // The last interval closes on the first point itself (the same p and z).
    const double a = k * da;
    const double p1 = k < intervals ? pressure.absolute_Pa(a) : p_first;
    const double z1 = k < intervals ? crank.evaluate(a).z_m : z_first;
    work += 0.5 * (p0 + p1) * (z1 - z0);
    p0 = p1;
    z0 = z1;
  }
  return bore_area_m2 * work * speed_rad_s / (2.0 * std::numbers::pi);
}

}  // namespace pistonopt
