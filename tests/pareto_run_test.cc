// The Pareto front on the piston, on a coarse grid (9 x 5 nodes, 2 degree
// steps) with the rough surfaces of configs/pareto.toml and two variables (the
// groove width and the oil viscosity: a wider groove and thinner oil cut the
// power and thin the film, so wear rises over two decades): the front is non-dominated and
// monotone, it contains the optimiser's single-objective optimum, both methods agree on it, a
// resumed run re-simulates nothing, the thread count changes nothing, and the `pistonopt pareto`
// command writes its files and rejects bad input.
#include "app/commands/pareto_run.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/commands/optimise.h"
#include "app/history.h"
#include "app/optimise_config.h"
#include "app/output.h"
#include "app/report/pareto_report.h"
#include "cli_fixture.h"
#include "optim/pareto.h"
#include "optim/pareto_front.h"
#include "tests/coarse_pareto.h"

namespace pistonopt {
namespace {

namespace fs = std::filesystem;
using pistonopt_test::CliFixture;
using pistonopt_test::quote;

const fs::path kConfigDir = fs::path(PISTONOPT_SOURCE_DIR) / "configs";

std::string coarse_text(const std::string& method, int jobs = 1) {
  return pistonopt_test::coarse_pareto_problem() +
         "[driver]\nalgorithm = \"LN_COBYLA\"\nxtol_rel = 1e-3\nftol_rel = 1e-5\n"
         "max_evaluations = 60\n"
         "[pareto]\nfigure = \"wear_rate_m3_per_s\"\nmethod = \"" +
         method + "\"\npoints = 4\npopulation = 24\ngenerations = 15\nseed = 2\njobs = " +
         std::to_string(jobs) + "\n";
}

OptimiseConfig coarse(const std::string& method, int jobs = 1) {
  return load_optimise_config_string(coarse_text(method, jobs), kConfigDir.string(), {},
                                     "coarse_pareto.toml");
}

std::vector<std::vector<double>> objectives(const ParetoOutcome& outcome) {
  std::vector<std::vector<double>> points;
  for (std::size_t i = 0; i < outcome.front.front.size(); ++i) {
    points.push_back({outcome.front.first[i], outcome.front.second[i]});
  }
  return points;
}

class ParetoRunSlow : public CliFixture {};

// The front is non-dominated (no point of it dominates another, nor does any
// feasible evaluation dominate a front point), monotone (less wear costs more
// power), and its least-power end is the single-objective optimum of
// `pistonopt optimise` on the same problem.
TEST_F(ParetoRunSlow, EpsilonFrontIsMonotoneAndContainsTheOptimum) {
  const OptimiseConfig config = coarse("epsilon");
  OptimiseRunOptions run;
  run.history = dir_ / "evaluations.csv";
  const ParetoOutcome outcome = run_pareto(config, run);
  const auto points = objectives(outcome);
  ASSERT_GE(points.size(), 3u) << outcome.front.note;
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (std::size_t j = 0; j < points.size(); ++j) {
      EXPECT_FALSE(dominates(points[i], points[j])) << i << " " << j;
    }
    if (i > 0) {
      EXPECT_GT(points[i][0], points[i - 1][0]);  // more power ...
      EXPECT_LT(points[i][1], points[i - 1][1]);  // ... for less wear
    }
  }
  for (const auto& e : outcome.evaluations) {
    if (!e.feasible) continue;
    const std::vector<double> p = {e.objective, e.result.figures.at("wear_rate_m3_per_s")};
    for (const auto& q : points) {
      EXPECT_FALSE(dominates(p, q)) << "evaluation " << e.index;  // no evaluation beats the front
    }
  }
  // Every bound solve's optimum is on the front or dominated by it.
  for (const auto& solve : outcome.front.solves) {
    if (!solve.best) continue;
    const std::vector<double> p = {solve.best->objective,
                                   solve.best->result.figures.at("wear_rate_m3_per_s")};
    bool covered = false;
    for (const auto& q : points) covered = covered || (q[0] <= p[0] && q[1] <= p[1]);
    EXPECT_TRUE(covered) << solve.name;
  }
  // Every front design is a row of evaluations.csv, which holds every design.
  const HistoryContents history =
      read_history(dir_ / "evaluations.csv", {config.variables[0].key, config.variables[1].key});
  EXPECT_EQ(history.evaluations.size(), outcome.evaluations.size());
  EXPECT_EQ(history.evaluations.front().x, outcome.baseline.x);

