// Cylinder pressure p_cyl(alpha), absolute, periodic in the crank angle.
//
// Two sources (docs/model.md section 2):
//  - a table of (crank angle, absolute pressure) points, periodic over 360 deg,
//    interpolated by a periodic monotone (Fritsch-Carlson) cubic or linearly;
//  - an ideal compressor cycle: re-expansion of the clearance volume from the
//    discharge pressure, suction at suction pressure (minus the suction-valve
//    pressure drop), polytropic compression, discharge at discharge pressure (plus
//    the discharge-valve over-pressure) until top dead centre. The cylinder volume
//    comes from the slider-crank kinematics: V = V_c + A (z_top - z(alpha)), with
//    the clearance volume V_c = clearance_volume_fraction * A * stroke.
#pragma once

#include <string>
#include <vector>

#include "model/field_relations.h"
#include "model/kinematics.h"

namespace pistonopt {

enum class PressureInterpolation { monotone_cubic, linear };

struct IdealCycleOptions {
  // The polytropic exponent's range: isothermal to monatomic isentropic.
  static constexpr double kMinPolytropicExponent = 1.0;
  static constexpr double kMaxPolytropicExponent = 5.0 / 3.0;

  double suction_Pa = 0.624e5;              // suction (shell) pressure, absolute [Pa]
  double discharge_Pa = 7.6e5;              // discharge pressure, absolute [Pa]
  double polytropic_exponent = 1.1;         // n [-]
  double clearance_volume_fraction = 0.03;  // V_c / swept volume [-]
  double suction_valve_drop_Pa = 0.0;       // pressure below suction while the valve is open [Pa]
  double discharge_valve_overpressure_Pa = 0.0;  // pressure above discharge while open [Pa]

  // Throws std::invalid_argument naming the offending field; a violated
  // relation between fields (ideal_cycle_relations) as FieldRelationError.
  void validate() const;
};

// The relations between the fields of IdealCycleOptions, paths relative to it
// ("discharge_Pa"), in the order validate() checks them.
std::vector<FieldRelation> ideal_cycle_relations();

// A measured (or computed) pressure trace: crank angles [deg] and absolute
// pressures [Pa], the input of CylinderPressure::from_table.
struct PressureSamples {
  std::vector<double> crank_deg;
  std::vector<double> absolute_Pa;
};

// A table spans at most one cycle; it may be closed by repeating its first
// point at the first angle + 360 deg (to 1e-9 deg and 1e-9 relative), a point
// that is then dropped. Whether `deg` lies a whole cycle (to that tolerance) or
// more from the first angle, and whether (deg, pressure_Pa) is that closing point.
bool reaches_full_cycle(double first_deg, double deg);
bool is_closing_point(double first_deg, double first_Pa, double deg, double pressure_Pa);

class CylinderPressure {
 public:
  // angles in degrees (strictly increasing, spanning less than 360 deg; the curve
  // is closed periodically), pressures absolute in Pa (> 0). Throws
  // std::invalid_argument on malformed input.
  static CylinderPressure from_table(
      const std::vector<double>& angle_deg, const std::vector<double>& pressure_Pa,
      PressureInterpolation interpolation = PressureInterpolation::monotone_cubic);

  static CylinderPressure ideal_cycle(const IdealCycleOptions& options,
                                      const SliderCrank& kinematics, double bore_area_m2);

  // Absolute cylinder pressure at crank angle alpha (any real value, periodic) [Pa].
  double absolute_Pa(double alpha_rad) const;

  double max_Pa() const;
  double min_Pa() const;

 private:
  std::vector<double> angle_rad_;  // knots in [a0, a0 + 2 pi)
  std::vector<double> value_Pa_;
  std::vector<double> slope_;  // dp/dalpha at the knots (cubic only)
  PressureInterpolation interpolation_ = PressureInterpolation::linear;
};

// Indicated power of the cycle [W]: the work the piston does on the gas in one
// revolution, W = -closed integral of p dV = A * closed integral of p dz (z the
// wristpin position, V = V_c + A (z_top - z)), times the revolutions per second.
// Trapezoidal in z over `intervals` equal crank intervals: exactly 0 for a
// constant pressure, second order in the interval otherwise.
double indicated_power_W(const CylinderPressure& pressure, const SliderCrank& crank,
                         double bore_area_m2, double speed_rad_s, int intervals = 1440);

}  // namespace pistonopt
