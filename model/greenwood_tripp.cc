#include "model/greenwood_tripp.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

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

// Table of g = ln F_{5/2} and g' = -(5/2) F_{3/2} / F_{5/2} (exact) on a uniform grid.
// Interpolating the logarithm gives a uniform relative accuracy while F_{5/2} falls by
// 35 decades over the grid: the cubic Hermite error is h^4 / 384 max|g''''| with
// g'''' = O(1e-2), i.e. ~1e-12 relative for h = 0.01.
constexpr double kTableMin = -12.0;
constexpr double kTableMax = 12.0;
constexpr double kTableStep = 0.01;
constexpr std::size_t kTableSize = 2401;  // (kTableMax - kTableMin) / kTableStep + 1

struct F52Table {
  std::vector<double> log_value;
  std::vector<double> log_slope;
};

double table_node(std::size_t i) { return kTableMin + static_cast<double>(i) * kTableStep; }

F52Table build_table() {
  F52Table table;
  table.log_value.resize(kTableSize);
  table.log_slope.resize(kTableSize);
  for (std::size_t i = 0; i < kTableSize; ++i) {
    const double x = table_node(i);
    const double f52 = greenwood_tripp_integral(2.5, x);
    const double f32 = greenwood_tripp_integral(1.5, x);
    table.log_value[i] = std::log(f52);
    table.log_slope[i] = -2.5 * f32 / f52;
  }
  return table;
}

const F52Table& f52_table() {
  static const F52Table table = build_table();  // thread-safe initialisation (C++11)
  return table;
}

[[noreturn]] void throw_asperity_field(const char* field, double value) {
  std::ostringstream message;
  message.precision(17);
  message << "AsperityOptions." << field << " = " << value << " is invalid: must be finite and > 0";
  throw std::invalid_argument(message.str());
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

GtValue greenwood_tripp_f52(double x) {
  if (std::isnan(x)) throw std::invalid_argument("greenwood_tripp_f52: argument is NaN");
  // F_{5/2}(12) ~ 1e-35: beyond the table the contact pressure is zero to any precision.
  if (x > kTableMax) return {};
  if (x < kTableMin) {
    return {negative_asymptotic(2.5, x), -2.5 * negative_asymptotic(1.5, x)};
  }
  const F52Table& table = f52_table();
  auto i = static_cast<std::size_t>((x - kTableMin) / kTableStep);
  i = std::min(i, kTableSize - 2);
  const double h = kTableStep;
  const double u = (x - table_node(i)) / h;
  const double g0 = table.log_value[i];
  const double g1 = table.log_value[i + 1];
  const double m0 = table.log_slope[i] * h;
  const double m1 = table.log_slope[i + 1] * h;
  const double u2 = u * u;
  const double u3 = u2 * u;
  const double g = (2.0 * u3 - 3.0 * u2 + 1.0) * g0 + (u3 - 2.0 * u2 + u) * m0 +
                   (-2.0 * u3 + 3.0 * u2) * g1 + (u3 - u2) * m1;
  const double dg_du = (6.0 * u2 - 6.0 * u) * (g0 - g1) + (3.0 * u2 - 4.0 * u + 1.0) * m0 +
                       (3.0 * u2 - 2.0 * u) * m1;
  const double value = std::exp(g);
  return {value, value * dg_du / h};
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
}

AsperityContact::Value AsperityContact::in_contact(double x) const {
  const GtValue f = greenwood_tripp_f52(x);
  return {k_e_ * f.value, k_e_ * f.derivative / sigma_};
}

}  // namespace pistonopt
