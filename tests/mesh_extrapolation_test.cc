// Richardson extrapolation to the mesh limit (model/mesh_extrapolation.h): the
// formula, the refined grid and how a failed run is reported.
#include "model/mesh_extrapolation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/config.h"
#include "model/piston_mesh.h"

namespace pistonopt {
namespace {

TEST(MeshExtrapolation, ExactForAQuadraticInTheSpacing) {
  // f(h) = a + b h^2: the extrapolation from h and h/2 is a to round-off, the
  // estimate is the error of f(h/2) exactly.
  for (const double b : {3.0, -0.7, 1e-4}) {
    const double a = 2.27927, h = 0.125;
    const auto f = [&](double x) { return a + b * x * x; };
    EXPECT_NEAR(richardson_extrapolate(f(h), f(h / 2), 2.0, 2.0), a, 1e-15 * a) << b;
    EXPECT_NEAR(richardson_error_estimate(f(h), f(h / 2), 2.0, 2.0), std::abs(f(h / 2) - a),
                1e-15 * a)
        << b;
    // Another ratio and order: f(h) = a + b h^3 from h and h/3.
    const auto g = [&](double x) { return a + b * x * x * x; };
    EXPECT_NEAR(richardson_extrapolate(g(h), g(h / 3), 3.0, 3.0), a, 1e-15 * a) << b;
  }
}

TEST(MeshExtrapolation, SecondOrderLeavesAThirdOrderError) {
  // f(h) = a + b h^2 + c h^3: the extrapolated error falls by 8 per halving,
  // and the estimate bounds the error of the extrapolated value.
  const double a = 1.0, b = 0.5, c = 0.3;
  const auto f = [&](double x) { return a + b * x * x + c * x * x * x; };
  double previous = 0.0;
  for (const double h : {0.4, 0.2, 0.1, 0.05}) {
    const double error = std::abs(richardson_extrapolate(f(h), f(h / 2), 2.0, 2.0) - a);
    EXPECT_LT(error, richardson_error_estimate(f(h), f(h / 2), 2.0, 2.0)) << h;
    if (previous > 0.0) {
      EXPECT_NEAR(previous / error, 8.0, 1e-9) << h;
    }
    previous = error;
  }
}

TEST(MeshExtrapolation, ObservedOrderOfThreeGrids) {
  const auto f = [](double h) { return 4.0 - 2.0 * h * h; };
  EXPECT_NEAR(observed_order(f(0.2), f(0.1), f(0.05), 2.0), 2.0, 1e-12);
  const auto g = [](double h) { return 1.0 + h; };
  EXPECT_NEAR(observed_order(g(0.2), g(0.1), g(0.05), 2.0), 1.0, 1e-12);
  EXPECT_TRUE(std::isnan(observed_order(1.0, 0.5, 0.6, 2.0)));  // oscillating
  EXPECT_TRUE(std::isnan(observed_order(1.0, 1.0, 1.0, 2.0)));
}

// Every node of the grid is a node of the refinement, and each interval of the
// grid is two of the refinement: on both lands with a groove, and without one.
void expect_refinement(const PistonModelOptions& options) {
  const PistonModelOptions refined = refined_mesh_options(options);
  EXPECT_FALSE(refined.numerics.mesh_extrapolation);
  refined.validate();
  const auto mesh = [](const PistonModelOptions& o) {
    return PistonMesh(o.piston, o.groove, o.model,
                      MeshOptions{o.numerics.axial_nodes, o.numerics.circumferential_nodes,
                                  o.numerics.skirt_land_intervals});
  };
  const PistonMesh coarse = mesh(options), fine = mesh(refined);
  const std::vector<double>& xc = coarse.xi();
  const std::vector<double>& xf = fine.xi();
  const int groove = coarse.has_groove() ? coarse.groove_low_index() : -1;
  std::size_t k = 0;
  for (std::size_t i = 0; i < xc.size(); ++i) {
    ASSERT_LT(k, xf.size());
    EXPECT_NEAR(xf[k], xc[i], 1e-15) << "node " << i;
    if (i + 1 == xc.size()) break;
    if (static_cast<int>(i) == groove) {
      EXPECT_EQ(static_cast<int>(k), fine.groove_low_index());
      EXPECT_EQ(static_cast<int>(k) + 1, fine.groove_high_index());
      k += 1;  // the groove: one interval on either grid
    } else {
      EXPECT_NEAR(xf[k + 1], 0.5 * (xc[i] + xc[i + 1]), 1e-15) << "interval " << i;
      k += 2;
    }
  }
  EXPECT_EQ(k + 1, xf.size());
  ASSERT_EQ(coarse.patches().size(), fine.patches().size());
  for (std::size_t p = 0; p < coarse.patches().size(); ++p) {
    EXPECT_EQ(fine.patches()[p].n_theta, 2 * coarse.patches()[p].n_theta - 1);
    EXPECT_NEAR(fine.patches()[p].dtheta_rad, 0.5 * coarse.patches()[p].dtheta_rad, 1e-15);
    EXPECT_EQ(fine.patches()[p].theta0_rad, coarse.patches()[p].theta0_rad);
  }
}

TEST(MeshExtrapolation, TheRefinementHalvesEverySpacingAndKeepsEveryNode) {
  PistonModelOptions o = load_config(std::string(PISTONOPT_SOURCE_DIR "/configs/base.toml"));
  o.numerics.axial_nodes = 17;  // 15 land intervals: 8 on the skirt land, 7 on the head land
  o.numerics.circumferential_nodes = 11;
  {
    SCOPED_TRACE("thesis grid with the groove");
    expect_refinement(o);
    const PistonModelOptions r = refined_mesh_options(o);
    EXPECT_EQ(r.numerics.axial_nodes, 32);
    EXPECT_EQ(r.numerics.skirt_land_intervals, 16);
    EXPECT_EQ(r.numerics.circumferential_nodes, 21);
  }
  {
    SCOPED_TRACE("skirt land intervals given");
    PistonModelOptions given = o;
    given.numerics.skirt_land_intervals = 5;
    expect_refinement(given);
  }
  {
    SCOPED_TRACE("no groove");
    PistonModelOptions plain = o;
    plain.groove.enabled = false;
    expect_refinement(plain);
    EXPECT_EQ(refined_mesh_options(plain).numerics.axial_nodes, 33);
  }
  {
    SCOPED_TRACE("single patch");
    PistonModelOptions single = o;
    single.model.patches = PatchLayout::single_patch;
    expect_refinement(single);
  }
}

TEST(MeshExtrapolation, ARunThatDoesNotConvergeIsReportedAsItIsNotExtrapolated) {
  PistonModelOptions o = load_config(std::string(PISTONOPT_SOURCE_DIR "/configs/base.toml"),
                                     {"numerics.axial_nodes=9", "numerics.circumferential_nodes=5",
                                      "numerics.step_deg=2", "numerics.max_cycles=1"});
  const PistonModelOptions plain = o;
  o.numerics.mesh_extrapolation = true;
  const SimulationSummary s = simulate(o).summary;
  const SimulationSummary p = simulate(plain).summary;
  ASSERT_FALSE(p.converged());
  EXPECT_EQ(s.status, p.status);
  EXPECT_NE(s.message.find("mesh extrapolation: grid 9 x 5"), std::string::npos) << s.message;
  EXPECT_EQ(s.min_film_m, p.min_film_m);  // the chosen grid's figures, as they are
  EXPECT_EQ(s.power_total_W, p.power_total_W);
  EXPECT_EQ(s.cycles, p.cycles);  // the refined grid was not simulated
  EXPECT_TRUE(std::isnan(s.min_film_mesh_error));
  EXPECT_TRUE(std::isnan(s.power_total_mesh_error));
}

TEST(MeshExtrapolation, ARefinementBeyondTheModelsLimitsIsInvalidInput) {
  PistonModelOptions o = load_config(std::string(PISTONOPT_SOURCE_DIR "/configs/base.toml"));
  o.numerics.circumferential_nodes = ModelLimits::kMaxNodes;
  o.numerics.axial_nodes = 5;
  o.numerics.mesh_extrapolation = true;
  EXPECT_THROW(simulate(o), std::invalid_argument);
}

}  // namespace
}  // namespace pistonopt
