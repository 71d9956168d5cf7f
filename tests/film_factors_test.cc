// The Patir-Cheng film factors against the tabulated coefficients and check
// values of docs/model.md section 3 (transcribed here independently of
// model/film_factors.cc), their smooth-surface limits, the expected gap of a Gaussian surface, the
// roughness-asymmetry sign rules and the derivatives the Jacobian uses.
#include "model/film_factors.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace pistonopt {
namespace {

using patir_cheng::Value;

struct Row {
  double gamma;
  double C, r, h_flow;        // pressure flow
  double A1, a1, a2, a3, A2;  // shear flow
  double D, s, h_fp;          // Poiseuille shear stress
  double A3, a4, a5, a6;      // shear-flow shear stress
};
// docs/model.md sections 3 and 4.
const std::array<Row, 7> kTable = {{
    {1.0 / 9, 1.48, 0.42, 1.0, 2.046, 1.12, 0.78, 0.03, 1.856, 1.51, 0.52, 1.0, 14.1, 2.45, 2.30,
     0.10},
    {1.0 / 6, 1.38, 0.42, 1.0, 1.962, 1.08, 0.77, 0.03, 1.754, 1.51, 0.54, 1.0, 13.4, 2.42, 2.30,
     0.10},
    {1.0 / 3, 1.18, 0.42, 0.75, 1.858, 1.01, 0.76, 0.03, 1.561, 1.47, 0.58, 1.0, 12.3, 2.32, 2.30,
     0.10},
    {1.0, 0.90, 0.56, 0.5, 1.899, 0.98, 0.92, 0.05, 1.126, 1.40, 0.66, 0.75, 11.1, 2.31, 2.38,
     0.11},
    {3.0, 0.225, 1.5, 0.5, 1.560, 0.85, 1.13, 0.08, 0.556, 0.98, 0.79, 0.5, 9.8, 2.25, 2.80, 0.18},
    {6.0, 0.520, 1.5, 0.5, 1.290, 0.62, 1.09, 0.08, 0.388, 0.97, 0.91, 0.5, 10.1, 2.25, 2.90, 0.18},
    {9.0, 0.870, 1.5, 0.5, 1.011, 0.54, 1.07, 0.08, 0.295, 0.73, 0.91, 0.5, 8.7, 2.15, 2.97, 0.18},
}};

double flow(const Row& t, double H) {
  H = std::max(H, t.h_flow);
  return t.gamma <= 1 ? 1 - t.C * std::exp(-t.r * H) : 1 + t.C * std::pow(H, -t.r);
}
double shear_flow(const Row& t, double H) {
  H = std::max(H, 0.5);
  return H <= 5 ? t.A1 * std::pow(H, t.a1) * std::exp(-t.a2 * H + t.a3 * H * H)
                : t.A2 * std::exp(-0.25 * H);
}
double pressure_shear(const Row& t, double H) {
  return 1 - t.D * std::exp(-t.s * std::max(H, t.h_fp));
}
double shear_flow_stress(const Row& t, double H) {
  H = std::max(H, 0.5);
  return H < 7 ? t.A3 * std::pow(H, t.a4) * std::exp(-t.a5 * H + t.a6 * H * H) : 0.0;
}

TEST(PatirCheng, CheckValuesAtGammaOneAndHTwo) {
  // docs/model.md section 3: phi_x = 0.7063, Phi_s = 0.7266, phi_f = 1.746, Phi_fs = 0.7321,
  // phi_fp = 0.626.
  EXPECT_NEAR(patir_cheng::pressure_flow(2.0, 1.0).value, 0.7063, 5e-5);
  EXPECT_NEAR(patir_cheng::shear_flow(2.0, 1.0).value, 0.7266, 5e-5);
  EXPECT_NEAR(patir_cheng::shear_stress_sliding(2.0).value, 1.746, 5e-4);
  EXPECT_NEAR(patir_cheng::shear_stress_shear_flow(2.0, 1.0).value, 0.7321, 3e-4);
  EXPECT_NEAR(patir_cheng::shear_stress_pressure(2.0, 1.0).value, 0.626, 5e-4);
}

TEST(PatirCheng, EveryTabulatedGammaMatchesTheTable) {
  for (const Row& t : kTable) {
    for (double H : {0.1, 0.5, 0.8, 1.0, 1.5, 2.0, 3.0, 4.9, 5.1, 6.5, 7.5, 12.0}) {
      SCOPED_TRACE("gamma " + std::to_string(t.gamma) + " H " + std::to_string(H));
      EXPECT_NEAR(patir_cheng::pressure_flow(H, t.gamma).value, flow(t, H), 1e-12);
      EXPECT_NEAR(patir_cheng::shear_flow(H, t.gamma).value, shear_flow(t, H), 1e-12);
      EXPECT_NEAR(patir_cheng::shear_stress_pressure(H, t.gamma).value, pressure_shear(t, H),
                  1e-12);
      EXPECT_NEAR(patir_cheng::shear_stress_shear_flow(H, t.gamma).value, shear_flow_stress(t, H),
                  1e-12);
    }
  }
}

TEST(PatirCheng, GammaBetweenTabulatedValuesInterpolatesInLogGamma) {
  for (size_t k = 0; k + 1 < kTable.size(); ++k) {
    const double g = std::sqrt(kTable[k].gamma * kTable[k + 1].gamma);  // mid-way in ln gamma
    for (double H : {0.6, 1.2, 2.5, 6.0}) {
      EXPECT_NEAR(patir_cheng::pressure_flow(H, g).value,
                  0.5 * (flow(kTable[k], H) + flow(kTable[k + 1], H)), 1e-12);
      EXPECT_NEAR(patir_cheng::shear_flow(H, g).value,
                  0.5 * (shear_flow(kTable[k], H) + shear_flow(kTable[k + 1], H)), 1e-12);
    }
  }
  EXPECT_THROW((void)patir_cheng::pressure_flow(1.0, 10.0), std::invalid_argument);
}

TEST(PatirCheng, SmoothSurfaceLimits) {
  for (const Row& t : kTable) {
    EXPECT_NEAR(patir_cheng::pressure_flow(1e4, t.gamma).value, 1.0, 1e-5);
    EXPECT_NEAR(patir_cheng::pressure_flow(1e4, 1.0 / t.gamma).value, 1.0, 1e-5);
    EXPECT_NEAR(patir_cheng::shear_flow(200.0, t.gamma).value, 0.0, 1e-20);
    EXPECT_NEAR(patir_cheng::shear_stress_pressure(100.0, t.gamma).value, 1.0, 1e-20);
    EXPECT_EQ(patir_cheng::shear_stress_shear_flow(8.0, t.gamma).value, 0.0);
  }
  EXPECT_EQ(patir_cheng::shear_stress_sliding(30.0).value, 1.0);
  // The published form is cut at z = H/3 = 10, where it is still 1 + 1.1e-3:
  // a 0.1 % step at H = 30, far beyond any film of a piston (h <= 2c ~ 17 sigma here).
  EXPECT_NEAR(patir_cheng::shear_stress_sliding(29.9).value, 1.0, 2e-3);
  EXPECT_GT(patir_cheng::shear_stress_sliding(20.0).value, 1.0);
  EXPECT_NEAR(patir_cheng::expected_gap(10.0).value, 10.0, 1e-15);
}

TEST(PatirCheng, ExpectedGapOfAGaussianSurface) {
  // h_T / sigma = H Phi(H) + phi(H): >= max(H, 0), > 0 everywhere, phi(0) at 0.
  EXPECT_NEAR(patir_cheng::expected_gap(0.0).value, 1.0 / std::sqrt(2 * std::numbers::pi), 1e-15);
  for (double H = -6.0; H <= 6.0; H += 0.25) {
    const Value v = patir_cheng::expected_gap(H);
    EXPECT_GE(v.value, std::max(H, 0.0));
    EXPECT_GT(v.value, 0.0);
    // By direct quadrature of E[max(H + Z, 0)], Z standard normal (midpoint, 20001 points).
    double q = 0.0;
    const double dz = 16.0 / 20001;
    for (int i = 0; i < 20001; ++i) {
      const double z = -8.0 + (i + 0.5) * dz;
      q += std::max(H + z, 0.0) * std::exp(-0.5 * z * z) / std::sqrt(2 * std::numbers::pi) * dz;
    }
    EXPECT_NEAR(v.value, q, 1e-7) << H;
  }
}

// phi_f's derivative is analytic on both branches of the closed form (z = H/3
// below and above 1): against a central difference (truncation ~1e-10) on a
// fine sweep, and continuous across z = 1.
// At large z the closed form cancels terms of ~2 z^6 to a value of ~1, so the
// difference quotient carries a round-off of ~1e-16 2 z^6 / d: the bound
// grows with it, and the sweep stops at z = 4 (1.3e-6 against a derivative of
// 3e-3 there; beyond, the quotient's noise reaches the derivative's size).
TEST(PatirCheng, SlidingShearFactorDerivativeIsAnalytic) {
  for (double H = 0.05; H < 12.0; H += 0.0731) {
    const double d = 1e-5, z = H / 3.0;
    const double fd = (patir_cheng::shear_stress_sliding(H + d).value -
                       patir_cheng::shear_stress_sliding(H - d).value) /
                      (2 * d);
    const double roundoff = 1.6e-15 * 2.0 * std::pow(std::max(z, 1.0), 6) / d;
    EXPECT_NEAR(patir_cheng::shear_stress_sliding(H).d_dH, fd, 2e-8 + roundoff) << H;
  }
  const auto below = patir_cheng::shear_stress_sliding(3.0 - 1e-9);
  const auto above = patir_cheng::shear_stress_sliding(3.0 + 1e-9);
  EXPECT_NEAR(below.value, above.value, 1e-8);
  EXPECT_NEAR(below.d_dH, above.d_dH, 1e-6);
}

// The fits with a precomputed gamma bracket are the fits with gamma.
TEST(PatirCheng, GammaBracketGivesTheSameFactors) {
  for (double gamma : {1.0 / 9, 0.4, 1.0, 2.0, 9.0}) {
    const patir_cheng::GammaBracket g = patir_cheng::bracket(gamma);
    for (double H : {0.3, 1.7, 5.6}) {
      EXPECT_EQ(patir_cheng::pressure_flow(H, g).value, patir_cheng::pressure_flow(H, gamma).value);
      EXPECT_EQ(patir_cheng::shear_flow(H, g).d_dH, patir_cheng::shear_flow(H, gamma).d_dH);
      EXPECT_EQ(patir_cheng::shear_stress_pressure(H, g).value,
                patir_cheng::shear_stress_pressure(H, gamma).value);
      EXPECT_EQ(patir_cheng::shear_stress_shear_flow(H, g).value,
                patir_cheng::shear_stress_shear_flow(H, gamma).value);
    }
  }
  EXPECT_THROW(patir_cheng::bracket(10.0), std::invalid_argument);
}

TEST(PatirCheng, DerivativesMatchFiniteDifferences) {
  for (double gamma : {1.0 / 9, 0.5, 1.0, 2.0, 6.0, 7.5}) {
    for (double H : {0.3, 0.9, 1.7, 3.3, 4.8, 5.6, 9.0}) {
      const double d = 1e-6;
      auto fd = [&](auto f) { return (f(H + d).value - f(H - d).value) / (2 * d); };
      EXPECT_NEAR(patir_cheng::pressure_flow(H, gamma).d_dH,
                  fd([&](double x) { return patir_cheng::pressure_flow(x, gamma); }), 1e-6);
      EXPECT_NEAR(patir_cheng::shear_flow(H, gamma).d_dH,
                  fd([&](double x) { return patir_cheng::shear_flow(x, gamma); }), 1e-6);
      EXPECT_NEAR(patir_cheng::shear_stress_pressure(H, gamma).d_dH,
                  fd([&](double x) { return patir_cheng::shear_stress_pressure(x, gamma); }), 1e-6);
      EXPECT_NEAR(patir_cheng::shear_stress_shear_flow(H, gamma).d_dH,
                  fd([&](double x) { return patir_cheng::shear_stress_shear_flow(x, gamma); }),
                  1e-5);
      EXPECT_NEAR(patir_cheng::shear_stress_sliding(H).d_dH,
                  fd([](double x) { return patir_cheng::shear_stress_sliding(x); }), 1e-5);
      EXPECT_NEAR(patir_cheng::expected_gap(H).d_dH,
                  fd([](double x) { return patir_cheng::expected_gap(x); }), 1e-8);
    }
  }
}

// The tables of the average model against the fits themselves, on a sweep
// that misses the nodes, for pattern ratios on and between the tabulated ones
// (both flow-factor forms): values within the interpolation bound, slopes
// within its step-cubed counterpart, and at the nodes (the fits' branch points
// among them) the fits' one-sided values exactly; above kTableMaxH the fits.
TEST(FilmFactorModel, TablesMatchTheFits) {
  // sigma a power of two, so that h = H sigma and h / sigma = H exactly.
  const double sigma = std::ldexp(1.0, -20), k = 1.0 / sigma;  // ~0.95 um
  for (double gamma : {1.0 / 9, 0.5, 1.0, 3.0, 7.5}) {
    SurfaceOptions s;
    s.roughness_m = sigma;
    s.pattern_ratio = gamma;
    s.piston_roughness_m = 0.8 * sigma;
    s.bore_roughness_m = 0.6 * sigma;
    FilmFactorModel m(ReynoldsModel::average, s);
    const double asym = (0.64 - 0.36) / 1.0;
    double worst = 0.0;
    for (double H = 0.003; H < 31.9; H += 0.0117) {
      const double h = H * sigma;
      struct Pair {
        FactorValue table;
        patir_cheng::Value fit;
      };
      const Pair pairs[] = {
          {m.pressure_flow_xi(h), patir_cheng::pressure_flow(H, gamma)},
          {m.pressure_flow_theta(h), patir_cheng::pressure_flow(H, 1.0 / gamma)},
          {m.shear_pressure(h), patir_cheng::shear_stress_pressure(H, gamma)},
      };
      for (const Pair& p : pairs) {
        // Hermite bounds step^4 / 384 M4 (value) and step^3 / (72 sqrt 3) M4
        // (slope), M4 = max|f''''|: up to ~2400 for the power law 1 + 0.87 H^-1.5
        // (gamma = 9) at its clamp H = 0.5, ~5 from H = 1.5 on.
        const bool steep = H < 1.5;
        EXPECT_NEAR(p.table.value, p.fit.value, steep ? 5e-7 : 2e-9) << gamma << " " << H;
        EXPECT_NEAR(p.table.derivative, k * p.fit.d_dH, k * (steep ? 1e-4 : 3e-7))
            << gamma << " " << H;
        worst = std::max(worst, std::abs(p.table.value - p.fit.value));
      }
      const patir_cheng::Value gap = patir_cheng::expected_gap(H);
      EXPECT_NEAR(m.mean_gap(h).value, sigma * gap.value, sigma * 1e-10);
      EXPECT_NEAR(m.mean_gap(h).derivative, gap.d_dH, 3e-8);  // M4 <= 0.6
      const double pdf = std::exp(-0.5 * H * H) / std::sqrt(2.0 * std::numbers::pi);
      EXPECT_NEAR(m.mean_gap_curvature(h), k * pdf, k * 2e-5);
      EXPECT_NEAR(m.shear_flow(h).value, sigma * asym * patir_cheng::shear_flow(H, gamma).value,
                  sigma * 1e-8);
      // phi_f: (z - 1)^3 ln(z - 1) just above z = 1 (H = 3) has no bounded
      // fourth derivative, the first interval there is off by 4e-8.
      const double sliding = patir_cheng::shear_stress_sliding(H).value +
                             asym * patir_cheng::shear_stress_shear_flow(H, gamma).value;
      EXPECT_NEAR(m.shear_sliding(h).value, sliding, H > 3.0 && H < 3.1 ? 1e-7 : 1e-8)
          << gamma << " " << H;
    }
    EXPECT_GT(worst, 0.0);  // the tables are in use
    // Nodes (branch points among them: Phi_s's two pieces do not meet at
    // H = 5), from the interval above: the fits just above the node.
    for (double H : {0.5, 0.75, 1.0, 3.0, 5.0, 7.0, 12.0}) {
      const double h = H * sigma, above = std::nextafter(H, 100.0);
      EXPECT_NEAR(m.pressure_flow_xi(h).value, patir_cheng::pressure_flow(above, gamma).value,
                  1e-14);
      EXPECT_NEAR(m.shear_flow(h).value, sigma * asym * patir_cheng::shear_flow(above, gamma).value,
                  sigma * 1e-14)
          << H;
    }
    // Phi_fs is cut to 0 at H = 7: the table keeps the jump.
    EXPECT_GT(std::abs(patir_cheng::shear_stress_shear_flow(6.999, gamma).value), 1e-6);
    EXPECT_NEAR(m.shear_sliding(6.99999 * sigma).value - m.shear_sliding(7.0 * sigma).value,
                asym * patir_cheng::shear_stress_shear_flow(6.99999, gamma).value, 1e-6);
    // Thick films: the fits.
    EXPECT_EQ(m.pressure_flow_xi(40.0 * sigma).value,
              patir_cheng::pressure_flow(40.0, gamma).value);
  }
}

// One table set per pattern ratio in use: models of one ratio share it, and
// ratios no model holds are dropped when another is built, so a sweep over
// the ratio does not keep a table set per design.
TEST(FilmFactorModel, TablesAreSharedAndNotKeptPerRatio) {
  SurfaceOptions s;
  s.pattern_ratio = 2.5;
  FilmFactorModel held(ReynoldsModel::average, s), same(ReynoldsModel::average, s);
  EXPECT_EQ(held.pressure_flow_xi(1e-6).value, same.pressure_flow_xi(1e-6).value);
  for (int k = 0; k < 20; ++k) {
    s.pattern_ratio = 0.2 + 0.1 * k;
    FilmFactorModel m(ReynoldsModel::average, s);
    EXPECT_GT(m.pressure_flow_xi(1e-6).value, 0.0);
    EXPECT_LE(cached_factor_tables(), 2u) << k;  // the one held and this one
  }
  s.pattern_ratio = 2.5;
  FilmFactorModel again(ReynoldsModel::average, s);
  EXPECT_EQ(again.pressure_flow_xi(1e-6).value, held.pressure_flow_xi(1e-6).value);
}

TEST(FilmFactorModel, StandardModelIsSmooth) {
  FilmFactorModel m(ReynoldsModel::standard, SurfaceOptions{});
  for (double h : {0.1e-6, 1e-6, 3e-6}) {
    EXPECT_EQ(m.pressure_flow_xi(h).value, 1.0);
    EXPECT_EQ(m.pressure_flow_theta(h).value, 1.0);
    EXPECT_EQ(m.mean_gap(h).value, h);
    EXPECT_EQ(m.shear_flow(h).value, 0.0);
    EXPECT_EQ(m.shear_sliding(h).value, 1.0);
    EXPECT_EQ(m.shear_pressure(h).value, 1.0);
  }
}

TEST(FilmFactorModel, AverageModelUsesTheOrientationAndSigma) {
  SurfaceOptions s;
  s.roughness_m = 0.5e-6;
  s.pattern_ratio = 6.0;
  FilmFactorModel m(ReynoldsModel::average, s);
  const double h = 1.0e-6;  // H = 2
  // (From the tables: within their interpolation error of the fits.)
  EXPECT_NEAR(m.pressure_flow_xi(h).value, flow(kTable[5], 2.0), 1e-9);
  EXPECT_NEAR(m.pressure_flow_theta(h).value, flow(kTable[1], 2.0), 1e-9);  // 1/gamma = 1/6
  EXPECT_NEAR(m.mean_gap(h).value, 0.5e-6 * patir_cheng::expected_gap(2.0).value, 1e-15);
}

TEST(FilmFactorModel, EqualRoughnessHasNoShearFlowAndSwappingFlipsTheSign) {
  SurfaceOptions equal;  // no per-surface roughness: split equally
  FilmFactorModel eq(ReynoldsModel::average, equal);
  SurfaceOptions given = equal;
  given.piston_roughness_m = given.bore_roughness_m = equal.roughness_m / std::sqrt(2.0);
  FilmFactorModel eq2(ReynoldsModel::average, given);
  SurfaceOptions a = equal, b = equal;
  a.piston_roughness_m = 0.3e-6;
  a.bore_roughness_m = 0.4e-6;
  a.roughness_m = b.roughness_m = 0.5e-6;
  b.piston_roughness_m = 0.4e-6;
  b.bore_roughness_m = 0.3e-6;
  FilmFactorModel ma(ReynoldsModel::average, a), mb(ReynoldsModel::average, b);
  SurfaceOptions same_sigma = a;  // sigma 0.5 um, no per-surface split: no Phi_fs
  same_sigma.piston_roughness_m = same_sigma.bore_roughness_m = 0.0;
  FilmFactorModel mc(ReynoldsModel::average, same_sigma);
  for (double h : {0.3e-6, 0.8e-6, 1.5e-6}) {
    EXPECT_EQ(eq.shear_flow(h).value, 0.0);
    EXPECT_EQ(eq2.shear_flow(h).value, 0.0);
    EXPECT_NEAR(eq.shear_sliding(h).value,
                patir_cheng::shear_stress_sliding(h / equal.roughness_m).value, 1e-8);
    EXPECT_NE(ma.shear_flow(h).value, 0.0);
    EXPECT_EQ(ma.shear_flow(h).value, -mb.shear_flow(h).value);
    const double phi_f = mc.shear_sliding(h).value;  // phi_f alone, from the same table
    EXPECT_NEAR(ma.shear_sliding(h).value - phi_f, -(mb.shear_sliding(h).value - phi_f), 1e-15);
    // V_r,piston - V_r,bore = (0.09 - 0.16) / 0.25 = -0.28.
    const double direct =
        0.5e-6 * -0.28 * patir_cheng::shear_flow(h / 0.5e-6, a.pattern_ratio).value;
    EXPECT_NEAR(ma.shear_flow(h).value, direct, 1e-8 * std::abs(direct));
  }
}

}  // namespace
}  // namespace pistonopt
