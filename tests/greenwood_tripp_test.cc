#include "model/greenwood_tripp.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace pistonopt {
namespace {

double normal_tail(double x) { return 0.5 * std::erfc(x / std::numbers::sqrt2); }  // 1 - Phi
double normal_pdf(double x) { return std::exp(-0.5 * x * x) / std::sqrt(2.0 * std::numbers::pi); }

// Closed forms of the integer moments (integrate (s - x)^n phi(s) over s > x):
//   F_0 = 1 - Phi,  F_1 = phi - x (1 - Phi),  F_2 = (1 + x^2)(1 - Phi) - x phi.
// The quadrature targets 1e-13 relative (its |K31 - G15| error estimate is pessimistic), so
// 1e-12 is asserted; for x > 0 the closed forms of F_1 and F_2 themselves lose about x^2
// and x^4 ulps to cancellation (terms ~ phi / x and ~ x phi, results ~ phi / x^2 and
// ~ phi / x^3), and the tolerance grows accordingly.
TEST(GreenwoodTrippIntegral, MatchesClosedFormsOfIntegerOrders) {
  for (double x = -8.0; x <= 6.0; x += 0.25) {
    const double q = normal_tail(x);
    const double phi = normal_pdf(x);
    const double c = std::max(1.0, x);  // cancellation factor of the closed forms
    EXPECT_NEAR(greenwood_tripp_integral(0.0, x) / q, 1.0, 1e-12) << x;
    EXPECT_NEAR(greenwood_tripp_integral(1.0, x) / (phi - x * q), 1.0, 1e-12 * c * c) << x;
    EXPECT_NEAR(greenwood_tripp_integral(2.0, x) / ((1.0 + x * x) * q - x * phi), 1.0,
                1e-12 * std::pow(c, 4))
        << x;
  }
}

// F_n(0) = 2^(n/2) Gamma((n + 1) / 2) / (2 sqrt(pi)) exactly.
TEST(GreenwoodTrippIntegral, MatchesExactValueAtZero) {
  for (double n : {0.5, 1.5, 2.5, 3.0}) {
    const double exact =
        std::pow(2.0, 0.5 * n) * std::tgamma(0.5 * (n + 1.0)) / (2.0 * std::sqrt(std::numbers::pi));
    EXPECT_NEAR(greenwood_tripp_integral(n, 0.0) / exact, 1.0, 1e-12) << n;
  }
}

// Integration by parts of s phi(s) = -phi'(s) gives, for n > 0,
//   F_{n+1}(x) = n F_{n-1}(x) - x F_n(x),
// which ties the orders the contact model uses (5/2 and its derivative's 3/2) to 1/2 and
// 7/2 over the whole table range; each side is a separate quadrature. For x > 0 the two
// terms on the right are ~x^2 times the result (as for the closed forms above), and the
// tolerance grows accordingly.
TEST(GreenwoodTrippIntegral, SatisfiesTheRecurrenceInTheOrder) {
  for (double x = -12.0; x <= 6.0; x += 0.125) {
    const double c = std::max(1.0, x);
    for (double n : {1.5, 2.5}) {
      const double rhs =
          n * greenwood_tripp_integral(n - 1.0, x) - x * greenwood_tripp_integral(n, x);
      EXPECT_NEAR(greenwood_tripp_integral(n + 1.0, x) / rhs, 1.0, 1e-12 * c * c)
          << "n = " << n << ", x = " << x;
    }
  }
}

// docs/model.md section 4, to the printed digits: |F - printed| <= half a unit of the last
// printed digit.
TEST(GreenwoodTripp, ReproducesPublishedValues) {
  struct Row {
    double x, value, half_unit;
  };
  const std::vector<Row> rows = {
      {0.0, 0.6166, 5e-5},   {0.5, 0.2404, 5e-5},   {1.0, 0.08056, 5e-6},  {1.5, 0.02286, 5e-6},
      {2.0, 5.424e-3, 5e-7}, {2.5, 1.064e-3, 5e-7}, {3.0, 1.709e-4, 5e-8}, {4.0, 2.353e-6, 5e-10}};
  for (const Row& row : rows) {
    EXPECT_NEAR(greenwood_tripp_integral(2.5, row.x), row.value, row.half_unit) << row.x;
    EXPECT_NEAR(greenwood_tripp_f52(row.x).value, row.value, row.half_unit) << row.x;
  }
}

// Table vs direct quadrature. The table interpolates ln F_{5/2} by cubic Hermite with the
// exact slope on a 0.01 grid: error <= h^4 / 384 max|g''''| ~ 3e-11 * 0.05 for the value
// and (sqrt(3) / 216) h^3 max|g''''| ~ 4e-10 for the slope, relative to F and F' alike
// (F' = F g'); the truncated exponential series adds < 2e-14. The contact model needs
// ~1e-6 at most (sigma eta beta and sigma / beta are known to a few per cent); 1e-9 / 3e-9
// keep the test sharp enough to catch a grid or derivative error (a wrong slope gives
// ~1e-5, linear interpolation ~1e-5 .. 1e-3).
TEST(GreenwoodTripp, TableMatchesQuadrature) {
  std::vector<double> xs = {-5.0, -2.0, -0.5, 0.0, 0.005, 1.2345, 7.77, 11.999};
  for (double x = -11.995; x < 12.0; x += 0.0731) xs.push_back(x);
  for (double x : xs) {
    const GtValue t = greenwood_tripp_f52(x);
    const double f52 = greenwood_tripp_integral(2.5, x);
    const double d52 = -2.5 * greenwood_tripp_integral(1.5, x);
    EXPECT_NEAR(t.value / f52, 1.0, 1e-9) << x;
    EXPECT_NEAR(t.derivative / d52, 1.0, 3e-9) << x;
  }
}

// The contact model's inline evaluation is the same interpolant: over the whole contact
// range [-12, 8] sigma (a dense sweep, points inside intervals and on the nodes) it
// matches greenwood_tripp_f52 to rounding (x = h / sigma is formed by a multiplication
// there: 1e-13 covers the ulps of x times |d ln F / dx| < 13) and the quadrature to the
// table's accuracy.
TEST(AsperityContact, InlineEvaluationMatchesQuadratureOverTheContactRange) {
  AsperityOptions options;
  options.sigma_m = 0.25e-6;
  const AsperityContact contact{options};
  const double ke = contact.coefficient_Pa();
  for (double x = -12.0; x <= AsperityContact::kNoContactGap; x += 0.00937) {
    const AsperityContact::Value v = contact.evaluate(x * options.sigma_m);
    const GtValue t = greenwood_tripp_f52(x);
    EXPECT_NEAR(v.pressure_Pa / (ke * t.value), 1.0, 1e-13) << x;
    EXPECT_NEAR(v.derivative_Pa_per_m * options.sigma_m / (ke * t.derivative), 1.0, 1e-13) << x;
  }
  for (double x = -12.0; x <= AsperityContact::kNoContactGap; x += 0.0519) {
    const AsperityContact::Value v = contact.evaluate(x * options.sigma_m);
    EXPECT_NEAR(v.pressure_Pa / (ke * greenwood_tripp_integral(2.5, x)), 1.0, 1e-9) << x;
    EXPECT_NEAR(
        v.derivative_Pa_per_m * options.sigma_m / (-2.5 * ke * greenwood_tripp_integral(1.5, x)),
        1.0, 3e-9)
        << x;
  }
  EXPECT_THROW(contact.evaluate(std::nan("")), std::invalid_argument);
}

// Below the table the asymptotic series is used; it must agree with the quadrature and
// join the table continuously at x = -12 (both are accurate to ~1e-12 there).
TEST(GreenwoodTripp, NegativeArgumentsBeyondTheTable) {
  for (double x : {-12.0, -12.0000001, -12.5, -15.0, -20.0, -30.0, -40.0, -100.0}) {
    const GtValue t = greenwood_tripp_f52(x);
    EXPECT_NEAR(t.value / greenwood_tripp_integral(2.5, x), 1.0, 1e-11) << x;
    EXPECT_NEAR(t.derivative / (-2.5 * greenwood_tripp_integral(1.5, x)), 1.0, 1e-11) << x;
  }
  const GtValue inside = greenwood_tripp_f52(-12.0);
  const GtValue outside = greenwood_tripp_f52(std::nextafter(-12.0, -13.0));
  EXPECT_NEAR(outside.value / inside.value, 1.0, 1e-11);
  EXPECT_NEAR(outside.derivative / inside.derivative, 1.0, 1e-11);
}

TEST(GreenwoodTripp, VanishesBeyondTheTable) {
  EXPECT_LT(greenwood_tripp_integral(2.5, 12.0), 1e-30);  // what is cut off at x > 12
  EXPECT_GT(greenwood_tripp_integral(2.5, 12.0), 0.0);
  EXPECT_EQ(greenwood_tripp_f52(12.0001).value, 0.0);
  EXPECT_EQ(greenwood_tripp_f52(12.0001).derivative, 0.0);
  EXPECT_EQ(greenwood_tripp_f52(1e300).value, 0.0);
  EXPECT_GT(greenwood_tripp_f52(12.0).value, 0.0);
}

// Central differences of the tabulated value: truncation (h^2 / 6) F''' / F' is at most
// ~1e-8 (1 + |x|)^2 relative for h = 1e-4 (F decays like exp(-x^2 / 2) for x > 0, so each
// derivative brings a factor ~x), rounding eps / h ~ 2e-12; 1e-6 relative is asserted.
TEST(GreenwoodTripp, DerivativeMatchesFiniteDifference) {
  const double h = 1e-4;
  for (double x = -11.9; x <= 8.0; x += 0.1) {
    const double fd =
        (greenwood_tripp_f52(x + h).value - greenwood_tripp_f52(x - h).value) / (2.0 * h);
    EXPECT_NEAR(greenwood_tripp_f52(x).derivative / fd, 1.0, 1e-6) << x;
  }
  for (double x : {-30.0, -15.0}) {
    const double fd =
        (greenwood_tripp_f52(x + h).value - greenwood_tripp_f52(x - h).value) / (2.0 * h);
    EXPECT_NEAR(greenwood_tripp_f52(x).derivative / fd, 1.0, 1e-6) << x;
  }
}

TEST(GreenwoodTripp, PositiveAndDecreasing) {
  double previous = greenwood_tripp_f52(-20.0).value;
  for (double x = -19.9; x <= 12.0; x += 0.1) {
    const GtValue v = greenwood_tripp_f52(x);
    EXPECT_GT(v.value, 0.0) << x;
    EXPECT_LT(v.value, previous) << x;
    EXPECT_LT(v.derivative, 0.0) << x;
    previous = v.value;
  }
}

// The power-law fit 4.4086e-5 (4 - x)^6.804 (used in many piston-ring codes) is within 4 %
// for 1 <= x <= 1.5 but gives only 4.4086e-5 at x = 3 against 1.709e-4: 74 % low, and it has
// no meaning for x >= 4. This is why the table is used instead.
TEST(GreenwoodTripp, PowerLawFitIsSeventyFourPercentLowAtThree) {
  const auto fit = [](double x) { return 4.4086e-5 * std::pow(4.0 - x, 6.804); };
  const double shortfall = 1.0 - fit(3.0) / greenwood_tripp_f52(3.0).value;
  EXPECT_NEAR(shortfall, 0.742, 0.001);
  for (double x : {1.0, 1.5}) {  // where it is a fair fit
    EXPECT_NEAR(fit(x) / greenwood_tripp_f52(x).value, 1.0, 0.04) << x;
  }
}

TEST(GreenwoodTripp, RejectsInvalidArguments) {
  EXPECT_THROW(greenwood_tripp_integral(-0.5, 1.0), std::invalid_argument);
  EXPECT_THROW(greenwood_tripp_integral(2.5, std::nan("")), std::invalid_argument);
  EXPECT_THROW(greenwood_tripp_f52(std::nan("")), std::invalid_argument);
}

// Base case: sigma = 0.36 um, sigma eta beta = 0.04, sigma / beta = 1e-3, E' = 2.2e11 Pa:
//   K = (16 sqrt(2) / 15) pi 0.04^2 sqrt(1e-3) = 1.5085 * 3.1416 * 1.6e-3 * 0.031623
//     = 2.3978e-4,  K E' = 5.2752e7 Pa,
// and at h = 2 sigma: p_c = 5.2752e7 * F_{5/2}(2) = 5.2752e7 * 5.4237e-3 = 2.8611e5 Pa.
TEST(AsperityContact, BaseCaseByHand) {
  const AsperityContact contact{AsperityOptions{}};
  EXPECT_NEAR(contact.coefficient_Pa(), 5.2752e7, 0.0001e7);  // 5 digits by hand
  const double k = 16.0 * std::sqrt(2.0) / 15.0 * std::numbers::pi * 0.04 * 0.04 * std::sqrt(1e-3);
  EXPECT_NEAR(contact.coefficient_Pa() / (k * 2.2e11), 1.0, 1e-14);
  EXPECT_DOUBLE_EQ(contact.sigma_m(), 0.36e-6);

  const AsperityContact::Value at_2sigma = contact.evaluate(0.72e-6);
  EXPECT_NEAR(at_2sigma.pressure_Pa, 2.8611e5, 0.0001e5);
  // dp/dh = K E' F'(h / sigma) / sigma, checked against a central difference in h.
  const double dh = 1e-11;  // 3e-5 sigma
  const double fd =
      (contact.evaluate(0.72e-6 + dh).pressure_Pa - contact.evaluate(0.72e-6 - dh).pressure_Pa) /
      (2.0 * dh);
  EXPECT_NEAR(at_2sigma.derivative_Pa_per_m / fd, 1.0, 1e-6);
  EXPECT_LT(at_2sigma.derivative_Pa_per_m, 0.0);

  // At the 3 um clearance contact is negligible; in interpenetration it is finite.
  EXPECT_LT(contact.evaluate(3e-6).pressure_Pa, 1e-6);
  const AsperityContact::Value overlap = contact.evaluate(-0.36e-6);
  EXPECT_NEAR(
      overlap.pressure_Pa / (contact.coefficient_Pa() * greenwood_tripp_integral(2.5, -1.0)), 1.0,
      1e-9);
}

void expect_invalid(const AsperityOptions& options, const std::string& field) {
  try {
    options.validate();
    FAIL() << "validate() accepted an invalid " << field;
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find(field), std::string::npos) << error.what();
  }
  EXPECT_THROW(AsperityContact{options}, std::invalid_argument);
}

TEST(AsperityOptions, ValidationNamesTheField) {
  EXPECT_NO_THROW(AsperityOptions{}.validate());
  AsperityOptions o;
  o.sigma_m = 0.0;
  expect_invalid(o, "sigma_m");
  o = {};
  o.sigma_eta_beta = -0.04;
  expect_invalid(o, "sigma_eta_beta");
  o = {};
  o.sigma_over_beta = std::nan("");
  expect_invalid(o, "sigma_over_beta");
  o = {};
  o.composite_modulus_Pa = 0.0;
  expect_invalid(o, "composite_modulus_Pa");
}

}  // namespace
}  // namespace pistonopt
