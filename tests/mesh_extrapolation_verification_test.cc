// Mesh extrapolation of the base case (configs/base.toml) at the thesis grid
// 17 x 11 against the mesh limit of docs/verification.md (Richardson from
// 49 x 31 and 97 x 61: h_min 2.27927 um, P_total 2.682961 W): the accuracy the
// extrapolation claims, its error estimate, and the order it assumes observed
// on three grids.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "app/config.h"
#include "model/mesh_extrapolation.h"
#include "model/piston_simulation.h"
#include "optim/figures.h"
#include "optim/piston_evaluator.h"

namespace pistonopt {
namespace {

constexpr double kLimitMinFilm_m = 2.27927e-6;
constexpr double kLimitPowerTotal_W = 2.682961;

PistonModelOptions thesis(std::vector<std::string> overrides = {}) {
  overrides.insert(overrides.begin(), "numerics.grid = thesis");
  return load_config(std::string(PISTONOPT_SOURCE_DIR "/configs/base.toml"), overrides);
}

double deviation(double value, double limit) { return std::abs(value / limit - 1.0); }

TEST(MeshExtrapolationVerification, ThesisGridWithinTheMeshLimitAndTheEstimateBoundsTheError) {
  const SimulationSummary plain = simulate(thesis()).summary;
  const SimulationSummary s = simulate(thesis({"numerics.mesh_extrapolation = true"})).summary;
  ASSERT_TRUE(plain.converged()) << plain.message;
  ASSERT_TRUE(s.converged()) << s.message;
  const double dh = deviation(s.min_film_m, kLimitMinFilm_m);
  const double dp = deviation(s.power_total_W, kLimitPowerTotal_W);
  EXPECT_LT(dh, 1e-3) << s.min_film_m;
  EXPECT_LT(dp, 5e-4) << s.power_total_W;
  // The extrapolation improves on the plain grid by far (2.3 % and 0.09 % there).
  EXPECT_LT(dh, 0.1 * deviation(plain.min_film_m, kLimitMinFilm_m));
  EXPECT_LT(dp, 0.1 * deviation(plain.power_total_W, kLimitPowerTotal_W));
  // The estimates bound the actual errors and are not vacuous: below the plain
  // grid's error.
  ASSERT_TRUE(std::isfinite(s.min_film_mesh_error));
  ASSERT_TRUE(std::isfinite(s.power_total_mesh_error));
  EXPECT_GT(s.min_film_mesh_error, dh);
  EXPECT_GT(s.power_total_mesh_error, dp);
  EXPECT_LT(s.min_film_mesh_error, deviation(plain.min_film_m, kLimitMinFilm_m));
  EXPECT_LT(s.power_total_mesh_error, deviation(plain.power_total_W, kLimitPowerTotal_W));
  // The figures of the summary.
  EXPECT_EQ(figure_value(Figure::min_film_mesh_error, s), s.min_film_mesh_error);
  EXPECT_TRUE(std::isnan(figure_value(Figure::min_film_mesh_error, plain)));
  // The indicated power does not depend on the grid; the work is both grids'.
  EXPECT_EQ(s.indicated_power_W, plain.indicated_power_W);
  EXPECT_GT(s.film_evaluations, plain.film_evaluations);
}

// The second order assumed, observed on the thesis grid, its refinement and
// the refinement's refinement (62 x 41), and the extrapolated figures are the
// formula applied to the two plain runs.
TEST(MeshExtrapolationVerification, SecondOrderObservedOnThreeGrids) {
  const PistonModelOptions coarse = thesis();
  const PistonModelOptions medium = refined_mesh_options(coarse);
  const PistonModelOptions fine = refined_mesh_options(medium);
  const SimulationSummary c = simulate(coarse).summary;
  const SimulationSummary m = simulate(medium).summary;
  const SimulationSummary f = simulate(fine).summary;
  ASSERT_TRUE(c.converged() && m.converged() && f.converged());
  const double p_film = observed_order(c.min_film_m, m.min_film_m, f.min_film_m, 2.0);
  const double p_power = observed_order(c.power_total_W, m.power_total_W, f.power_total_W, 2.0);
  // Observed: 1.75 (h_min) and 1.70 (P_total), the thesis grid short of the
  // asymptotic range; a first-order error would give about 1.
  EXPECT_NEAR(p_film, kMeshOrder, 0.4);
  EXPECT_NEAR(p_power, kMeshOrder, 0.4);
  // The extrapolation of the finer pair agrees with the thesis-grid one within
  // the latter's estimate.
  PistonModelOptions extrapolated = coarse;
  extrapolated.numerics.mesh_extrapolation = true;
  const SimulationSummary e = simulate(extrapolated).summary;
  ASSERT_TRUE(e.converged());
  EXPECT_EQ(e.min_film_m, richardson_extrapolate(c.min_film_m, m.min_film_m, 2.0, 2.0));
  EXPECT_EQ(e.power_total_W, richardson_extrapolate(c.power_total_W, m.power_total_W, 2.0, 2.0));
  EXPECT_EQ(e.head_land_flow_m3_per_s,
            richardson_extrapolate(c.head_land_flow_m3_per_s, m.head_land_flow_m3_per_s, 2.0, 2.0));
  EXPECT_EQ(e.min_film_crank_deg, m.min_film_crank_deg);  // locations: the refined grid's
  EXPECT_EQ(e.min_film_xi_m, m.min_film_xi_m);
  const double h_fine = richardson_extrapolate(m.min_film_m, f.min_film_m, 2.0, 2.0);
  const double p_fine = richardson_extrapolate(m.power_total_W, f.power_total_W, 2.0, 2.0);
  EXPECT_LT(deviation(e.min_film_m, h_fine), e.min_film_mesh_error);
  EXPECT_LT(deviation(e.power_total_W, p_fine), e.power_total_mesh_error);
  RecordProperty("observed_order_h_min", std::to_string(p_film));
  RecordProperty("observed_order_P_total", std::to_string(p_power));
  std::printf(
      "observed order: h_min %.3f, P_total %.3f; extrapolated from the finer pair: "
      "h_min %.6g um, P_total %.7g W\n",
      p_film, p_power, h_fine * 1e6, p_fine);
}

// The evaluator (the design layer) with the key set: ok, the error figures
// finite; without it they are absent and the design still ok.
TEST(MeshExtrapolationVerification, TheEvaluatorReportsTheEstimates) {
  const std::string path = std::string(PISTONOPT_SOURCE_DIR "/configs/base.toml");
  for (const bool on : {false, true}) {
    ModelConfig config = load_model_config(
        path, {"numerics.grid = thesis",
               std::string("numerics.mesh_extrapolation = ") + (on ? "true" : "false")});
    const PistonEvaluator evaluator(config, {});
    const EvaluatorResult r = evaluator({});
    ASSERT_TRUE(r.ok) << r.reason;
    for (const char* figure : {"min_film_mesh_error", "power_total_mesh_error"}) {
      ASSERT_EQ(r.figures.count(figure), on ? 1u : 0u) << figure;
      if (on) {
        EXPECT_TRUE(std::isfinite(r.figures.at(figure)));
      }
    }
  }
}

}  // namespace
}  // namespace pistonopt
