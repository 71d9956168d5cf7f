#include "optim/operating_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "app/config.h"
#include "optim/piston_evaluator.h"

namespace pistonopt {
namespace {

namespace fs = std::filesystem;

OperatingPoint point(const std::string& name, double weight) {
  OperatingPoint p;
  p.name = name;
  p.weight = weight;
  return p;
}

EvaluatorResult converged(double power, double film) {
  EvaluatorResult r;
  r.ok = true;
  r.status = DesignStatus::converged;
  r.figures = {{"power_total_W", power}, {"min_film_um", film}, {"min_film_crank_deg", 180.0}};
  return r;
}

TEST(OperatingMap, PointFiguresAreNamedByThePoint) {
  EXPECT_EQ(point_figure("low", "power_total_W"), "low.power_total_W");
  const auto split = split_point_figure("low.min_film_um");
  ASSERT_TRUE(split.has_value());
  EXPECT_EQ(split->first, "low");
  EXPECT_EQ(split->second, "min_film_um");
  EXPECT_FALSE(split_point_figure("min_film_um").has_value());
  EXPECT_FALSE(split_point_figure(".min_film_um").has_value());
  EXPECT_FALSE(split_point_figure("low.").has_value());
  EXPECT_EQ(parse_point_aggregate("max"), PointAggregate::max);
  EXPECT_EQ(parse_point_aggregate("weighted_mean"), PointAggregate::weighted_mean);
  EXPECT_FALSE(parse_point_aggregate("mean").has_value());
}

// Weights 1 and 3: the mean is (1 f_1 + 3 f_2) / 4, the maximum the larger.
TEST(OperatingMap, PlainFiguresAreTheWeightedMeanOrTheMaximum) {
  const std::vector<OperatingPoint> points = {point("low", 1.0), point("high", 3.0)};
  const std::vector<EvaluatorResult> results = {converged(2.0, 1.9), converged(6.0, 1.1)};
  const EvaluatorResult mean = combine_points(points, results, PointAggregate::weighted_mean);
  ASSERT_TRUE(mean.ok);
  EXPECT_EQ(mean.status, DesignStatus::converged);
  EXPECT_DOUBLE_EQ(mean.figures.at("power_total_W"), (2.0 + 3.0 * 6.0) / 4.0);
  EXPECT_DOUBLE_EQ(mean.figures.at("min_film_um"), (1.9 + 3.0 * 1.1) / 4.0);
  EXPECT_EQ(mean.figures.at("low.power_total_W"), 2.0);
  EXPECT_EQ(mean.figures.at("high.min_film_um"), 1.1);
  EXPECT_EQ(mean.figures.at("low.min_film_crank_deg"), 180.0);
  EXPECT_EQ(mean.figures.count("min_film_crank_deg"), 0u);  // a location is a point's only
  const EvaluatorResult max = combine_points(points, results, PointAggregate::max);
  EXPECT_EQ(max.figures.at("power_total_W"), 6.0);
  EXPECT_EQ(max.figures.at("min_film_um"), 1.9);
}

// A design that fails at one point fails, naming the point; the figures of the
// points that ran are kept, no plain figure is made up.
TEST(OperatingMap, AFailureAtOnePointIsTheDesignsNamingThePoint) {
  const std::vector<OperatingPoint> points = {point("low", 1.0), point("high", 1.0)};
  EvaluatorResult failed;
  failed.status = DesignStatus::numerical_failure;
  failed.reason = "Newton failed at 176 deg";
  const EvaluatorResult r =
      combine_points(points, {converged(2.0, 1.9), failed}, PointAggregate::weighted_mean);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.status, DesignStatus::numerical_failure);
  EXPECT_EQ(r.reason, "at operating point high: Newton failed at 176 deg");
  EXPECT_EQ(r.figures.at("low.power_total_W"), 2.0);
  EXPECT_EQ(r.figures.count("power_total_W"), 0u);
  EXPECT_THROW((void)combine_points(points, {failed}, PointAggregate::max), std::invalid_argument);
}

TEST(OperatingMap, EveryConstraintHoldsAtEveryPoint) {
  FigureConstraint film{"min_film_um", false, 1.5, "why", 0.0};
  FigureConstraint wear{"wear_rate_m3_per_s", true, 6e-20, "why", 0.0};
  const auto each = constraints_at_points({film, wear}, {point("low", 1.0), point("high", 2.0)});
  ASSERT_EQ(each.size(), 4u);
  EXPECT_EQ(each[0].figure, "low.min_film_um");
  EXPECT_EQ(each[1].figure, "high.min_film_um");
  EXPECT_EQ(each[2].figure, "low.wear_rate_m3_per_s");
  EXPECT_EQ(each[3].figure, "high.wear_rate_m3_per_s");
  EXPECT_FALSE(each[1].upper);
  EXPECT_EQ(each[1].limit, 1.5);
  EXPECT_EQ(each[3].reason, "why");
}

const std::string kBase = (fs::path(PISTONOPT_SOURCE_DIR) / "configs" / "base.toml").string();
const std::vector<std::string> kCoarse = {
    "numerics.axial_nodes = 9", "numerics.circumferential_nodes = 5", "numerics.step_deg = 2"};
const std::vector<DesignVariable> kVariables = {{"groove.width_mm", "mm", 1.0, 8.0, 2.82}};

OperatingPoint at_speed(const std::string& name, double weight, double rpm) {
  OperatingPoint p = point(name, weight);
  p.sets = {"crank.speed_rpm = " + std::to_string(rpm)};
  std::vector<std::string> overrides = kCoarse;
  overrides.push_back(p.sets.front());
  p.model = load_model_config(kBase, overrides);
  return p;
}

// Each point's figures are those of the piston simulation of that point's
// config, bit for bit, and the plain figures their weighted mean.
TEST(OperatingMap, EachPointIsThePistonSimulationOfItsConfig) {
  const std::vector<OperatingPoint> points = {at_speed("low", 0.6, 1600),
                                              at_speed("high", 0.4, 4500)};
  const OperatingMapEvaluator map(points, kVariables, PointAggregate::weighted_mean);
  const std::vector<double> x = {3.5};
  const EvaluatorResult r = map(x);
  ASSERT_TRUE(r.ok) << r.reason;
  const EvaluatorResult low = PistonEvaluator(points[0].model, kVariables)(x);
  const EvaluatorResult high = PistonEvaluator(points[1].model, kVariables)(x);
  ASSERT_TRUE(low.ok && high.ok);
  for (const auto& [figure, value] : low.figures) {
    if (figure == "wall_time_s") continue;  // of the run, not of the design
    EXPECT_EQ(r.figures.at("low." + figure), value) << figure;
    EXPECT_EQ(r.figures.at("high." + figure), high.figures.at(figure)) << figure;
  }
  const double mean =
      (0.6 * low.figures.at("power_total_W") + 0.4 * high.figures.at("power_total_W")) /
      (0.6 + 0.4);
  EXPECT_NEAR(r.figures.at("power_total_W"), mean, 1e-14 * mean);
  // The speeds differ, so do the points: the map is not one simulation twice.
  EXPECT_GT(high.figures.at("power_total_W"), 1.5 * low.figures.at("power_total_W"));
}

TEST(OperatingMap, ABadMapIsRefused) {
  EXPECT_THROW(OperatingMapEvaluator({}, kVariables, PointAggregate::max), std::invalid_argument);
  OperatingPoint a = at_speed("a", 1.0, 3000);
  EXPECT_THROW(OperatingMapEvaluator({a, a}, kVariables, PointAggregate::max),
               std::invalid_argument);
  a.weight = 0.0;
  EXPECT_THROW(OperatingMapEvaluator({a}, kVariables, PointAggregate::max), std::invalid_argument);
}

}  // namespace
}  // namespace pistonopt
