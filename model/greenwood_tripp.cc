#include "model/greenwood_tripp.h"

#include <algorithm>
#include <array>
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

// 7-point Gauss / 15-point Kronrod rule on [-1, 1] (Piessens et al., QUADPACK, 1983, qk15).
// Abscissae in decreasing order; kKronrodX[1], [3], [5], [7] are the Gauss nodes.
constexpr std::array<double, 8> kKronrodX = {
    0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
    0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
    0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
    0.207784955007898467600689403773245, 0.0};
constexpr std::array<double, 8> kKronrodW = {
    0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
    0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
    0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
    0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
constexpr std::array<double, 4> kGaussW = {
    0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
    0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

struct Panel {
  double a = 0.0;
  double b = 0.0;
  double value = 0.0;
  double error = 0.0;
};

template <class F>
Panel gauss_kronrod(const F& f, double a, double b) {
  const double centre = 0.5 * (a + b);
  const double half = 0.5 * (b - a);
  const double f_centre = f(centre);
  double kronrod = kKronrodW[7] * f_centre;
  double gauss = kGaussW[3] * f_centre;
  for (std::size_t j = 0; j < 7; ++j) {
    const double dx = half * kKronrodX[j];
    const double sum = f(centre - dx) + f(centre + dx);
    kronrod += kKronrodW[j] * sum;
    if (j % 2 == 1) gauss += kGaussW[j / 2] * sum;
  }
  return {a, b, kronrod * half, std::abs((kronrod - gauss) * half)};
}

// Globally adaptive Gauss-Kronrod (QUADPACK QAG strategy): bisect the panel with the
// largest error estimate until the summed estimate |K15 - G7| (pessimistic for smooth
// integrands) is below rel_tol * |integral|.
template <class F>
double integrate(const F& f, double a, double b, int initial_panels, double rel_tol) {
  std::vector<Panel> panels;
  const auto by_error = [](const Panel& p, const Panel& q) { return p.error < q.error; };
  for (int i = 0; i < initial_panels; ++i) {
    const double lo = a + (b - a) * i / initial_panels;
    const double hi = a + (b - a) * (i + 1) / initial_panels;
    panels.push_back(gauss_kronrod(f, lo, hi));
  }
  std::make_heap(panels.begin(), panels.end(), by_error);
  constexpr int kMaxPanels = 4000;
  while (true) {
    double value = 0.0;
    double error = 0.0;
    for (const Panel& p : panels) {
      value += p.value;
      error += p.error;
    }
    const Panel& worst = panels.front();
    const bool resolvable =
        worst.b - worst.a > 64.0 * std::numeric_limits<double>::epsilon() * std::abs(b);
    if (error <= rel_tol * std::abs(value) || static_cast<int>(panels.size()) >= kMaxPanels ||
        !resolvable) {
      return value;
    }
    std::pop_heap(panels.begin(), panels.end(), by_error);
    const Panel split = panels.back();
    panels.pop_back();
    const double mid = 0.5 * (split.a + split.b);
    panels.push_back(gauss_kronrod(f, split.a, mid));
    std::push_heap(panels.begin(), panels.end(), by_error);
    panels.push_back(gauss_kronrod(f, mid, split.b));
    std::push_heap(panels.begin(), panels.end(), by_error);
  }
}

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

std::vector<gt_detail::Interval> build_table() {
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
  std::vector<gt_detail::Interval> table(kTableSize - 1);
  for (std::size_t i = 0; i + 1 < kTableSize; ++i) {
    const double dg = log_value[i + 1] - log_value[i];
    const double m0 = log_slope[i] * kTableStep, m1 = log_slope[i + 1] * kTableStep;
    table[i] = {value[i], m0, 3.0 * dg - 2.0 * m0 - m1, m0 + m1 - 2.0 * dg};
  }
  return table;
}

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
  // is below exp(-80) ~ 2e-35 relative.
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
  return integrate(integrand, 0.0, u_max, 16, 1e-13);
}

namespace gt_detail {

const Interval* f52_table() {
  static const std::vector<Interval> table = build_table();  // thread-safe initialisation
  return table.data();
}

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
