// Slider-crank kinematics and kinetics of the piston's primary (axial) motion.
//
// Shigley & Uicker, Theory of Machines and Mechanisms. Crank angle alpha = omega t,
// alpha = 0 at top dead centre for zero offset; z points from the crankshaft
// towards the cylinder head. With crank radius r, rod length l and offset s:
//   sin(beta) = (s + r sin(alpha)) / l
//   z_pin     = r cos(alpha) + l cos(beta)
//   beta'     = r omega cos(alpha) / (l cos(beta))
//   beta''    = (l beta'^2 sin(beta) - r omega^2 sin(alpha)) / (l cos(beta))
//   z'        = -r omega sin(alpha) - l beta' sin(beta)
//   z''       = -r omega^2 cos(alpha) - l (beta'^2 cos(beta) + beta'' sin(beta))
#pragma once

#include <vector>

#include "model/field_relations.h"

namespace pistonopt {

struct SliderCrankOptions {
  double crank_radius_m = 11.40e-3;  // r [m]
  double rod_length_m = 47.00e-3;    // l [m]
  double offset_m = 2.7e-3;          // s, cylinder axis to crank centre [m]
  double speed_rad_s = 3000.0 * 2.0 * 3.14159265358979323846 / 60.0;  // omega [rad/s]
  double rod_mass_kg = 0.027;                                         // connecting-rod mass [kg]
  double rod_cm_from_big_end_m = 47.00e-3 / 3.0;  // l_A, rod centre of mass from big end [m]

  // Throws std::invalid_argument naming the offending field; a violated
  // relation between fields (slider_crank_relations) as FieldRelationError.
  void validate() const;
};

// The relations between the fields of SliderCrankOptions, paths relative to it
// ("rod_length_m"), in the order validate() checks them.
std::vector<FieldRelation> slider_crank_relations();

// State of the mechanism at one crank angle.
struct CrankState {
  double alpha_rad = 0.0;          // crank angle [rad]
  double beta_rad = 0.0;           // rod angle to the cylinder axis [rad]
  double beta_dot = 0.0;           // [rad/s]
  double beta_ddot = 0.0;          // [rad/s^2]
  double z_m = 0.0;                // wristpin position along the axis from crank centre [m]
  double velocity_m_s = 0.0;       // U = dz/dt, piston sliding velocity [m/s]
  double acceleration_m_s2 = 0.0;  // d2z/dt2 [m/s^2]
};

class SliderCrank {
 public:
  explicit SliderCrank(const SliderCrankOptions& options);

  CrankState evaluate(double alpha_rad) const;

  // Equivalent rod mass lumped at the wristpin: m_rod * l_A / l [kg].
  double rod_mass_at_pin_kg() const;

  // Lateral force of the rod on the piston at the wristpin [N]:
  //   C = (m_B z'' + F_gas) / cos(beta),  F_pin = -C sin(beta),
  // with m_B = piston_mass + rod mass at the pin. The axial friction force on the
  // piston is neglected in C (it is two orders below the gas force).
  double lateral_pin_force_N(const CrankState& state, double gas_force_N,
                             double piston_mass_kg) const;

  // Extreme wristpin positions (top and bottom dead centre) [m] and the crank
  // angles where they occur [rad, in [0, 2 pi)].
  double z_top_m() const;
  double z_bottom_m() const;
  double alpha_top_rad() const;
  double alpha_bottom_rad() const;

  const SliderCrankOptions& options() const { return options_; }

 private:
  SliderCrankOptions options_;
};

}  // namespace pistonopt
