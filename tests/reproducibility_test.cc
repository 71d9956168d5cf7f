// The same input gives bit-identical results — summary
// figures, cycle tables, study tables, optimisation histories and optima — in
// two runs of the executable and for 1 and 2 threads. Only the wall times may
// differ (wall_time_s, evaluation_time_s), and with 2 threads the order of a
// multi-start's history rows (never their content).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/cli_fixture.h"
#include "tests/csv_rows.h"

namespace {

namespace fs = std::filesystem;

using pistonopt_test::csv_rows;
using pistonopt_test::kSourceDir;
using pistonopt_test::quote;
using pistonopt_test::read;

const std::string kCoarse =
    " --set numerics.axial_nodes=9 --set numerics.circumferential_nodes=5"
    " --set numerics.step_deg=2";

// A JSON text without its "wall_time_s" members (the only figure that differs).
std::string without_wall_time(const std::string& json) {
  std::string out;
  std::size_t pos = 0;
  while (true) {
    const std::size_t at = json.find("\"wall_time_s\":", pos);
    if (at == std::string::npos) break;
    const std::size_t end = json.find_first_of(",}\n", at);
    out += json.substr(pos, at - pos);
    pos = end;
  }
  return out + json.substr(pos);
}

class Reproducibility : public pistonopt_test::CliFixture {};
// A suite whose name ends in Slow gets the ctest label slow (the optimiser runs).
using ReproducibilitySlow = Reproducibility;

TEST_F(Reproducibility, SimulateTwiceGivesIdenticalSummaryAndCycle) {
  const std::string config = quote((kSourceDir / "configs/base.toml").string());
  for (const char* out : {"a", "b"}) {
    ASSERT_EQ(run("simulate " + config + kCoarse + " --json --out " + quote((dir_ / out).string())),
              0)
        << stderr_;
  }
  const std::string a = read(dir_ / "a/summary.json");
  ASSERT_NE(a.find("\"power_total_W\""), std::string::npos) << a;
  ASSERT_NE(a.find("\"wall_time_s\""), std::string::npos) << a;
  EXPECT_EQ(without_wall_time(a), without_wall_time(read(dir_ / "b/summary.json")));
  EXPECT_NE(without_wall_time(a), a);
  const std::string cycle = read(dir_ / "a/cycle.csv");
  EXPECT_GT(std::count(cycle.begin(), cycle.end(), '\n'), 180);
  EXPECT_EQ(cycle, read(dir_ / "b/cycle.csv"));
}

TEST_F(Reproducibility, StudyWithOneAndTwoJobsAndTwiceIsIdentical) {
  std::ofstream(dir_ / "s.toml")
      << "base = \"" << (kSourceDir / "configs/base.toml").string() << "\"\n"
      << "[[group]]\nname = \"g\"\n"
      << "[[group.case]]\nname = \"base\"\n"
      << "[[group.case]]\nname = \"thin_oil\"\nset = [\"lubricant.viscosity_Pa_s = 0.001\"]\n"
      << "[[group.case]]\nname = \"pin_skirt\"\nset = [\"piston.wristpin_from_skirt_mm = "
         "4.665\"]\n";
  const std::string study = quote((dir_ / "s.toml").string());
  for (const auto& [out, jobs] : {std::pair{"j1", 1}, {"j2", 2}, {"j1b", 1}}) {
    ASSERT_EQ(run("study " + study + kCoarse + " --jobs " + std::to_string(jobs) + " --out " +
                  quote((dir_ / out).string())),
              0)
        << stderr_;
  }
  const std::vector<std::string> rows = csv_rows(dir_ / "j1/study.csv");
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(csv_rows(dir_ / "j2/study.csv"), rows);
  EXPECT_EQ(csv_rows(dir_ / "j1b/study.csv"), rows);
  for (const char* name : {"base", "thin_oil", "pin_skirt"}) {
    const std::string cycle = read(dir_ / "j1" / name / "cycle.csv");
    EXPECT_FALSE(cycle.empty()) << name;
    EXPECT_EQ(read(dir_ / "j2" / name / "cycle.csv"), cycle) << name;
    EXPECT_EQ(without_wall_time(read(dir_ / "j2" / name / "summary.json")),
              without_wall_time(read(dir_ / "j1" / name / "summary.json")))
        << name;
  }
}

// A seeded multi-start (3 starts: the initial design and two Sobol' points),
// each design warm-started from the nearest one before it in the run's order.
TEST_F(ReproducibilitySlow, OptimiseWithOneAndTwoJobsAndTwiceIsIdentical) {
  std::ofstream(dir_ / "o.toml")
      << "base = \"" << (kSourceDir / "configs/base.toml").string() << "\"\n"
      << "[[variable]]\nkey = \"groove.edge_from_skirt_mm\"\nlower = 2.0\nupper = 12.0\n"
      << "[[variable]]\nkey = \"groove.width_mm\"\nlower = 1.0\nupper = 8.0\n"
      << "[objective]\nfigure = \"power_total_W\"\n"
      << "[[constraint]]\nfigure = \"min_film_um\"\nmin = 1.5\nreason = \"film\"\n"
      << "[lands]\nskirt_min_mm = 2.0\nhead_min_mm = 2.0\nreason = \"lands\"\n"
      << "[driver]\nmax_evaluations = 10\nstarts = 3\nseed = 7\nwarm_start = \"nearest\"\n";
  const std::string config = quote((dir_ / "o.toml").string());
  for (const auto& [out, jobs] : {std::pair{"j1", 1}, {"j2", 2}, {"j1b", 1}}) {
    ASSERT_EQ(run("optimise " + config + kCoarse + " --json --jobs " + std::to_string(jobs) +
                  " --out " + quote((dir_ / out).string())),
              0)
        << stderr_;
    std::ofstream(dir_ / out / "stdout.json") << stdout_;
  }
  // The same run twice: the same history, row by row.
  const std::vector<std::string> rows = csv_rows(dir_ / "j1/history.csv");
  ASSERT_GT(rows.size(), 15u);
  EXPECT_EQ(csv_rows(dir_ / "j1b/history.csv"), rows);
  // Two jobs: the same rows (without the index, the order of evaluation, and
  // warm_start_from, an index; the orbit a design started from is in the row
  // of its neighbour).
  const auto unordered = [](const fs::path& history) {
    std::vector<std::string> r =
        csv_rows(history, {"wall_time_s", "evaluation_time_s", "warm_start_from"});
    for (auto& row : r) row = row.substr(row.find(','));
    std::sort(r.begin(), r.end());
    return r;
  };
  EXPECT_EQ(unordered(dir_ / "j2/history.csv"), unordered(dir_ / "j1/history.csv"));
  // The same optimum, bitwise: the report figures and the config of the optimum.
  const auto best = [&](const char* out) {
    const nlohmann::json json = nlohmann::json::parse(read(dir_ / out / "stdout.json"));
    const nlohmann::json& b = json.at("best");
    std::vector<double> figures = {b.at("objective").get<double>(),
                                   b.at("power_total_W").get<double>(),
                                   b.at("min_film_um").get<double>()};
    for (const auto& [key, value] : b.at("design").items()) figures.push_back(value.get<double>());
    return figures;
  };
  EXPECT_EQ(best("j2"), best("j1"));
  EXPECT_EQ(best("j1b"), best("j1"));
  EXPECT_EQ(best("j1").size(), 5u);
  const std::string best_toml = read(dir_ / "j1/best.toml");
  EXPECT_FALSE(best_toml.empty());
  EXPECT_EQ(read(dir_ / "j2/best.toml"), best_toml);
  EXPECT_EQ(read(dir_ / "j1b/best.toml"), best_toml);
}

}  // namespace
