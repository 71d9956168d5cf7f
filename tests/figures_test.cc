// The figure table: every figure read from the field of SimulationSummary its
// name and unit say, physical figures absent without a completed cycle, and
// unique names.
#include "optim/figures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <set>
#include <string>

namespace pistonopt {
namespace {

SimulationSummary distinct_summary() {
  SimulationSummary s;
  s.status = SimulationStatus::converged;
  s.power_hydrodynamic_W = 1.5;
  s.power_boundary_W = 2.5;
  s.power_total_W = 4.0;
  s.wear_rate_m3_per_s = 3e-19;
  s.min_film_m = 2.25e-6;
  s.min_film_crank_deg = 181.5;
  s.min_film_xi_m = 16.5e-3;
  s.min_film_theta_deg = 175.0;
  s.contact_fraction = 0.125;
  s.head_land_flow_m3_per_s = 1.25e-9;
  s.cycles = 7;
  s.shooting_iterations = 5;
  s.newton_iterations = 3504;
  s.steps_per_cycle = 720;
  s.coarse_cycles = 6;
  s.steps_integrated = 1620;
  s.film_evaluations = 2052;
  s.film_jacobians = 1906;
  s.periodic_residual = 1.7e-6;
  s.wall_time_s = 0.068;
  s.min_film_mesh_error = 0.0057;
  s.power_total_mesh_error = 6.5e-5;
  s.mass_balance_error = 2e-14;
  s.content_periodic_residual = 3e-6;
  return s;
}

TEST(Figures, EachReadsItsOwnFieldInItsUnit) {
  const SimulationSummary s = distinct_summary();
  EXPECT_EQ(figure_value(Figure::power_hydrodynamic, s), 1.5);
  EXPECT_EQ(figure_value(Figure::power_boundary, s), 2.5);
  EXPECT_EQ(figure_value(Figure::power_total, s), 4.0);
  EXPECT_EQ(figure_value(Figure::wear_rate, s), 3e-19);
  EXPECT_DOUBLE_EQ(figure_value(Figure::min_film, s), 2.25);        // um
  EXPECT_DOUBLE_EQ(figure_value(Figure::min_film_xi, s), 16.5);     // mm
  EXPECT_DOUBLE_EQ(figure_value(Figure::head_land_flow, s), 1.25);  // mm^3/s
  EXPECT_EQ(figure_value(Figure::min_film_crank, s), 181.5);
  EXPECT_EQ(figure_value(Figure::min_film_theta, s), 175.0);
  EXPECT_EQ(figure_value(Figure::contact_fraction, s), 0.125);
  EXPECT_EQ(figure_value(Figure::cycles, s), 7);
  EXPECT_EQ(figure_value(Figure::shooting_iterations, s), 5);
  EXPECT_EQ(figure_value(Figure::newton_iterations, s), 3504);
  EXPECT_EQ(figure_value(Figure::steps_per_cycle, s), 720);
  EXPECT_EQ(figure_value(Figure::coarse_cycles, s), 6);
  EXPECT_EQ(figure_value(Figure::steps_integrated, s), 1620);
  EXPECT_EQ(figure_value(Figure::film_evaluations, s), 2052);
  EXPECT_EQ(figure_value(Figure::film_jacobians, s), 1906);
  EXPECT_EQ(figure_value(Figure::periodic_residual, s), 1.7e-6);
  EXPECT_EQ(figure_value(Figure::wall_time, s), 0.068);
}

TEST(Figures, NamesAreUniqueCarryTheirUnitAndFindTheirFigure) {
  std::set<std::string> names;
  for (const FigureSpec& spec : figure_table()) {
    SCOPED_TRACE(spec.name);
    EXPECT_TRUE(names.insert(spec.name).second);
    EXPECT_EQ(find_figure(spec.name), spec.id);
    EXPECT_EQ(&figure_spec(spec.id), &spec);
    const std::string name = spec.name, unit = spec.unit;
    if (unit != "-") {
      EXPECT_EQ(name.substr(name.size() - unit.size()), unit);
    }
  }
  EXPECT_FALSE(find_figure("power_total").has_value());
}

// docs/user-guide.md's table of the summary's keys has a row for every figure
// of the registry (a new figure is documented where users look for it).
TEST(Figures, EveryFigureHasItsRowInTheUserGuidesSummaryTable) {
  std::ifstream in(PISTONOPT_SOURCE_DIR "/docs/user-guide.md");
  ASSERT_TRUE(in) << "docs/user-guide.md";
  const std::string guide((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const FigureSpec& spec : figure_table()) {
    EXPECT_NE(guide.find("\n| `" + std::string(spec.name) + "` |"), std::string::npos)
        << spec.name << " has no row in docs/user-guide.md's summary table";
  }
}

TEST(Figures, OnlyPhysicalFiguresCanBeOptimised) {
  const auto physical = physical_figure_names();
  const std::set<std::string> set(physical.begin(), physical.end());
  EXPECT_TRUE(set.count("power_total_W"));
  EXPECT_TRUE(set.count("min_film_um"));
  EXPECT_TRUE(set.count("wear_rate_m3_per_s"));
  for (const char* counter :
       {"newton_iterations", "film_jacobians", "wall_time_s", "cycles", "periodic_residual"}) {
    EXPECT_FALSE(set.count(counter)) << counter;
  }
}

TEST(Figures, TheMeshErrorAndOilBalanceFiguresAreOptionalSolverFigures) {
  // Not extrapolated, not mass-conserving: no estimate, no oil balance.
  const SimulationSummary plain;
  const Figure optional[] = {Figure::min_film_mesh_error, Figure::power_total_mesh_error,
                             Figure::mass_balance_error, Figure::content_periodic_residual};
  for (const Figure f : optional) {
    EXPECT_TRUE(figure_optional(f));
    EXPECT_EQ(figure_spec(f).kind, FigureKind::solver);
    EXPECT_TRUE(std::isnan(figure_value(f, plain)));
  }
  // Without a value they are left out of the figures by name.
  EXPECT_EQ(summary_figures(plain).count("min_film_mesh_error"), 0u);
  EXPECT_EQ(summary_figures(plain).count("mass_balance_error"), 0u);
  EXPECT_EQ(summary_figures(plain).size(), figure_table().size() - std::size(optional));
  const SimulationSummary s = distinct_summary();
  EXPECT_EQ(figure_value(Figure::min_film_mesh_error, s), 0.0057);
  EXPECT_EQ(figure_value(Figure::power_total_mesh_error, s), 6.5e-5);
  EXPECT_EQ(figure_value(Figure::mass_balance_error, s), 2e-14);
  EXPECT_EQ(figure_value(Figure::content_periodic_residual, s), 3e-6);
  for (const FigureSpec& spec : figure_table()) {
    if (std::find(std::begin(optional), std::end(optional), spec.id) == std::end(optional)) {
      EXPECT_FALSE(figure_optional(spec.id)) << spec.name;
    }
  }
}

TEST(Figures, PhysicalFiguresAreNaNWithoutACompletedCycle) {
  SimulationSummary s = distinct_summary();
  s.status = SimulationStatus::numerical_failure;
  EXPECT_TRUE(std::isnan(figure_value(Figure::power_total, s)));
  EXPECT_TRUE(std::isnan(figure_value(Figure::min_film, s)));
  EXPECT_EQ(figure_value(Figure::cycles, s), 7);  // counters still count
  s.status = SimulationStatus::not_converged;
  EXPECT_EQ(figure_value(Figure::power_total, s), 4.0);
  EXPECT_EQ(summary_figures(s).size(), figure_table().size());
}

}  // namespace
}  // namespace pistonopt
