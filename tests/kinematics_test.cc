#include "model/kinematics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace pistonopt {
namespace {

constexpr double kPi = std::numbers::pi;

SliderCrankOptions base_options(double offset_m) {
  SliderCrankOptions options;  // base case: r = 11.4 mm, l = 47 mm, 3000 rpm
  options.offset_m = offset_m;
  return options;
}

class SliderCrankFiniteDifference : public ::testing::TestWithParam<double> {};

// Time derivatives against central differences in alpha (d/dt = omega d/dalpha). With
// z ~ r cos(alpha) + (r^2 / 4l) cos(2 alpha), |d^k z / dalpha^k| <~ r (1 + 2^k r / 4l), so
// the truncation error of the second difference, (h^2 / 12) d4z, is ~2e-7 r omega^2 for
// h = 1e-3 rad (less for the first difference); rounding, 4 eps z / h^2, is ~5e-11 m/rad^2,
// i.e. 5e-9 relative. A tolerance of 1e-6 of the natural scale (r omega, r omega^2; for beta
// (r / l) omega, (r / l) omega^2) leaves a margin of 5, while any sign or factor error in the
// formulas shows as an O(1) relative error.
TEST_P(SliderCrankFiniteDifference, DerivativesMatchCentralDifferences) {
  const SliderCrank crank(base_options(GetParam()));
  const double w = crank.options().speed_rad_s;
  const double r = crank.options().crank_radius_m;
  const double h = 1e-3;
  const double velocity_scale = r * w;
  const double acceleration_scale = r * w * w;
  for (int i = 0; i < 72; ++i) {
    const double alpha = 2.0 * kPi * i / 72.0 + 0.013;
    const CrankState s = crank.evaluate(alpha);
    const CrankState sp = crank.evaluate(alpha + h);
    const CrankState sm = crank.evaluate(alpha - h);
    const double dz = (sp.z_m - sm.z_m) / (2.0 * h) * w;
    const double d2z = (sp.z_m - 2.0 * s.z_m + sm.z_m) / (h * h) * w * w;
    const double db = (sp.beta_rad - sm.beta_rad) / (2.0 * h) * w;
    const double d2b = (sp.beta_rad - 2.0 * s.beta_rad + sm.beta_rad) / (h * h) * w * w;
    EXPECT_NEAR(s.velocity_m_s, dz, 1e-6 * velocity_scale) << "alpha = " << alpha;
    EXPECT_NEAR(s.acceleration_m_s2, d2z, 1e-6 * acceleration_scale) << "alpha = " << alpha;
    // beta is of order r / l; its rates scale with (r / l) omega and (r / l) omega^2.
    const double beta_scale = r / crank.options().rod_length_m;
    EXPECT_NEAR(s.beta_dot, db, 1e-6 * beta_scale * w) << "alpha = " << alpha;
    EXPECT_NEAR(s.beta_ddot, d2b, 1e-6 * beta_scale * w * w) << "alpha = " << alpha;
    // The kinematic state itself satisfies the defining relations.
    EXPECT_NEAR(std::sin(s.beta_rad),
                (crank.options().offset_m + r * std::sin(alpha)) / crank.options().rod_length_m,
                1e-15);
    EXPECT_NEAR(s.z_m, r * std::cos(alpha) + crank.options().rod_length_m * std::cos(s.beta_rad),
                1e-15);
  }
}

INSTANTIATE_TEST_SUITE_P(Offsets, SliderCrankFiniteDifference,
                         ::testing::Values(0.0, 2.7e-3, -2.7e-3, 8.0e-3));

class SliderCrankDeadCentres : public ::testing::TestWithParam<double> {};

// Brute-force extremum of z over a fine grid refined by golden-section search. The
// closed forms are exact, so the positions agree to rounding (z is flat at the extremum:
// an angle error da costs only ~r da^2 / 2, so positions are compared to 1e-13 m while
// angles are only resolved to ~sqrt(2 eps z / r) ~ 1e-7 rad; 1e-6 rad is asserted).
TEST_P(SliderCrankDeadCentres, MatchBruteForceSearch) {
  const SliderCrank crank(base_options(GetParam()));
  const auto z = [&](double a) { return crank.evaluate(a).z_m; };
  const auto refine = [&](double centre, double sign) {
    double lo = centre - 1e-3;
    double hi = centre + 1e-3;
    const double g = (std::sqrt(5.0) - 1.0) / 2.0;
    for (int it = 0; it < 100; ++it) {
      const double a = hi - g * (hi - lo);
      const double b = lo + g * (hi - lo);
      if (sign * z(a) > sign * z(b)) {
        hi = b;
      } else {
        lo = a;
      }
    }
    return 0.5 * (lo + hi);
  };
  const int n = 200000;
  int i_max = 0;
  int i_min = 0;
  for (int i = 1; i < n; ++i) {
    const double a = 2.0 * kPi * i / n;
    if (z(a) > z(2.0 * kPi * i_max / n)) i_max = i;
    if (z(a) < z(2.0 * kPi * i_min / n)) i_min = i;
  }
  double a_top = refine(2.0 * kPi * i_max / n, +1.0);
  double a_bottom = refine(2.0 * kPi * i_min / n, -1.0);
  a_top = std::fmod(a_top + 2.0 * kPi, 2.0 * kPi);
  a_bottom = std::fmod(a_bottom + 2.0 * kPi, 2.0 * kPi);

  EXPECT_NEAR(crank.z_top_m(), z(a_top), 1e-13);
  EXPECT_NEAR(crank.z_bottom_m(), z(a_bottom), 1e-13);
  // Angles compared on the circle (TDC may sit just below 2 pi).
  EXPECT_NEAR(std::remainder(crank.alpha_top_rad() - a_top, 2.0 * kPi), 0.0, 1e-6);
  EXPECT_NEAR(std::remainder(crank.alpha_bottom_rad() - a_bottom, 2.0 * kPi), 0.0, 1e-6);
  EXPECT_GE(crank.alpha_top_rad(), 0.0);
  EXPECT_LT(crank.alpha_top_rad(), 2.0 * kPi);
  EXPECT_GE(crank.alpha_bottom_rad(), 0.0);
  EXPECT_LT(crank.alpha_bottom_rad(), 2.0 * kPi);
  // The sliding velocity vanishes at the dead centres.
  EXPECT_NEAR(crank.evaluate(crank.alpha_top_rad()).velocity_m_s, 0.0, 1e-12);
  EXPECT_NEAR(crank.evaluate(crank.alpha_bottom_rad()).velocity_m_s, 0.0, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Offsets, SliderCrankDeadCentres,
                         ::testing::Values(0.0, 2.7e-3, -2.7e-3, 8.0e-3));

TEST(SliderCrank, ZeroOffsetDeadCentresAtZeroAndPi) {
  const SliderCrank crank(base_options(0.0));
  const double r = crank.options().crank_radius_m;
  const double l = crank.options().rod_length_m;
  EXPECT_DOUBLE_EQ(crank.alpha_top_rad(), 0.0);
  EXPECT_DOUBLE_EQ(crank.alpha_bottom_rad(), kPi);
  EXPECT_DOUBLE_EQ(crank.z_top_m(), l + r);
  EXPECT_DOUBLE_EQ(crank.z_bottom_m(), l - r);
}

TEST(SliderCrank, OffsetShiftsDeadCentresAndLengthensStroke) {
  // s = 2.7 mm: TDC at 2 pi - asin(s / (l + r)) = 357.35 deg, BDC at pi - asin(s / (l - r))
  // = 175.65 deg; the stroke exceeds 2 r.
  const SliderCrank crank(base_options(2.7e-3));
  EXPECT_NEAR(crank.alpha_top_rad() * 180.0 / kPi, 357.350, 1e-3);
  EXPECT_NEAR(crank.alpha_bottom_rad() * 180.0 / kPi, 175.651, 1e-3);
  EXPECT_GT(crank.z_top_m() - crank.z_bottom_m(), 2.0 * crank.options().crank_radius_m);
}

TEST(SliderCrank, RodMassAtPin) {
  SliderCrankOptions options = base_options(0.0);
  options.rod_mass_kg = 0.027;
  options.rod_cm_from_big_end_m = options.rod_length_m / 3.0;
  EXPECT_DOUBLE_EQ(SliderCrank(options).rod_mass_at_pin_kg(), 0.009);
}

// Thrust side = +x (docs/model.md section 1): with zero offset a gas force pushing the piston
// towards the crank during alpha in (180, 360) deg puts the piston on +x.
TEST(SliderCrank, LateralPinForceIsOnThrustSideDuringCompression) {
  const SliderCrank crank(base_options(0.0));
  const double gas_force_N = 300.0;  // ~6 bar over a 25.4 mm bore
  const double piston_mass_kg = 0.031;
  for (int deg = 185; deg < 360; deg += 5) {
    const CrankState s = crank.evaluate(deg * kPi / 180.0);
    EXPECT_GT(crank.lateral_pin_force_N(s, gas_force_N, piston_mass_kg), 0.0) << deg << " deg";
    // The rod is a two-force member: F_pin = -(m_B z'' + F_gas) tan(beta).
    EXPECT_NEAR(
        crank.lateral_pin_force_N(s, gas_force_N, 0.0),
        -(gas_force_N + crank.rod_mass_at_pin_kg() * s.acceleration_m_s2) * std::tan(s.beta_rad),
        1e-12 * gas_force_N);
  }
  // No gas force, no inertia, no lateral force.
  SliderCrankOptions massless = base_options(0.0);
  massless.rod_mass_kg = 0.0;
  const SliderCrank light(massless);
  EXPECT_DOUBLE_EQ(light.lateral_pin_force_N(light.evaluate(4.0), 0.0, 0.0), 0.0);
  // Inertia only: m_B z'' / cos(beta) resolved laterally.
  const CrankState s = light.evaluate(1.0);
  EXPECT_NEAR(light.lateral_pin_force_N(s, 0.0, 0.031),
              -0.031 * s.acceleration_m_s2 * std::tan(s.beta_rad), 1e-12);
}

void expect_invalid(const SliderCrankOptions& options, const std::string& field) {
  try {
    options.validate();
    FAIL() << "validate() accepted an invalid " << field;
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find(field), std::string::npos) << error.what();
  }
  EXPECT_THROW(SliderCrank{options}, std::invalid_argument);
}

TEST(SliderCrankOptions, ValidationNamesTheField) {
  EXPECT_NO_THROW(SliderCrankOptions{}.validate());
  SliderCrankOptions o;
  o.crank_radius_m = 0.0;
  expect_invalid(o, "crank_radius_m");
  o = {};
  o.rod_length_m = o.crank_radius_m + std::abs(o.offset_m);  // |sin(beta)| would reach 1
  expect_invalid(o, "rod_length_m");
  o = {};
  o.offset_m = -(o.rod_length_m - o.crank_radius_m);
  expect_invalid(o, "rod_length_m");
  o = {};
  o.offset_m = std::nan("");
  expect_invalid(o, "offset_m");
  o = {};
  o.speed_rad_s = -1.0;
  expect_invalid(o, "speed_rad_s");
  o = {};
  o.rod_mass_kg = -0.01;
  expect_invalid(o, "rod_mass_kg");
  o = {};
  o.rod_cm_from_big_end_m = o.rod_length_m * 1.01;
  expect_invalid(o, "rod_cm_from_big_end_m");
  o = {};
  o.rod_cm_from_big_end_m = -1e-3;
  expect_invalid(o, "rod_cm_from_big_end_m");
}

}  // namespace
}  // namespace pistonopt
