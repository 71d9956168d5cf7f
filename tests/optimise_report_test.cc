#include "app/report/optimise_report.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "app/config.h"
#include "app/optimise_config.h"
#include "model/piston_simulation.h"
#include "optim/piston_evaluator.h"

namespace pistonopt {
namespace {

namespace fs = std::filesystem;

const fs::path kConfigDir = fs::path(PISTONOPT_SOURCE_DIR) / "configs";

const std::string kProblem = R"(
[[variable]]
key = "groove.edge_from_skirt_mm"
lower = 2
upper = 12
[[variable]]
key = "groove.width_mm"
lower = 1
upper = 8
[objective]
figure = "power_total_W"
[[constraint]]
figure = "min_film_um"
min = 1.5
reason = "full film above 3 sigma"
[lands]
skirt_min_mm = 2
head_min_mm = 2
reason = "sealing and guidance"
)";

const std::string kCoarseSet =
    "set = [\"numerics.axial_nodes = 9\", \"numerics.circumferential_nodes = 5\", "
    "\"numerics.step_deg = 2\"]\n";

class OptimiseReport : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("pistonopt_report_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }

  static OptimiseConfig config(const std::string& head, const std::string& base_dir = kConfigDir) {
    return load_optimise_config_string(head + kProblem, base_dir, {}, "opt.toml");
  }

  // Evaluations of the piston as a DesignProblem would make them.
  static OptimiseOutcome outcome(const OptimiseConfig& c, const std::vector<double>& best_x) {
    const PistonEvaluator evaluator(c.base_model, c.variables);
    DesignProblem problem(c.variables, c.objective, c.constraints, c.linear_constraints, evaluator);
    OptimiseOutcome o;
    o.baseline = problem.evaluate(problem.initial());
    o.result.driver = "test";
    o.result.status = OptimiserStatus::converged;
    o.result.message = "a message";
    const Evaluation best = problem.evaluate(best_x);
    if (best.feasible) o.result.best = best;
    (void)problem.evaluate({12.0, 8.0});  // an invalid design
    o.evaluations = problem.evaluations();
    o.simulations = problem.simulations();
    return o;
  }

  fs::path dir_;
};

std::string read(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// best.toml is a complete config: simulating it gives the optimum's figures bitwise.
TEST_F(OptimiseReport, BestTomlReproducesTheOptimum) {
  const OptimiseConfig c = config("base = \"base.toml\"\n" + kCoarseSet);
  const std::vector<double> x = {5.0 + 1.0 / 3.0, 4.2};
  const EvaluatorResult expected = PistonEvaluator(c.base_model, c.variables)(x);
  ASSERT_TRUE(expected.ok);
  const fs::path out = dir_ / "out";
  fs::create_directories(out);
  write_file_atomic(out / "best.toml", best_config_toml(c, x, out));
  const PistonModelOptions options = load_config((out / "best.toml").string());
  EXPECT_EQ(options.groove.edge_from_skirt_m, x[0] * 1e-3);
  EXPECT_EQ(options.numerics.axial_nodes, 9);
  const SimulationSummary s = simulate(options).summary;
  EXPECT_EQ(s.power_total_W, expected.figures.at("power_total_W"));
  EXPECT_EQ(s.min_film_m * 1e6, expected.figures.at("min_film_um"));
  const std::string text = read(out / "best.toml");
  EXPECT_NE(text.find("edge_from_skirt_mm = 5.333333333333333"), std::string::npos) << text;
  EXPECT_NE(text.find("width_mm = 4.2\n"), std::string::npos);
  EXPECT_NE(text.find("\n[piston]\n"), std::string::npos);
}

// The grid preset given by set replaces the node counts of the file, as for --set.
TEST_F(OptimiseReport, BestTomlKeepsTheGridPresetSemantics) {
  const OptimiseConfig thesis =
      config("base = \"base.toml\"\nset = [\"numerics.grid = thesis\"]\n");
  write_file_atomic(dir_ / "thesis.toml", best_config_toml(thesis, {7.04, 2.82}, dir_));
  const PistonModelOptions a = load_config((dir_ / "thesis.toml").string());
  EXPECT_EQ(a.numerics.axial_nodes, 17);
  EXPECT_EQ(a.numerics.circumferential_nodes, 11);

  // A base file with the preset, node counts from set: the counts win.
  std::string base = read(kConfigDir / "base.toml");
  base.replace(base.find("grid = \"custom\""), 15, "grid = \"thesis\"");
  base.erase(base.find("axial_nodes = 33\n"), 17);
  base.erase(base.find("circumferential_nodes = 21\n"), 27);
  std::ofstream(dir_ / "thesis_base.toml") << base;
  const OptimiseConfig counts =
      config("base = \"thesis_base.toml\"\nset = [\"numerics.axial_nodes = 9\"]\n", dir_);
  EXPECT_EQ(counts.base_options.numerics.axial_nodes, 9);
  write_file_atomic(dir_ / "counts.toml", best_config_toml(counts, {7.04, 2.82}, dir_));
  const PistonModelOptions b = load_config((dir_ / "counts.toml").string());
  EXPECT_EQ(b.numerics.axial_nodes, counts.base_options.numerics.axial_nodes);
  EXPECT_EQ(b.numerics.circumferential_nodes, counts.base_options.numerics.circumferential_nodes);
}

// A relative pressure table is found from wherever best.toml is written.
TEST_F(OptimiseReport, BestTomlFindsAPressureTable) {
  const OptimiseConfig c = config("base = \"base_table.toml\"\n" + kCoarseSet);
  ASSERT_EQ(c.base_options.pressure.source, PressureSource::table);
  const fs::path out = dir_ / "deep" / "er";
  fs::create_directories(out);
  write_file_atomic(out / "best.toml", best_config_toml(c, {6.0, 3.0}, out));
  const PistonModelOptions options = load_config((out / "best.toml").string());
  EXPECT_EQ(fs::weakly_canonical(options.pressure.table_path),
            fs::weakly_canonical(kConfigDir / "pressure_r600a_lbp.csv"));
}

TEST_F(OptimiseReport, JsonHasTheBaselineTheBestAndTheCounts) {
  const OptimiseConfig c = config("base = \"base.toml\"\n" + kCoarseSet);
  const OptimiseOutcome o = outcome(c, {5.0, 4.0});
  ASSERT_TRUE(o.result.best);
  const nlohmann::json doc = nlohmann::json::parse(optimise_json(c, o));
  for (const char* key : {"baseline", "best", "evaluations", "status", "message"}) {
    EXPECT_TRUE(doc.contains(key)) << key;
  }
  EXPECT_EQ(doc.at("evaluations").get<int>(), 3);
  EXPECT_EQ(doc.at("status").get<std::string>(), "converged");
  EXPECT_EQ(doc.at("message").get<std::string>(), "a message");
  for (const char* which : {"baseline", "best"}) {
    const nlohmann::json& e = doc.at(which);
    for (const auto& field : summary_fields(SimulationSummary{})) {
      EXPECT_TRUE(e.contains(field.key)) << which << " " << field.key;
    }
    EXPECT_TRUE(e.at("feasible").is_boolean());
    EXPECT_TRUE(e.at("feasible").get<bool>());
    EXPECT_TRUE(e.at("converged").is_boolean());
    ASSERT_EQ(e.at("design").size(), 2u);
  }
  EXPECT_EQ(doc.at("baseline").at("design").at("groove.edge_from_skirt_mm").get<double>(), 7.04);
  EXPECT_EQ(doc.at("best").at("design").at("groove.width_mm").get<double>(), 4.0);
  EXPECT_EQ(doc.at("best").at("power_total_W").get<double>(), o.result.best->objective);

  EXPECT_TRUE(doc.at("near_optimal").is_null());  // the outcome has none

  // The near-optimal set, by key.
  OptimiseOutcome flat = o;
  flat.near_optimal = near_optimal_set(o.evaluations, *o.result.best, 0.5);
  const nlohmann::json near = nlohmann::json::parse(optimise_json(c, flat)).at("near_optimal");
  EXPECT_EQ(near.at("fraction").get<double>(), 0.5);
  EXPECT_EQ(near.at("designs").get<int>(), flat.near_optimal->designs);
  const auto& width = near.at("ranges").at("groove.width_mm");
  ASSERT_EQ(width.size(), 2u);
  EXPECT_LE(width[0].get<double>(), 4.0);
  EXPECT_GE(width[1].get<double>(), 4.0);
  EXPECT_NE(near_optimal_text(c, flat).find("groove.width_mm "), std::string::npos);
  EXPECT_NE(report_markdown(c, flat).find("- near-optimal designs: within 50 % of the optimum"),
            std::string::npos);

  // The slopes at the optimum, by key and by constraint name (made-up numbers).
  OptimiseOutcome sloped = o;
  OptimumSensitivity sens;
  sens.ok = true;
  sens.objective_gradient = {0.5, -0.25};
  sens.active = {0};  // min_film_um >= 1.5
  sens.constraint_gradients = {{0.125, 2.0}};
  sens.d_objective_d_limit = {0.75};
  sens.bound_side = {0, 1};
  sens.d_objective_d_bound = {NAN, -0.25};
  sloped.sensitivity = sens;
  const nlohmann::json slopes = nlohmann::json::parse(optimise_json(c, sloped));
  EXPECT_EQ(slopes.at("gradient").at("groove.width_mm").get<double>(), -0.25);
  EXPECT_EQ(slopes.at("bound_slopes").at("groove.width_mm").at("bound").get<std::string>(),
            "upper");
  const auto& film = slopes.at("active_constraint_slopes").at("min_film_um ≥ 1.5 µm");
  EXPECT_EQ(film.at("gradient").at("groove.edge_from_skirt_mm").get<double>(), 0.125);
  EXPECT_EQ(film.at("d_objective_d_limit").get<double>(), 0.75);
  const std::vector<std::string> lines = sensitivity_lines(c, sloped);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_NE(lines[1].find("gradient of the active min_film_um ≥ 1.5 µm: d/d "
                          "groove.edge_from_skirt_mm = 0.125; d/d groove.width_mm = 2; "
                          "d power_total_W* / d limit = 0.75"),
            std::string::npos)
      << lines[1];
  EXPECT_EQ(lines[2], "raising groove.width_mm's upper bound by 1 changes power_total_W* by -0.25");

  OptimiseOutcome none = o;
  none.result.best.reset();
  none.result.status = OptimiserStatus::no_feasible_point;
  EXPECT_TRUE(nlohmann::json::parse(optimise_json(c, none)).at("best").is_null());
}

TEST_F(OptimiseReport, TableAndReportNameEveryVariableFigureAndConstraint) {
  const OptimiseConfig c = config("base = \"base.toml\"\n" + kCoarseSet);
  const OptimiseOutcome o = outcome(c, {6.57, 8.0});  // width and head land on their limits
  ASSERT_TRUE(o.result.best);
  const std::string table = comparison_table_text(c, o);
  const std::string markdown = comparison_table_markdown(c, o);
  for (const std::string& name :
       {std::string("groove.edge_from_skirt_mm"), std::string("groove.width_mm")}) {
    EXPECT_NE(table.find(name), std::string::npos) << name;
    EXPECT_NE(markdown.find(name), std::string::npos) << name;
  }
  for (const auto& figure : summary_figure_names()) {
    EXPECT_NE(table.find(figure), std::string::npos) << figure;
    EXPECT_NE(markdown.find("| " + figure), std::string::npos) << figure;
  }
  EXPECT_NE(table.find("m³/s"), std::string::npos);
  EXPECT_NE(table.find("µm"), std::string::npos);

  // The head land is 16.57 - 6.57 - 8 = 2 mm: on its limit; h_min = 1.52 um is 1.2 %
  // above its limit: not active.
  const auto limits = active_limits(c, *o.result.best);
  ASSERT_EQ(limits.size(), 2u) << ::testing::PrintToString(limits);
  EXPECT_EQ(limits[0], "groove.width_mm = 8 mm (upper bound 8)");
  EXPECT_EQ(limits[1], "head land ≥ 2 mm");
  const auto names = constraint_names(c);
  ASSERT_EQ(names.size(), 3u);
  EXPECT_EQ(names[0], "min_film_um ≥ 1.5 µm");
  EXPECT_EQ(names[1], "skirt land ≥ 2 mm");

  const std::string md = report_markdown(c, o);
  EXPECT_NE(md.find("full film above 3 sigma"), std::string::npos);
  EXPECT_NE(md.find("sealing and guidance"), std::string::npos);
  EXPECT_NE(md.find("| skirt land ≥ 2 mm | 7.04 | 6.57 | inactive |"), std::string::npos) << md;
  EXPECT_NE(md.find("| head land ≥ 2 mm | 6.71 | 2 | active |"), std::string::npos) << md;
  EXPECT_NE(md.find("status **converged**: a message"), std::string::npos);
  EXPECT_NE(md.find("invalid_design"), std::string::npos);  // every evaluation is listed
}

TEST_F(OptimiseReport, WritesTheFilesAndRemovesAStaleBestToml) {
  const OptimiseConfig c = config("base = \"base.toml\"\n" + kCoarseSet);
  OptimiseOutcome o = outcome(c, {5.0, 4.0});
  const auto written = write_optimise_results(dir_, c, o);
  EXPECT_EQ(written.size(), 3u);
  for (const char* name : {"best.toml", "report.md", "optimise.json"}) {
    EXPECT_TRUE(fs::exists(dir_ / name)) << name;
  }
  o.result.best.reset();
  (void)write_optimise_results(dir_, c, o);
  EXPECT_FALSE(fs::exists(dir_ / "best.toml"));
  EXPECT_TRUE(fs::exists(dir_ / "report.md"));
}

TEST_F(OptimiseReport, PlotsTheConvergenceAndTheFilms) {
  const OptimiseConfig c = config("base = \"base.toml\"\n" + kCoarseSet);
  const OptimiseOutcome o = outcome(c, {5.0, 4.0});
  const PistonEvaluator evaluator(c.base_model, c.variables);
  const DesignRun baseline = evaluator.run(o.baseline.x);
  const DesignRun best = evaluator.run(o.result.best->x);
  const PlotReport plots = write_optimise_plots(dir_, c, o, &baseline, &best);
  // convergence.csv: one row per evaluation, the running best feasible.
  const std::string csv = read(dir_ / "convergence.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
  EXPECT_NE(csv.find("3,NaN,0,"), std::string::npos) << csv;  // the invalid design
  EXPECT_TRUE(fs::exists(dir_ / "baseline" / "cycle.csv"));
  EXPECT_TRUE(fs::exists(dir_ / "best" / "summary.json"));
  if (!gnuplot_available()) GTEST_SKIP() << "gnuplot not installed";
  EXPECT_TRUE(plots.ok) << plots.message;
  for (const char* name : {"convergence.png", "films.png", "min_film.png"}) {
    EXPECT_GT(fs::file_size(dir_ / name), 1000u) << name;
  }
  // The objective's axis in words with its unit; the corner panels on one range.
  const std::string script = read(dir_ / "optimise_plots.gp");
  EXPECT_NE(script.find("objective_label = 'total friction power [W]'"), std::string::npos)
      << script;
  EXPECT_NE(script.find("film_top = "), std::string::npos) << script;
  EXPECT_EQ(script.find("film_top = NaN"), std::string::npos) << script;
}

}  // namespace
}  // namespace pistonopt