  // The optimiser on the same file.
  const OptimiseOutcome optimum = run_optimise(config, {});
  ASSERT_TRUE(optimum.result.best);
  EXPECT_NEAR(points.front()[0], optimum.result.best->objective,
              5e-3 * optimum.result.best->objective);
  // The ends: the least-wear design costs more power than the least-power one
  // and wears far less (measured: two decades for 4 % more power).
  EXPECT_GT(points.back()[0], points.front()[0]);
  EXPECT_LT(points.back()[1], 0.1 * points.front()[1]);
  // The knee is inside the front.
  EXPECT_LT(outcome.front.knee, points.size());
  EXPECT_GT(outcome.front.hypervolume, 0.0);
}

// NSGA-II on the same problem approximates the same front: the least-power
// ends agree within 1 % and the hypervolumes against one reference within 1 %.
// (Point by point they differ: an epsilon solve is a local COBYLA run of 60
// evaluations and can stop in a poorer basin, while NSGA-II's population need
// not have reached the front after 15 generations.)
TEST_F(ParetoRunSlow, Nsga2AgreesWithEpsilon) {
  const ParetoOutcome eps = run_pareto(coarse("epsilon"), {});
  const ParetoOutcome nsga = run_pareto(coarse("nsga2"), {});
  const auto e = objectives(eps);
  const auto n = objectives(nsga);
  ASSERT_GE(e.size(), 3u);
  ASSERT_GE(n.size(), 3u);
  EXPECT_NEAR(n.front()[0], e.front()[0], 0.01 * e.front()[0]);
  std::vector<std::vector<double>> both = e;
  both.insert(both.end(), n.begin(), n.end());
  const std::vector<double> reference = default_reference(both);
  const double hv_eps = hypervolume_2d(e, reference);
  const double hv_nsga = hypervolume_2d(n, reference);
  EXPECT_NEAR(hv_nsga, hv_eps, 0.01 * hv_eps);  // measured: 0.12 % apart
}

TEST_F(ParetoRunSlow, ResumeSimulatesNothingAndJobsChangeNothing) {
  OptimiseRunOptions run;
  run.history = dir_ / "evaluations.csv";
  const ParetoOutcome first = run_pareto(coarse("epsilon", 1), run);
  run.resume = true;
  const ParetoOutcome resumed = run_pareto(coarse("epsilon", 1), run);
  EXPECT_EQ(resumed.simulations, 0);
  EXPECT_EQ(resumed.preloaded, static_cast<int>(first.evaluations.size()));
  EXPECT_EQ(objectives(resumed), objectives(first));
  const ParetoOutcome two_jobs = run_pareto(coarse("epsilon", 2), {});
  EXPECT_EQ(objectives(two_jobs), objectives(first));  // bitwise
  const ParetoOutcome nsga1 = run_pareto(coarse("nsga2", 1), {});
  const ParetoOutcome nsga2 = run_pareto(coarse("nsga2", 2), {});
  EXPECT_EQ(objectives(nsga1), objectives(nsga2));
}

TEST_F(ParetoRunSlow, CommandWritesTheFrontAndRejectsBadInput) {
  const fs::path config = dir_ / "pareto.toml";
  std::ofstream(config) << coarse_text("epsilon");
  const fs::path out = dir_ / "out";
  ASSERT_EQ(run("pareto " + quote(config.string()) + " --out " + quote(out.string()) +
                " --plot --json --jobs 2"),
            0)
      << stderr_;
  for (const char* name : {"pareto.csv", "pareto.json", "pareto.md", "evaluations.csv"}) {
    EXPECT_TRUE(fs::exists(out / name)) << name;
  }
  if (gnuplot_available()) {
    EXPECT_TRUE(fs::exists(out / "pareto.png")) << stderr_;
  }
  const nlohmann::json doc = nlohmann::json::parse(stdout_);
  EXPECT_EQ(doc.at("method").get<std::string>(), "epsilon");
  EXPECT_GE(doc.at("points").get<int>(), 3);
  EXPECT_GT(doc.at("hypervolume").get<double>(), 0);
  EXPECT_EQ(doc.at("front").size(), doc.at("points").get<std::size_t>());
  // pareto.csv: a header and one row per front design, the columns of evaluations.csv.
  const std::string csv = pistonopt_test::read(out / "pareto.csv");
  const std::string history = pistonopt_test::read(out / "evaluations.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), history.substr(0, history.find('\n')));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), doc.at("points").get<long>() + 1);
  EXPECT_NE(csv.find("power_total_W"), std::string::npos);

  // Text output: the table with the knee named, the summary.
  ASSERT_EQ(run("pareto " + quote(config.string()) + " --method nsga2"), 0) << stderr_;
  EXPECT_NE(stdout_.find("knee point: design "), std::string::npos) << stdout_;
  EXPECT_NE(stdout_.find("hypervolume "), std::string::npos) << stdout_;
  EXPECT_NE(stderr_.find("generation 15/15"), std::string::npos) << stderr_;

  // Bad input: exit 2, nothing written.
  const fs::path bad_out = dir_ / "bad_out";
  const auto bad = [&](const std::string& text, const std::string& args, const std::string& what) {
    const fs::path path = dir_ / "bad.toml";
    std::ofstream(path) << text;
    EXPECT_EQ(
        run("pareto " + quote(path.string()) + " --out " + quote(bad_out.string()) + " " + args), 2)
        << what;
    EXPECT_NE(stderr_.find(what), std::string::npos) << stderr_;
    EXPECT_FALSE(fs::exists(bad_out)) << what;
  };
  std::string no_pareto = coarse_text("epsilon");
  no_pareto = no_pareto.substr(0, no_pareto.find("[pareto]"));
  bad(no_pareto, "", "no [pareto] table");
  bad(coarse_text("moead"), "", "method = \"moead\" is not known");
  bad(coarse_text("epsilon") + "colour = 1\n", "", "unknown key colour");
  std::string same = coarse_text("epsilon");
  same.replace(same.find("wear_rate_m3_per_s"), 18, "power_total_W");
  bad(same, "", "is the [objective] figure already");
  std::string odd = coarse_text("nsga2");
  odd.replace(odd.find("population = 24"), 15, "population = 18");
  bad(odd, "", "population");
  bad(coarse_text("epsilon") + "reference = [1.0]\n", "", "reference must be an array of 2");
  bad(coarse_text("epsilon"), "--method bogus", "--method");
  bad(coarse_text("epsilon"), "--resume", "--resume");
}

}  // namespace
}  // namespace pistonopt
