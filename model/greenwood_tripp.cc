#include "model/greenwood_tripp.h"

#include <algorithm>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/number_format.h"

namespace pistonopt {
namespace {

// For x -> -infinity, with a = -x: F_n(x) = E[(a + s)^n] over s ~ N(0, 1) up to a term of
// order exp(-a^2 / 2), and the binomial expansion gives the asymptotic series
//   F_n(x) ~ sum_k C(n, 2k) (2k - 1)!! a^(n - 2k).
// For a >= 12 its terms fall by more than 70x at first and below 1e-17 of the sum within a
// dozen terms, long before the series turns divergent (at k ~ a^2 / 2).
double negative_asymptotic(double n, double x) {
  const double a = -x;
  const double inv_a2 = 1.0 / (a * a);
  double term = std::pow(a, n);
  double sum = term;
  for (int k = 0; k < 60; ++k) {
    const double twok = 2.0 * k;
    const double next = term * (n - twok) * (n - twok - 1.0) / (twok + 2.0) * inv_a2;
    if (std::abs(next) > std::abs(term)) break;  // asymptotic series turning divergent
    term = next;
    sum += term;
    if (std::abs(term) < 1e-17 * std::abs(sum)) break;
  }
  return sum;
}

// Table of F_{5/2} and of the cubic Hermite interpolant of g = ln F_{5/2} with the exact
// slope g' = -(5/2) F_{3/2} / F_{5/2} on a uniform grid. Interpolating the logarithm gives
// a uniform relative accuracy while F_{5/2} falls by 35 decades over the grid: the cubic
// Hermite error is h^4 / 384 max|g| with g = O(1e-2), i.e. ~1e-12 relative for
// h = 0.01.
using gt_detail::kTableMin;
using gt_detail::kTableSize;
using gt_detail::kTableStep;

double table_node(std::size_t i) { return kTableMin + static_cast<double>(i) * kTableStep; }

}  // namespace

namespace gt_detail {

std::vector<Interval> build_f52_table() {
  std::vector<double> value(kTableSize), log_value(kTableSize), log_slope(kTableSize);
  for (std::size_t i = 0; i < kTableSize; ++i) {
    const double x = table_node(i);
    const double f52 = greenwood_tripp_integral(2.5, x);
    const double f32 = greenwood_tripp_integral(1.5, x);
    value[i] = f52;
    log_value[i] = std::log(f52);
    log_slope[i] = -2.5 * f32 / f52;
  }
  // Hermite on [x_i, x_i+1] in u = (x - x_i) / h, less its value at u = 0:
  //   g - g_i = u m0 + u^2 (3 dg - 2 m0 - m1) + u^3 (m0 + m1 - 2 dg),
  // dg = g_i+1 - g_i, m = h g' at the two ends.
  std::vector<Interval> table(kTableSize - 1);
  for (std::size_t i = 0; i + 1 < kTableSize; ++i) {
    const double dg = log_value[i + 1] - log_value[i];
    const double m0 = log_slope[i] * kTableStep, m1 = log_slope[i + 1] * kTableStep;
    table[i] = {value[i], m0, 3.0 * dg - 2.0 * m0 - m1, m0 + m1 - 2.0 * dg};
  }
  return table;
}

}  // namespace gt_detail

namespace {

[[noreturn]] void throw_asperity_field(const char* field, double value) {
  throw std::invalid_argument("AsperityOptions." + std::string(field) + " = " + shortest(value) +
                              " is invalid: must be finite and > 0");
}

}  // namespace

double greenwood_tripp_integral(double n, double x) {
  if (!std::isfinite(n) || !(n >= 0.0)) {
    throw std::invalid_argument("greenwood_tripp_integral: order n = " + std::to_string(n) +
                                " must be finite and >= 0");
  }
  if (std::isnan(x)) throw std::invalid_argument("greenwood_tripp_integral: x is NaN");
  if (x == std::numeric_limits<double>::infinity()) return 0.0;
  if (x == -std::numeric_limits<double>::infinity()) {
    return n == 0.0 ? 1.0 : std::numeric_limits<double>::infinity();
  }
  // With s = x + t and t = u^2:
  //   F_n(x) = (2 / sqrt(2 pi)) int_0^inf u^(2n+1) exp(-(u^2 + x)^2 / 2) du,
  // smooth at u = 0 (no t^n endpoint singularity). The exponent grows by at least L = 80
  // from its minimum over t >= 0 once t >= -x + sqrt(max(x, 0)^2 + 2L); the neglected tail
  // is below exp(-80) ~ 2e-35 relative. The finite cut-off is integrated rather than
  // [0, inf) through Boost's change of variables onto (-1, 1), which gives the same values
  // but, squeezing the peak at u ~ sqrt(-x) for x << 0, takes 1.3 to 2 times the
  // integrand evaluations over the table range and 20 times at x = -20.
  constexpr double kTailExponent = 80.0;
  const double x_plus = std::max(x, 0.0);
  const double t_max = -x + std::sqrt(x_plus * x_plus + 2.0 * kTailExponent);
  const double u_max = std::sqrt(t_max);
  const double two_over_root_two_pi = 2.0 / std::sqrt(2.0 * std::numbers::pi);
  const double power = 2.0 * n + 1.0;
  const auto integrand = [=](double u) {
    const double s = u * u + x;
    return two_over_root_two_pi * std::pow(u, power) * std::exp(-0.5 * s * s);
  };
  // Boost.Math's adaptive 15-point Gauss / 31-point Kronrod rule: starting from the whole of
  // [0, u_max], a panel is bisected (at most kMaxDepth levels) while its |K31 - G15|, a
  // pessimistic estimate for this smooth integrand, exceeds both kRelTol times the panel's
  // own value and its share (2^-level) of kRelTol times the first whole-interval value.
  constexpr unsigned kMaxDepth = 15;
  constexpr double kRelTol = 1e-13;
  return boost::math::quadrature::gauss_kronrod<double, 31>::integrate(integrand, 0.0, u_max,
                                                                       kMaxDepth, kRelTol);
}

namespace gt_detail {

extern const Interval kF52Table[kTableSize - 1];  // model/greenwood_tripp_table.cc

const Interval* f52_table() { return kF52Table; }

}  // namespace gt_detail

GtValue greenwood_tripp_f52(double x) {
  if (std::isnan(x)) throw std::invalid_argument("greenwood_tripp_f52: argument is NaN");
  // F_{5/2}(12) ~ 1e-35: beyond the table the contact pressure is zero to any precision.
  if (x > gt_detail::kTableMax) return {};
  if (x < kTableMin) {
    return {negative_asymptotic(2.5, x), -2.5 * negative_asymptotic(1.5, x)};
  }
  return gt_detail::f52_in_table(gt_detail::f52_table(), x);
}
void AsperityOptions::validate() const {
  if (!std::isfinite(sigma_m) || !(sigma_m > 0.0)) throw_asperity_field("sigma_m", sigma_m);
  if (!std::isfinite(sigma_eta_beta) || !(sigma_eta_beta > 0.0)) {
    throw_asperity_field("sigma_eta_beta", sigma_eta_beta);
  }
  if (!std::isfinite(sigma_over_beta) || !(sigma_over_beta > 0.0)) {
    throw_asperity_field("sigma_over_beta", sigma_over_beta);
  }
  if (!std::isfinite(composite_modulus_Pa) || !(composite_modulus_Pa > 0.0)) {
    throw_asperity_field("composite_modulus_Pa", composite_modulus_Pa);
  }
}

AsperityContact::AsperityContact(const AsperityOptions& options) {
  options.validate();
  // Greenwood & Tripp (1970/71): K = (16 sqrt(2) / 15) pi (sigma eta beta)^2 sqrt(sigma/beta).
  const double k = 16.0 * std::numbers::sqrt2 / 15.0 * std::numbers::pi * options.sigma_eta_beta *
                   options.sigma_eta_beta * std::sqrt(options.sigma_over_beta);
  k_e_ = k * options.composite_modulus_Pa;
  sigma_ = options.sigma_m;
  inverse_sigma_ = 1.0 / sigma_;
  table_ = gt_detail::f52_table();
}

AsperityContact::Value AsperityContact::deep_overlap(double x) const {
  const GtValue f = greenwood_tripp_f52(x);
  return {k_e_ * f.value, k_e_ * inverse_sigma_ * f.derivative};
}

}  // namespace pistonopt
