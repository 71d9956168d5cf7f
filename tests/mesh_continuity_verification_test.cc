// The figures are continuous in every geometric input (docs/model.md section 1,
// "Mesh"): a design change stretches the axial intervals and never moves a node
// from one land to the other. Each scan crosses a point where splitting the land
// intervals in proportion to the land lengths would move a node (the rounded
// share changes there), on the published 17 x 11 grid, and fits a quadratic
// through the scan: no figure departs from it by more than the solver noise.
// A node moving land shows as a step of 1e-5 to 1e-2 of the figure.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "app/config.h"
#include "model/piston_simulation.h"

namespace pistonopt {
namespace {

// A wide groove and a wristpin near the head: the design region where the film
// limit of configs/optimise.toml binds.
const std::vector<std::string> kWideGroove = {"numerics.grid=thesis", "groove.width_mm=8",
                                              "piston.wristpin_from_skirt_mm=11.3344",
                                              "groove.edge_from_skirt_mm=4.2862"};

struct Scan {
  const char* name;
  const char* key;
  double centre;     // where a proportional split would move a node
  double half_span;  // the scan covers centre +- half_span
  std::vector<std::string> base = kWideGroove;
};

// The largest departure of v(x) from its least-squares quadratic, relative to
// the mean of |v|.
double quadratic_departure(const std::vector<double>& x, const std::vector<double>& v) {
  const int n = static_cast<int>(x.size());
  Eigen::MatrixXd a(n, 3);
  Eigen::VectorXd b(n);
  const double x0 = x[static_cast<size_t>(n / 2)];
  double scale = 0.0;
  for (int k = 0; k < n; ++k) {
    const double d = x[static_cast<size_t>(k)] - x0;
    a.row(k) << 1.0, d, d * d;
    b(k) = v[static_cast<size_t>(k)];
    scale += std::abs(b(k)) / n;
  }
  const Eigen::VectorXd fit = a.colPivHouseholderQr().solve(b);
  return (a * fit - b).cwiseAbs().maxCoeff() / scale;
}

class MeshContinuityTest : public ::testing::TestWithParam<Scan> {};

TEST_P(MeshContinuityTest, FiguresLieOnASmoothCurveAcrossAnOldNodeSwitch) {
  const Scan s = GetParam();
  constexpr int kPoints = 9;
  std::vector<double> x, power, film;
  for (int k = 0; k < kPoints; ++k) {
    const double value = s.centre + s.half_span * (2.0 * k / (kPoints - 1) - 1.0);
    std::vector<std::string> overrides = s.base;
    char text[64];
    std::snprintf(text, sizeof text, "%s=%.9g", s.key, value);
    overrides.emplace_back(text);
    const PistonModelOptions o =
        load_config(std::string(PISTONOPT_SOURCE_DIR "/configs/base.toml"), overrides);
    const SimulationResult r = simulate(o);
    ASSERT_TRUE(r.summary.converged()) << text << ": " << r.summary.brief();
    x.push_back(value);
    power.push_back(r.summary.power_total_W);
    film.push_back(r.summary.min_film_m);
  }
  const double power_departure = quadratic_departure(x, power);
  const double film_departure = quadratic_departure(x, film);
  std::printf(
      "%s: %s %.4f +- %.4f: P_total %.7f .. %.7f W, departure %.1e; h_min %.5f .. %.5f um, "
      "departure %.1e\n",
      s.name, s.key, s.centre, s.half_span, power.front(), power.back(), power_departure,
      film.front() * 1e6, film.back() * 1e6, film_departure);
  EXPECT_LT(power_departure, 2e-6);
  EXPECT_LT(film_departure, 1e-5);
  // The scan sees the design: a figure changes across it by far more than the
  // tolerated departure (a flat scan would prove nothing).
  const double change = std::max(std::abs(power.back() - power.front()) / power.front(),
                                 std::abs(film.back() - film.front()) / film.front());
  EXPECT_GT(change, 1e-4);
}

// Old switch points on the 17 x 11 grid (15 land intervals): the skirt land's
// proportional share times 15 crossed a half-integer there.
INSTANTIATE_TEST_SUITE_P(
    OldSwitches, MeshContinuityTest,
    ::testing::Values(
        // Share 10.5/15: P_total stepped by 0.79 %, h_min by 2.4 %.
        Scan{"groove_edge_at_the_film_limit", "groove.edge_from_skirt_mm", 5.9993, 0.002},
        // Share 7.5/15, 1 um from COBYLA's optimum of configs/optimise.toml.
        Scan{"groove_edge_at_the_optimum", "groove.edge_from_skirt_mm", 4.2850, 0.002},
        // Share 7.5/15 as the head land shrinks to the skirt land's length.
        Scan{"groove_width", "groove.width_mm", 7.9976, 0.002},
        // Share 7.5/15 as the piston grows.
        Scan{"piston_length", "piston.length_mm", 16.5724, 0.002},
        // No node moves with the wristpin or the clearance; scanned all the same.
        Scan{"wristpin", "piston.wristpin_from_skirt_mm", 11.3344, 0.05},
        Scan{"clearance", "piston.clearance_um", 3.0, 0.002}),
    [](const ::testing::TestParamInfo<Scan>& p) { return std::string(p.param.name); });

}  // namespace
}  // namespace pistonopt
