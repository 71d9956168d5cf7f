// Sobol indices and Morris effects (optim/sobol_indices.h) against functions
// whose sensitivities are known in closed form: the Ishigami function
// (Ishigami & Homma 1990; indices in Saltelli et al., Global Sensitivity
// Analysis: The Primer, 2008) and a linear function.
#include "optim/sobol_indices.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

namespace pistonopt {
namespace {

constexpr double kPi = std::numbers::pi;

// f = sin x1 + a sin^2 x2 + b x3^4 sin x1 on [-pi, pi]^3, a = 7, b = 0.1.
double ishigami(const std::vector<double>& unit) {
  const double x1 = -kPi + 2.0 * kPi * unit[0];
  const double x2 = -kPi + 2.0 * kPi * unit[1];
  const double x3 = -kPi + 2.0 * kPi * unit[2];
  return std::sin(x1) + 7.0 * std::sin(x2) * std::sin(x2) + 0.1 * std::pow(x3, 4) * std::sin(x1);
}

// The closed-form indices: V = a^2/8 + b pi^4/5 + b^2 pi^8/18 + 1/2,
// V1 = (1 + b pi^4/5)^2 / 2, V2 = a^2/8, V3 = 0, V13 = b^2 pi^8 (1/18 - 1/50).
struct IshigamiIndices {
  double first[3], total[3];
};
IshigamiIndices ishigami_indices() {
  const double a = 7.0, b = 0.1, p4 = std::pow(kPi, 4), p8 = std::pow(kPi, 8);
  const double v = a * a / 8.0 + b * p4 / 5.0 + b * b * p8 / 18.0 + 0.5;
  const double v1 = 0.5 * (1.0 + b * p4 / 5.0) * (1.0 + b * p4 / 5.0);
  const double v2 = a * a / 8.0;
  const double v13 = b * b * p8 * (1.0 / 18.0 - 1.0 / 50.0);
  return {{v1 / v, v2 / v, 0.0}, {(v1 + v13) / v, v2 / v, v13 / v}};
}

TEST(SobolIndices, IshigamiIndicesLieInsideTheirConfidenceIntervals) {
  const IshigamiIndices exact = ishigami_indices();
  // The published values.
  EXPECT_NEAR(exact.first[0], 0.3139, 1e-4);
  EXPECT_NEAR(exact.first[1], 0.4424, 1e-4);
  EXPECT_NEAR(exact.total[0], 0.5576, 1e-4);
  EXPECT_NEAR(exact.total[2], 0.2437, 1e-4);

  const int base = 8192;
  const UnitPoints points = saltelli_points(3, base, 11);
  std::vector<double> values;
  for (const auto& p : points) values.push_back(ishigami(p));
  const SobolIndices s = sobol_indices(values, 3, base, {1000, 0.95, 3});
  ASSERT_EQ(s.rows_used, base);
  for (int i = 0; i < 3; ++i) {
    const SobolIndex& x = s.variables[static_cast<std::size_t>(i)];
    std::printf("x%d: S %.4f [%.4f, %.4f] (exact %.4f), ST %.4f [%.4f, %.4f] (exact %.4f)\n", i + 1,
                x.first, x.first_low, x.first_high, exact.first[i], x.total, x.total_low,
                x.total_high, exact.total[i]);
    EXPECT_LE(x.first_low, exact.first[i]) << i;
    EXPECT_GE(x.first_high, exact.first[i]) << i;
    EXPECT_LE(x.total_low, exact.total[i]) << i;
    EXPECT_GE(x.total_high, exact.total[i]) << i;
    // The intervals are informative: narrower than 0.1.
    EXPECT_LT(x.first_high - x.first_low, 0.1) << i;
    EXPECT_LT(x.total_high - x.total_low, 0.1) << i;
  }
}

TEST(SobolIndices, AnAdditiveFunctionSplitsItsVarianceBySquaredCoefficients) {
  // f = sum c_i x_i, x_i uniform: S_i = ST_i = c_i^2 / sum c^2.
  const double c[3] = {1.0, 2.0, 0.0};
  const int base = 512;
  const UnitPoints points = saltelli_points(3, base, 2);
  std::vector<double> values;
  for (const auto& p : points) values.push_back(c[0] * p[0] + c[1] * p[1] + c[2] * p[2]);
  const SobolIndices s = sobol_indices(values, 3, base);
  EXPECT_NEAR(s.variance, 5.0 / 12.0, 0.01);
  for (int i = 0; i < 3; ++i) {
    const double exact = c[i] * c[i] / 5.0;
    EXPECT_NEAR(s.variables[static_cast<std::size_t>(i)].first, exact, 0.02) << i;
    EXPECT_NEAR(s.variables[static_cast<std::size_t>(i)].total, exact, 0.02) << i;
  }
  // x3 does not enter: AB_3 equals A row by row, so its total index is 0 exactly.
  EXPECT_EQ(s.variables[2].total, 0.0);
}

TEST(SobolIndices, AFailedDesignDropsItsBaseRowOnly) {
  const int base = 256;
  const UnitPoints points = saltelli_points(3, base, 4);
  std::vector<double> values;
  for (const auto& p : points) values.push_back(ishigami(p));
  std::vector<double> failed = values;
  failed[static_cast<std::size_t>(2 * base + 5)] = std::nan("");  // row 5 of AB_0
  const SobolIndices s = sobol_indices(failed, 3, base, {0, 0.95, 1});
  EXPECT_EQ(s.rows_used, base - 1);
  EXPECT_TRUE(std::isfinite(s.variables[0].first));
  EXPECT_THROW((void)sobol_indices(std::vector<double>(values.size() - 1, 1.0), 3, base),
               std::invalid_argument);
  EXPECT_THROW((void)sobol_indices(std::vector<double>(values.size(), 1.0), 3, base),
               std::invalid_argument);
}

TEST(MorrisEffects, ALinearFunctionHasItsCoefficientsAsEffects) {
  // f = sum c_i x_i: every elementary effect of x_i is c_i (per unit range).
  const double c[3] = {3.0, -1.0, 0.0};
  const MorrisDesign design = morris_points(3, 8, 4, 1);
  std::vector<double> values;
  for (const auto& p : design.points) values.push_back(c[0] * p[0] + c[1] * p[1] + c[2] * p[2]);
  const auto effects = morris_effects(design, values);
  for (int i = 0; i < 3; ++i) {
    const MorrisEffect& e = effects[static_cast<std::size_t>(i)];
    EXPECT_NEAR(e.mu, c[i], 1e-12) << i;
    EXPECT_NEAR(e.mu_star, std::abs(c[i]), 1e-12) << i;
    EXPECT_NEAR(e.sigma, 0.0, 1e-12) << i;
    EXPECT_EQ(e.effects, 8);
  }
}

TEST(MorrisEffects, IshigamiScreensX3AsInteractingNotNegligible) {
  // x3 enters only through its interaction with x1: mu (signed) is small
  // against mu*, and sigma is large.
  const MorrisDesign design = morris_points(3, 200, 4, 5);
  std::vector<double> values;
  for (const auto& p : design.points) values.push_back(ishigami(p));
  const auto e = morris_effects(design, values);
  std::printf("mu*: %.2f %.2f %.2f; sigma: %.2f %.2f %.2f\n", e[0].mu_star, e[1].mu_star,
              e[2].mu_star, e[0].sigma, e[1].sigma, e[2].sigma);
  EXPECT_GT(e[2].mu_star, 1.0);
  EXPECT_LT(std::abs(e[2].mu), 0.3 * e[2].mu_star);
  EXPECT_GT(e[2].sigma, e[2].mu_star);
}

}  // namespace
}  // namespace pistonopt
