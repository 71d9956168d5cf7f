// Film factors of the average Reynolds equation and of the shear stress
// (Patir & Cheng 1978, 1979), evaluated at the gap h through H = h / sigma.
//
//   average Reynolds:  d/dxi(phi_xi h^3 dp/dxi) + (1/R^2) d/dtheta(phi_theta h^3 dp/dtheta)
//                        = -6 mu U d(h_T)/dxi + 6 mu U sigma d(phi_s)/dxi + 12 mu d(h_T)/dt
//   shear on the piston: tau = -(mu U / h)(phi_f + phi_fs) - phi_fp (h/2) dp/dxi
//
// - pressure flow factors: phi_xi = 1 - C exp(-r H) (gamma <= 1) or 1 + C H^-r
//   (gamma > 1); phi_theta(H, gamma) = phi_xi(H, 1/gamma);
// - expected gap of a Gaussian surface: h_T = sigma [H Phi(H) + phi(H)];
// - shear flow factor: phi_s = (V_r,piston - V_r,bore) Phi_s(H), V_r,i = sigma_i^2 / sigma^2,
//   Phi_s = A1 H^a1 exp(-a2 H + a3 H^2) (H <= 5), A2 exp(-0.25 H) (H > 5);
// - shear stress factors: phi_f of a Gaussian surface (closed form in z = H/3),
//   phi_fs = (V_r,piston - V_r,bore) Phi_fs(H), Phi_fs = A3 H^a4 exp(-a5 H + a6 H^2)
//   (H < 7, 0 beyond), phi_fp = 1 - D exp(-s H).
// Conventions (ours, documented in the README):
// - the piston is "surface 1" of Patir & Cheng: the sign of phi_s and phi_fs is
//   that of (V_r,piston - V_r,bore); swapping the roughnesses flips it;
// - outside a fit's range of validity H is clamped to the range's lower edge
//   (phi_xi, phi_theta, phi_fp as tabulated; Phi_s and Phi_fs below H = 0.5);
// - a pattern ratio gamma between tabulated values: the factor is evaluated with
//   the coefficients of the two neighbouring tabulated gammas and interpolated
//   linearly in ln(gamma) (the fit's form changes at gamma = 1, so coefficients
//   themselves are not interpolated);
// - the standard Reynolds model has every factor at its smooth-surface value:
//   phi = 1, h_T = h, phi_s = phi_fs = 0, phi_f = phi_fp = 1.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <memory>
#include <numbers>
#include <vector>

#include "model/piston_options.h"

namespace pistonopt {

struct FactorValue {
  double value = 1.0;       // factor at the given gap
  double derivative = 0.0;  // d(factor)/dh [1/m] (for h_T: dh_T/dh [-])
};

// The Patir-Cheng fits as functions of H and gamma, with dF/dH (tests and
// FilmFactorModel). gamma must lie in [1/9, 9].
namespace patir_cheng {
struct Value {
  double value = 0.0;
  double d_dH = 0.0;
};
Value pressure_flow(double H, double gamma);            // phi_x along the pattern ratio gamma
Value shear_flow(double H, double gamma);               // Phi_s
Value shear_stress_sliding(double H);                   // phi_f (Gaussian)
Value shear_stress_shear_flow(double H, double gamma);  // Phi_fs
Value shear_stress_pressure(double H, double gamma);    // phi_fp
// The tabulated gammas around gamma and the weight t of the upper one in
// ln(gamma) (throws std::invalid_argument outside [1/9, 9]); the fits above
// with it, for a gamma fixed by the surface (no logarithms per call).
struct GammaBracket {
  std::size_t k = 3;  // gamma = 1
  double t = 0.0;
};
GammaBracket bracket(double gamma);
Value pressure_flow(double H, const GammaBracket& g);
Value shear_flow(double H, const GammaBracket& g);
Value shear_stress_shear_flow(double H, const GammaBracket& g);
Value shear_stress_pressure(double H, const GammaBracket& g);

// A fit tabulated on 0 <= H < kTableMaxH in steps of 1/64: per interval the
// cubic Hermite of the fit's values and slopes at its ends (one-sided, so the
// branch points and clamps of the fits, all multiples of the step, stay
// exact). Interpolation error <= step^4 / 384 max|f''''| (slopes: step^3 /
// (72 sqrt 3) max|f''''|): ~1e-11 for the exponential fits and the expected
// gap, up to 4e-7 (slope 7e-5) for the power-law flow factor of gamma = 9 at
// its clamp H = 0.5, 1e-9 from H = 1.5 on (tested). The slopes and the second
// derivative returned are those of the interpolant, so a Jacobian built from
// them is exact for the tabulated function.
constexpr double kTableMaxH = 32.0;
struct TableValue {
  double value = 0.0, d_dH = 0.0, d2_dH2 = 0.0;
};
class FactorTable {
 public:
  explicit FactorTable(const std::function<Value(double)>& f);
  // 0 <= H < kTableMaxH.
  TableValue at(double H) const;

