// Designs of experiments (optim/design_sampling.h): the stratification each
// method promises, reproducibility from the seed, and Sobol's low discrepancy
// against plain random sampling on an integral with a known value.
#include "optim/design_sampling.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

namespace pistonopt {
namespace {

// Whether each of the n intervals [k/n, (k+1)/n) of coordinate d holds one point.
bool one_per_stratum(const UnitPoints& points, std::size_t d, std::size_t n) {
  std::set<long> strata;
  for (const auto& p : points) {
    if (!(p[d] >= 0.0 && p[d] < 1.0)) return false;
    strata.insert(static_cast<long>(std::floor(p[d] * static_cast<double>(n))));
  }
  return strata.size() == n && points.size() == n;
}

TEST(DesignSampling, SobolPointsFormANetInEveryCoordinate) {
  const UnitPoints points = sobol_points(6, 256, 7);
  ASSERT_EQ(points.size(), 256u);
  for (std::size_t d = 0; d < 6; ++d) EXPECT_TRUE(one_per_stratum(points, d, 256)) << d;
  EXPECT_EQ(sobol_points(6, 256, 7), points);
  EXPECT_NE(sobol_points(6, 256, 8), points);
  // The first points of a longer run are the shorter run.
  const UnitPoints longer = sobol_points(6, 300, 7);
  EXPECT_TRUE(std::equal(points.begin(), points.end(), longer.begin()));
}

TEST(DesignSampling, LatinHypercubeHasOnePointPerStratum) {
  for (const int n : {1, 7, 100}) {
    const UnitPoints points = latin_hypercube_points(4, n, 3);
    for (std::size_t d = 0; d < 4; ++d) {
      EXPECT_TRUE(one_per_stratum(points, d, static_cast<std::size_t>(n))) << n << " " << d;
    }
  }
  EXPECT_EQ(latin_hypercube_points(4, 50, 3), latin_hypercube_points(4, 50, 3));
  EXPECT_NE(latin_hypercube_points(4, 50, 3), latin_hypercube_points(4, 50, 4));
}

TEST(DesignSampling, GridIsTheFullFactorialWithBothEnds) {
  const UnitPoints points = grid_points({3, 1, 2});
  ASSERT_EQ(points.size(), 6u);
  EXPECT_EQ(points.front(), (std::vector<double>{0.0, 0.5, 0.0}));
  EXPECT_EQ(points[1], (std::vector<double>{0.0, 0.5, 1.0}));
  EXPECT_EQ(points.back(), (std::vector<double>{1.0, 0.5, 1.0}));
  EXPECT_EQ(points[2], (std::vector<double>{0.5, 0.5, 0.0}));
  EXPECT_THROW((void)grid_points({2, 0}), std::invalid_argument);
}

// Integral over [0,1]^5 of prod (1 + (x_i - 1/2)) ... with a cubic term so
// that the integrand is not linear: prod_i (1 + 12 (x_i - 1/2)^3 + (x_i - 1/2)^2)
// = (1 + 1/12)^5.
double integrand(const std::vector<double>& x) {
  double f = 1.0;
  for (const double xi : x) {
    const double c = xi - 0.5;
    f *= 1.0 + 12.0 * c * c * c + c * c;
  }
  return f;
}

TEST(DesignSampling, SobolIntegratesFarBetterThanRandomPoints) {
  const double exact = std::pow(1.0 + 1.0 / 12.0, 5);
  const auto error = [&](const UnitPoints& points) {
    double sum = 0.0;
    for (const auto& p : points) sum += integrand(p);
    return std::abs(sum / static_cast<double>(points.size()) - exact) / exact;
  };
  const double sobol = error(sobol_points(5, 4096, 1));
  // Plain Monte Carlo: the mean error over 20 seeds.
  double random_error = 0.0;
  for (int seed = 0; seed < 20; ++seed) {
    std::mt19937_64 random(static_cast<std::uint64_t>(seed));
    UnitPoints points(4096, std::vector<double>(5));
    for (auto& p : points) {
      for (auto& x : p) x = std::uniform_real_distribution<double>(0.0, 1.0)(random);
    }
    random_error += error(points) / 20.0;
  }
  std::printf("relative error at 4096 points: Sobol %.2e, random %.2e\n", sobol, random_error);
  EXPECT_LT(sobol, 0.1 * random_error);
}

TEST(DesignSampling, SaltelliMatricesShareTheirColumns) {
  const int d = 3, n = 16;
  const UnitPoints points = saltelli_points(d, n, 5);
  ASSERT_EQ(points.size(), static_cast<std::size_t>(n * (d + 2)));
  for (int i = 0; i < d; ++i) {
    for (int j = 0; j < n; ++j) {
      const auto& a = points[static_cast<std::size_t>(j)];
      const auto& b = points[static_cast<std::size_t>(n + j)];
      const auto& ab = points[static_cast<std::size_t>((2 + i) * n + j)];
      for (int k = 0; k < d; ++k) {
        EXPECT_EQ(ab[static_cast<std::size_t>(k)],
                  k == i ? b[static_cast<std::size_t>(k)] : a[static_cast<std::size_t>(k)]);
      }
    }
  }
}

TEST(DesignSampling, MorrisPathsMoveOneCoordinateByDelta) {
  const MorrisDesign design = morris_points(4, 10, 4, 9);
  EXPECT_DOUBLE_EQ(design.delta, 2.0 / 3.0);
  ASSERT_EQ(design.points.size(), 50u);
  for (int t = 0; t < 10; ++t) {
    std::set<int> moved;
    for (int k = 0; k < 4; ++k) {
      const auto& x = design.points[static_cast<std::size_t>(t * 5 + k)];
      const auto& y = design.points[static_cast<std::size_t>(t * 5 + k + 1)];
      const int i = design.order[static_cast<std::size_t>(t)][static_cast<std::size_t>(k)];
      moved.insert(i);
      for (int c = 0; c < 4; ++c) {
        const double step = y[static_cast<std::size_t>(c)] - x[static_cast<std::size_t>(c)];
        EXPECT_NEAR(step, c == i ? design.delta : 0.0, 1e-15);
        EXPECT_LE(y[static_cast<std::size_t>(c)], 1.0 + 1e-15);
        EXPECT_GE(y[static_cast<std::size_t>(c)], 0.0);
      }
    }
    EXPECT_EQ(moved.size(), 4u) << "every coordinate moves once per path";
  }
  EXPECT_THROW((void)morris_points(4, 10, 3, 9), std::invalid_argument);
}

TEST(DesignSampling, MethodNamesRoundTrip) {
  for (const SamplingMethod m : {SamplingMethod::sobol, SamplingMethod::lhs, SamplingMethod::grid,
                                 SamplingMethod::saltelli, SamplingMethod::morris}) {
    EXPECT_EQ(parse_sampling_method(to_string(m)), m);
  }
  EXPECT_FALSE(parse_sampling_method("halton").has_value());
}

}  // namespace
}  // namespace pistonopt
