// Golden figures: the physical figures of the shipped base configs on the
// default and the thesis grid, as the model gives them now, to 1e-9 relative.
// A change of the numbers (a new discretisation, another default) must show up
// here and be accepted deliberately: update the values below with
//   build/pistonopt simulate configs/CONFIG.toml --json --set numerics.grid=GRID
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "app/config.h"
#include "model/piston_simulation.h"
#include "optim/figures.h"

namespace pistonopt {
namespace {

struct GoldenFigure {
  const char* name;
  double value;
};

struct GoldenCase {
  const char* config;
  const char* grid;
  std::vector<GoldenFigure> figures;
};

// clang-format off
const std::vector<GoldenCase> kGolden = {
    {"base.toml", "custom", {
        {"power_hydrodynamic_W", 2.6823131483398486},
        {"power_boundary_W", 5.2543125411524863e-11},
        {"power_total_W", 2.682313148392392},
        {"wear_rate_m3_per_s", 2.6271562705762484e-25},
        {"min_film_um", 2.291872817639851},
        {"min_film_crank_deg", 0.5},
        {"min_film_xi_mm", 16.57},
        {"min_film_theta_deg", 180.0},
        {"contact_fraction", 0.0},
        {"head_land_flow_mm3_per_s", 1.1931043644790174},
    }},
    {"base.toml", "thesis", {
        {"power_hydrodynamic_W", 2.6803734747344996},
        {"power_boundary_W", 3.212611631636683e-11},
        {"power_total_W", 2.680373474766626},
        {"wear_rate_m3_per_s", 1.6063058158183432e-25},
        {"min_film_um", 2.3309705847873405},
        {"min_film_crank_deg", 0.5},
        {"min_film_xi_mm", 16.57},
        {"min_film_theta_deg", 180.0},
        {"contact_fraction", 0.0},
        {"head_land_flow_mm3_per_s", 1.1699075384775746},
    }},
    {"base_table.toml", "custom", {
        {"power_hydrodynamic_W", 2.682317779803966},
        {"power_boundary_W", 5.2606274371564556e-11},
        {"power_total_W", 2.6823177798565725},
        {"wear_rate_m3_per_s", 2.6303137185782217e-25},
        {"min_film_um", 2.291587550793177},
        {"min_film_crank_deg", 0.5},
        {"min_film_xi_mm", 16.57},
        {"min_film_theta_deg", 180.0},
        {"contact_fraction", 0.0},
        {"head_land_flow_mm3_per_s", 1.1929901707903192},
    }},
    {"base_table.toml", "thesis", {
        {"power_hydrodynamic_W", 2.680378109868513},
        {"power_boundary_W", 3.216126356104045e-11},
        {"power_total_W", 2.6803781099006745},
        {"wear_rate_m3_per_s", 1.6080631780520237e-25},
        {"min_film_um", 2.330671951883823},
        {"min_film_crank_deg", 0.5},
        {"min_film_xi_mm", 16.57},
        {"min_film_theta_deg", 180.0},
        {"contact_fraction", 0.0},
        {"head_land_flow_mm3_per_s", 1.1697939068875682},
    }},
};
// clang-format on

TEST(GoldenFigures, ShippedBaseConfigsOnBothGrids) {
  const std::filesystem::path configs = std::filesystem::path(PISTONOPT_SOURCE_DIR) / "configs";
  for (const GoldenCase& golden : kGolden) {
    SCOPED_TRACE(std::string(golden.config) + " on the " + golden.grid + " grid");
    const PistonModelOptions options = load_config((configs / golden.config).string(),
                                                   {std::string("numerics.grid = ") + golden.grid});
    const SimulationSummary summary = simulate(options).summary;
    ASSERT_TRUE(summary.converged()) << summary.message;
    for (const GoldenFigure& figure : golden.figures) {
      const double value = figure_value(*find_figure(figure.name), summary);
      // Figures that are exactly zero or sit on a node (angles, positions) match exactly.
      const double tolerance = 1e-9 * std::abs(figure.value);
      EXPECT_NEAR(value, figure.value, tolerance) << figure.name;
    }
  }
}

}  // namespace
}  // namespace pistonopt
