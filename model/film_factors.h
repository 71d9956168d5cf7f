// Film factors of the (average) Reynolds equation and of the shear stress.
//
// The average flow model of Patir & Cheng (1978, 1979) multiplies the Poiseuille
// terms by pressure flow factors phi_xi(H), phi_theta(H), replaces h by the
// expected gap h_T(H) in the wedge and squeeze terms and adds a shear flow term;
// H = h / sigma. For the standard Reynolds equation every factor is the smooth
// surface value: phi = 1, h_T = h, phi_s = 0, phi_f = 1, phi_fp = 1.
//
// This is the seam for the average model: the Reynolds solver and the shear
// integration ask this class, never a hard-coded 1.
#pragma once

#include "model/piston_options.h"

namespace pistonopt {

struct FactorValue {
  double value = 1.0;       // factor at the given gap
  double derivative = 0.0;  // d(factor)/dh [1/m]
};

class FilmFactorModel {
 public:
  FilmFactorModel(ReynoldsModel model, const SurfaceOptions& surface)
      : model_(model), sigma_m_(surface.roughness_m) {}

  ReynoldsModel model() const { return model_; }
  double sigma_m() const { return sigma_m_; }

  // Pressure flow factors phi_xi, phi_theta at gap h [m].
  FactorValue pressure_flow_xi(double /*h_m*/) const { return {}; }
  FactorValue pressure_flow_theta(double /*h_m*/) const { return {}; }
  // Expected gap h_T [m] and dh_T/dh [-].
  FactorValue mean_gap(double h_m) const { return {h_m, 1.0}; }
  // Sliding shear-stress factor phi_f (tau = mu U / h * phi_f).
  FactorValue shear_sliding(double /*h_m*/) const { return {}; }

 private:
  ReynoldsModel model_;
  double sigma_m_;
};

}  // namespace pistonopt