 private:
  static constexpr double kStep = 1.0 / 64.0, kInverseStep = 64.0;
  static constexpr int kIntervals = 2048;  // kTableMaxH / kStep
  struct Cubic {
    double a0 = 0.0, a1 = 0.0, a2 = 0.0, a3 = 0.0;  // in u = (H - H_i) / step
  };
  std::vector<Cubic> cubic_;
};
Value expected_gap(double H);  // h_T / sigma = H Phi(H) + phi(H); d/dH = Phi(H)
}  // namespace patir_cheng

// The tables of one pattern ratio gamma (the fits along and across it, the
// expected gap, Phi_s, phi_f, Phi_fs, phi_fp), shared by the models of that
// ratio.
struct FactorTables {
  patir_cheng::FactorTable flow_along, flow_across, gap, shear_flow, sliding, sliding_shear_flow,
      pressure_shear;
};

// How many pattern ratios have tables built now (tests).
std::size_t cached_factor_tables();

// The factors of a surface at the gap h [m]: average model from the tables of
// FactorTables for H = h / sigma below patir_cheng::kTableMaxH, from the fits
// above; standard model the smooth-surface values.
class FilmFactorModel {
 public:
  FilmFactorModel(ReynoldsModel model, const SurfaceOptions& surface);

  ReynoldsModel model() const { return model_; }
  double sigma_m() const { return sigma_; }
  // V_r,piston - V_r,bore [-] (0 for equal roughness).
  double roughness_asymmetry() const { return asymmetry_; }

  // Pressure flow factors phi_xi, phi_theta at gap h [m].
  FactorValue pressure_flow_xi(double h_m) const;
  FactorValue pressure_flow_theta(double h_m) const;
  // Expected gap h_T [m] and dh_T/dh [-]; second derivative d2h_T/dh2 [1/m].
  FactorValue mean_gap(double h_m) const;
  double mean_gap_curvature(double h_m) const;
  // sigma phi_s [m] and its derivative [-].
  FactorValue shear_flow(double h_m) const;
  // Couette shear factor on the piston phi_f + phi_fs (tau = -mu U / h * it).
  FactorValue shear_sliding(double h_m) const;
  // Poiseuille shear factor phi_fp.
  FactorValue shear_pressure(double h_m) const;

 private:
  // A factor from its table for H = h / sigma inside it, from its fit (a
  // callable of H returning patir_cheng::Value) outside: the value times
  // value_scale, the slope d/dH times slope_scale over slope_divisor.
  template <class Fit>
  FactorValue table_or_fit(const patir_cheng::FactorTable& table, double H, const Fit& fit,
                           double value_scale, double slope_scale, double slope_divisor) const {
    if (in_table(H)) {
      const patir_cheng::TableValue t = table.at(H);
      return {value_scale * t.value, slope_scale * t.d_dH / slope_divisor};
    }
    const patir_cheng::Value v = fit(H);
    return {value_scale * v.value, slope_scale * v.d_dH / slope_divisor};
  }
  static bool in_table(double H) { return H >= 0.0 && H < patir_cheng::kTableMaxH; }

