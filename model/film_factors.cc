#include "model/film_factors.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <map>
#include <memory>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <string>

namespace pistonopt {
namespace patir_cheng {
namespace {

// Tabulated pattern ratios and coefficients (Patir & Cheng 1978, 1979; docs/model.md section 3).
constexpr std::array<double, 7> kGamma = {1.0 / 9.0, 1.0 / 6.0, 1.0 / 3.0, 1.0, 3.0, 6.0, 9.0};
// Pressure flow: C, r, lower edge of validity in H.
constexpr std::array<std::array<double, 3>, 7> kFlow = {{{1.48, 0.42, 1.0},
                                                         {1.38, 0.42, 1.0},
                                                         {1.18, 0.42, 0.75},
                                                         {0.90, 0.56, 0.5},
                                                         {0.225, 1.5, 0.5},
                                                         {0.520, 1.5, 0.5},
                                                         {0.870, 1.5, 0.5}}};
// Shear flow: A1, a1, a2, a3, A2.
constexpr std::array<std::array<double, 5>, 7> kShearFlow = {{{2.046, 1.12, 0.78, 0.03, 1.856},
                                                              {1.962, 1.08, 0.77, 0.03, 1.754},
                                                              {1.858, 1.01, 0.76, 0.03, 1.561},
                                                              {1.899, 0.98, 0.92, 0.05, 1.126},
                                                              {1.560, 0.85, 1.13, 0.08, 0.556},
                                                              {1.290, 0.62, 1.09, 0.08, 0.388},
                                                              {1.011, 0.54, 1.07, 0.08, 0.295}}};
// Poiseuille shear stress factor: D, s, lower edge of validity.
constexpr std::array<std::array<double, 3>, 7> kPressureShear = {{{1.51, 0.52, 1.0},
                                                                  {1.51, 0.54, 1.0},
                                                                  {1.47, 0.58, 1.0},
                                                                  {1.40, 0.66, 0.75},
                                                                  {0.98, 0.79, 0.5},
                                                                  {0.97, 0.91, 0.5},
                                                                  {0.73, 0.91, 0.5}}};
// Shear-flow shear stress factor: A3, a4, a5, a6.
constexpr std::array<std::array<double, 4>, 7> kShearStress = {{{14.1, 2.45, 2.30, 0.10},
                                                                {13.4, 2.42, 2.30, 0.10},
                                                                {12.3, 2.32, 2.30, 0.10},
                                                                {11.1, 2.31, 2.38, 0.11},
                                                                {9.8, 2.25, 2.80, 0.18},
                                                                {10.1, 2.25, 2.90, 0.18},
                                                                {8.7, 2.15, 2.97, 0.18}}};
// Lower edge of H for Phi_s and Phi_fs (no range published; the flow factors'
// lowest edge).
constexpr double kShearFitMinH = 0.5;

}  // namespace

GammaBracket bracket(double gamma) {
  if (!(gamma >= kGamma.front() * (1 - 1e-12) && gamma <= kGamma.back() * (1 + 1e-12))) {
    throw std::invalid_argument("Patir-Cheng factors: pattern ratio gamma = " +
                                std::to_string(gamma) + " outside the tabulated [1/9, 9]");
  }
  size_t k = 0;
  while (k + 2 < kGamma.size() && gamma > kGamma[k + 1]) ++k;
  const double t = std::clamp(
      (std::log(gamma) - std::log(kGamma[k])) / (std::log(kGamma[k + 1]) - std::log(kGamma[k])),
      0.0, 1.0);
  return {k, t};
}

namespace {

// Evaluates f(H, table index) at the tabulated gammas of the bracket and
// interpolates linearly in ln(gamma).
template <typename F>
Value interpolate(const GammaBracket& g, F&& f) {
  if (g.t == 0.0) return f(g.k);  // a tabulated gamma
  if (g.t == 1.0) return f(g.k + 1);
  const Value a = f(g.k), b = f(g.k + 1);
  return {(1 - g.t) * a.value + g.t * b.value, (1 - g.t) * a.d_dH + g.t * b.d_dH};
}

}  // namespace

Value pressure_flow(double H, double gamma) { return pressure_flow(H, bracket(gamma)); }

Value pressure_flow(double H, const GammaBracket& g) {
  return interpolate(g, [&](size_t k) {
    const auto& c = kFlow[k];
    const bool clamped = H < c[2];
    const double x = clamped ? c[2] : H;
    Value v;
    if (kGamma[k] <= 1.0) {
      const double e = std::exp(-c[1] * x);
      v = {1.0 - c[0] * e, c[0] * c[1] * e};
    } else {
      const double p = std::pow(x, -c[1]);
      v = {1.0 + c[0] * p, -c[0] * c[1] * p / x};
    }
    if (clamped) v.d_dH = 0.0;
    return v;
  });
}

Value shear_flow(double H, double gamma) { return shear_flow(H, bracket(gamma)); }

Value shear_flow(double H, const GammaBracket& g) {
  return interpolate(g, [&](size_t k) {
    const auto& c = kShearFlow[k];
    const bool clamped = H < kShearFitMinH;
    const double x = clamped ? kShearFitMinH : H;
    Value v;
    if (x <= 5.0) {
      const double f = c[0] * std::pow(x, c[1]) * std::exp(-c[2] * x + c[3] * x * x);
      v = {f, f * (c[1] / x - c[2] + 2.0 * c[3] * x)};
    } else {
      const double f = c[4] * std::exp(-0.25 * x);
      v = {f, -0.25 * f};
    }
    if (clamped) v.d_dH = 0.0;
    return v;
  });
}

Value shear_stress_shear_flow(double H, double gamma) {
  return shear_stress_shear_flow(H, bracket(gamma));
}

Value shear_stress_shear_flow(double H, const GammaBracket& g) {
  return interpolate(g, [&](size_t k) {
    const auto& c = kShearStress[k];
    const bool clamped = H < kShearFitMinH;
    const double x = clamped ? kShearFitMinH : H;
    if (x >= 7.0) return Value{0.0, 0.0};
    const double f = c[0] * std::pow(x, c[1]) * std::exp(-c[2] * x + c[3] * x * x);
    return Value{f, clamped ? 0.0 : f * (c[1] / x - c[2] + 2.0 * c[3] * x)};
  });
}

Value shear_stress_pressure(double H, double gamma) {
  return shear_stress_pressure(H, bracket(gamma));
}

Value shear_stress_pressure(double H, const GammaBracket& g) {
  return interpolate(g, [&](size_t k) {
    const auto& c = kPressureShear[k];
    const bool clamped = H < c[2];
    const double x = clamped ? c[2] : H;
    const double e = std::exp(-c[1] * x);
    return Value{1.0 - c[0] * e, clamped ? 0.0 : c[0] * c[1] * e};
  });
}

Value shear_stress_sliding(double H) {
  // phi_f = (35/32) z [(1 - z^2)^3 L(z) + P(z)], z = H / 3, with
  // L = ln(300 (1 + z)), P = poly(z) / 60 for z <= 1 and L = ln((z + 1) / (z - 1)),
  // P = z (66 + z^2 (30 z^2 - 80)) / 15 above; 1 from z = 10 on.
  const double z = H / 3.0;
  if (z >= 10.0) return {1.0, 0.0};
  const double q = 1.0 - z * z, q2 = q * q, q3 = q2 * q;
  double L, dL, P, dP;
  if (z <= 1.0) {
    L = std::log(300.0 * (1.0 + z));
    dL = 1.0 / (1.0 + z);
    P = (-55.0 + z * (132.0 + z * (345.0 + z * (-160.0 + z * (-405.0 + z * (60.0 + 147.0 * z)))))) /
        60.0;
    dP = (132.0 + z * (690.0 + z * (-480.0 + z * (-1620.0 + z * (300.0 + 882.0 * z))))) / 60.0;
  } else {
    L = std::log((z + 1.0) / (z - 1.0));
    dL = -2.0 / (z * z - 1.0);
    P = z / 15.0 * (66.0 + z * z * (30.0 * z * z - 80.0));
    dP = (66.0 + z * z * (150.0 * z * z - 240.0)) / 15.0;
  }
  const double bracket_term = q3 * L + P;
  const double d_bracket = -6.0 * z * q2 * L + q3 * dL + dP;
  constexpr double k = 35.0 / 32.0;
  return {k * z * bracket_term, k * (bracket_term + z * d_bracket) / 3.0};
}

Value expected_gap(double H) {
  const double cdf = 0.5 * std::erfc(-H / std::numbers::sqrt2);
  const double pdf = std::exp(-0.5 * H * H) / std::sqrt(2.0 * std::numbers::pi);
  return {H * cdf + pdf, cdf};
}

}  // namespace patir_cheng

namespace patir_cheng {

FactorTable::FactorTable(const std::function<Value(double)>& f) : cubic_(kIntervals) {
  // Per interval the cubic Hermite of the values and slopes at its ends, each
  // taken one ulp inside the interval: at a node where a fit changes branch
  // (a clamp's edge, Phi_s at H = 5, Phi_fs's cut at 7, phi_f's at z = 1 and
  // 10: all multiples of the step) each side gets its own branch, so kinks and
  // the jump of Phi_fs stay where they are.
  for (int i = 0; i < kIntervals; ++i) {
    const double x0 = i * kStep, x1 = (i + 1) * kStep;
    const Value a = f(std::nextafter(x0, x1)), b = f(std::nextafter(x1, x0));
    Cubic& c = cubic_[static_cast<size_t>(i)];
    c.a0 = a.value;
    c.a1 = kStep * a.d_dH;
    c.a2 = 3.0 * (b.value - a.value) - kStep * (2.0 * a.d_dH + b.d_dH);
    c.a3 = 2.0 * (a.value - b.value) + kStep * (a.d_dH + b.d_dH);
  }
}

}  // namespace patir_cheng

namespace {

// The tables of one pattern ratio, built on first use and shared by every
// model of that ratio (thread-safe). A ratio no model holds any more is
// dropped when another is built (458 kB each: a study or optimisation over
// surface.pattern_ratio must not keep one per design).
std::mutex cache_mutex;
std::map<double, std::shared_ptr<const FactorTables>> cache;

std::shared_ptr<const FactorTables> tables_for(double gamma) {
  const std::lock_guard<std::mutex> lock(cache_mutex);
  if (cache.find(gamma) == cache.end()) {
    for (auto it = cache.begin(); it != cache.end();) {
      it = it->second.use_count() == 1 ? cache.erase(it) : std::next(it);
    }
  }
  auto& entry = cache[gamma];
  if (!entry) {
    const patir_cheng::GammaBracket along = patir_cheng::bracket(gamma),
                                    across = patir_cheng::bracket(1.0 / gamma);
    using patir_cheng::FactorTable;
    auto t = std::make_shared<FactorTables>(FactorTables{
        FactorTable([&](double H) { return patir_cheng::pressure_flow(H, along); }),
        FactorTable([&](double H) { return patir_cheng::pressure_flow(H, across); }),
        FactorTable([](double H) { return patir_cheng::expected_gap(H); }),
        FactorTable([&](double H) { return patir_cheng::shear_flow(H, along); }),
        FactorTable([](double H) { return patir_cheng::shear_stress_sliding(H); }),
        FactorTable([&](double H) { return patir_cheng::shear_stress_shear_flow(H, along); }),
        FactorTable([&](double H) { return patir_cheng::shear_stress_pressure(H, along); })});
    entry = std::move(t);
  }
  return entry;
}

}  // namespace

std::size_t cached_factor_tables() {
  const std::lock_guard<std::mutex> lock(cache_mutex);
  return cache.size();
}

FilmFactorModel::FilmFactorModel(ReynoldsModel model, const SurfaceOptions& surface)
    : model_(model),
      sigma_(surface.roughness_m),
      gamma_(surface.pattern_ratio),
      average_(model == ReynoldsModel::average) {
  if (average_) {
    along_ = patir_cheng::bracket(gamma_);
    across_ = patir_cheng::bracket(1.0 / gamma_);
    tables_ = tables_for(gamma_);
  }
  const double sp = surface.piston_roughness_m, sb = surface.bore_roughness_m;
  if (sp > 0.0 || sb > 0.0) {
    const double s2 = sp * sp + sb * sb;
    asymmetry_ = (sp * sp - sb * sb) / s2;
  }
}

}  // namespace pistonopt