  ReynoldsModel model_;
  double sigma_ = 0.0, gamma_ = 1.0, asymmetry_ = 0.0;
  patir_cheng::GammaBracket along_, across_;  // gamma_ and 1 / gamma_
  std::shared_ptr<const FactorTables> tables_;
  bool average_ = false;
};

// Inline: the Reynolds assembly calls these at every face and node.
inline patir_cheng::TableValue patir_cheng::FactorTable::at(double H) const {
  const double s = H * kInverseStep;
  const auto i = std::min(static_cast<std::size_t>(s), static_cast<std::size_t>(kIntervals - 1));
  const double u = s - static_cast<double>(i);
  const Cubic& c = cubic_[i];
  return {c.a0 + u * (c.a1 + u * (c.a2 + u * c.a3)),
          (c.a1 + u * (2.0 * c.a2 + 3.0 * u * c.a3)) * kInverseStep,
          (2.0 * c.a2 + 6.0 * u * c.a3) * kInverseStep * kInverseStep};
}

inline FactorValue FilmFactorModel::pressure_flow_xi(double h_m) const {
  if (!average_) return {};
  return table_or_fit(
      tables_->flow_along, h_m / sigma_,
      [this](double H) { return patir_cheng::pressure_flow(H, along_); }, 1.0, 1.0, sigma_);
}

inline FactorValue FilmFactorModel::pressure_flow_theta(double h_m) const {
  if (!average_) return {};
  return table_or_fit(
      tables_->flow_across, h_m / sigma_,
      [this](double H) { return patir_cheng::pressure_flow(H, across_); }, 1.0, 1.0, sigma_);
}

inline FactorValue FilmFactorModel::mean_gap(double h_m) const {
  if (!average_) return {h_m, 1.0};
  return table_or_fit(tables_->gap, h_m / sigma_, patir_cheng::expected_gap, sigma_, 1.0, 1.0);
}

// The table's own second derivative, so that it is the derivative of the
// mean_gap slope the squeeze term uses; beyond the table the Gaussian density.
inline double FilmFactorModel::mean_gap_curvature(double h_m) const {
  if (!average_) return 0.0;
  const double H = h_m / sigma_;
  if (in_table(H)) return tables_->gap.at(H).d2_dH2 / sigma_;
  return std::exp(-0.5 * H * H) / std::sqrt(2.0 * std::numbers::pi) / sigma_;
}

inline FactorValue FilmFactorModel::shear_flow(double h_m) const {
  if (!average_ || asymmetry_ == 0.0) return {0.0, 0.0};
  return table_or_fit(
      tables_->shear_flow, h_m / sigma_,
      [this](double H) { return patir_cheng::shear_flow(H, along_); }, sigma_ * asymmetry_,
      asymmetry_, 1.0);
}

inline FactorValue FilmFactorModel::shear_sliding(double h_m) const {
  if (!average_) return {};
  const double H = h_m / sigma_;
  FactorValue out =
      table_or_fit(tables_->sliding, H, patir_cheng::shear_stress_sliding, 1.0, 1.0, sigma_);
  if (asymmetry_ != 0.0) {
    const FactorValue fs = table_or_fit(
        tables_->sliding_shear_flow, H,
        [this](double x) { return patir_cheng::shear_stress_shear_flow(x, along_); }, asymmetry_,
        asymmetry_, sigma_);
    out.value += fs.value;
    out.derivative += fs.derivative;
  }
  return out;
}

inline FactorValue FilmFactorModel::shear_pressure(double h_m) const {
  if (!average_) return {};
  return table_or_fit(
      tables_->pressure_shear, h_m / sigma_,
      [this](double H) { return patir_cheng::shear_stress_pressure(H, along_); }, 1.0, 1.0, sigma_);
}

}  // namespace pistonopt
