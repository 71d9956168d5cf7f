// Runs `pistonopt sample`: the files written, the indices of a Saltelli
// sample, resume (nothing simulated again, the same numbers), and the errors
// of a bad [sample] table.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/cli_fixture.h"

namespace {

namespace fs = std::filesystem;

using pistonopt_test::kSourceDir;
using pistonopt_test::quote;
using pistonopt_test::read;

class CliSampleTest : public pistonopt_test::CliFixture {
 protected:
  // Two variables on a coarse grid and the given [sample] table.
  fs::path write_sample(const std::string& sample) {
    const fs::path path = dir_ / "sample.toml";
    std::ofstream(path) << "base = " << '"' << (kSourceDir / "configs/base.toml").string() << '"'
                        << R"(
set = ["numerics.axial_nodes = 9", "numerics.circumferential_nodes = 5", "numerics.step_deg = 2"]
[[variable]]
key = "piston.clearance_um"
lower = 2.5
upper = 4.0
[[variable]]
key = "lubricant.viscosity_Pa_s"
lower = 0.0015
upper = 0.003
[objective]
figure = "power_total_W"
[[constraint]]
figure = "min_film_um"
min = 1.5
reason = "film"
)" << sample;
    return path;
  }
};

std::size_t lines(const std::string& text) {
  std::size_t n = 0;
  for (const char c : text) n += c == '\n';
  return n;
}

TEST_F(CliSampleTest, ASaltelliSampleWritesItsDesignsAndIndicesAndResumes) {
  const fs::path file =
      write_sample("[sample]\nmethod = \"saltelli\"\ndesigns = 8\njobs = 2\nbootstrap = 200\n");
  const fs::path out = dir_ / "out";
  ASSERT_EQ(run("sample " + quote(file.string()) + " --out " + quote(out.string()) + " --plot"), 0)
      << stderr_;
  if (std::system("command -v gnuplot > /dev/null 2>&1") == 0) {
    EXPECT_TRUE(fs::exists(out / "sensitivity.png")) << stderr_;
    EXPECT_TRUE(fs::exists(out / "sensitivity_plot.gp"));
  }
  EXPECT_NE(stderr_.find("2 variables, saltelli, 32 designs, 2 jobs"), std::string::npos)
      << stderr_;
  EXPECT_NE(stdout_.find("32 designs (saltelli, seed 1), 0 failed"), std::string::npos) << stdout_;
  EXPECT_NE(stdout_.find("dominated by"), std::string::npos) << stdout_;
  const std::string evaluations = read(out / "evaluations.csv");
  EXPECT_EQ(lines(evaluations), 33u) << "a header and one row per design";
  const std::string sensitivity = read(out / "sensitivity.csv");
  EXPECT_EQ(sensitivity.rfind("figure,variable,first,first_low,first_high,total,", 0), 0u);
  EXPECT_EQ(lines(sensitivity), 5u) << "2 figures x 2 variables";
  const nlohmann::json doc = nlohmann::json::parse(read(out / "sample.json"));
  EXPECT_EQ(doc.at("designs").get<int>(), 32);
  const nlohmann::json& power = doc.at("figures").at(0);
  EXPECT_EQ(power.at("figure"), "power_total_W");
  // The loss is proportional to the viscosity and falls with the clearance:
  // both matter, the viscosity more over these ranges.
  const double st_clearance = power.at("sensitivity").at(0).at("total").get<double>();
  const double st_viscosity = power.at("sensitivity").at(1).at("total").get<double>();
  EXPECT_GT(st_viscosity, st_clearance);
  EXPECT_GT(st_clearance, 0.01);

  // Resumed: every design from the file, the same indices.
  ASSERT_EQ(run("sample " + quote(file.string()) + " --out " + quote(out.string()) + " --resume"),
            0)
      << stderr_;
  EXPECT_NE(stderr_.find("resuming with 32 evaluations"), std::string::npos) << stderr_;
  EXPECT_EQ(read(out / "sensitivity.csv"), sensitivity);
  EXPECT_EQ(lines(read(out / "evaluations.csv")), 33u);
}

TEST_F(CliSampleTest, APlainSampleWritesNoIndices) {
  const fs::path file = write_sample("[sample]\nmethod = \"grid\"\nlevels = [3, 2]\n");
  const fs::path out = dir_ / "out";
  ASSERT_EQ(run("sample " + quote(file.string()) + " --out " + quote(out.string()) + " --json"), 0)
      << stderr_;
  const nlohmann::json doc = nlohmann::json::parse(stdout_);
  EXPECT_EQ(doc.at("designs").get<int>(), 6);
  EXPECT_FALSE(doc.at("figures").at(0).contains("sensitivity"));
  EXPECT_FALSE(fs::exists(out / "sensitivity.csv"));
  EXPECT_EQ(lines(read(out / "evaluations.csv")), 7u);
}

TEST_F(CliSampleTest, BadSampleTablesAreNamed) {
  const struct {
    const char* table;
    const char* message;
  } cases[] = {
      {"[sample]\nmethod = \"halton\"\n", "method = \"halton\" is not known; one of: sobol, lhs"},
      {"[sample]\nmethod = \"grid\"\n", "needs levels"},
      {"[sample]\nmethod = \"grid\"\nlevels = [3, 2, 4]\n", "levels has 3 entries for 2 variables"},
      {"[sample]\ndesigns = 0\n", "designs = 0 must be in [1, 10000000]"},
      {"[sample]\nmorris_levels = 5\n", "morris_levels = 5 must be even"},
      {"[sample]\nfigures = [\"newton_iterations\"]\n", "is a solver counter"},
      {"[sample]\nsamples = 3\n", "unknown key samples"},
      {"", "no [sample] table"},
  };
  for (const auto& c : cases) {
    const fs::path file = write_sample(c.table);
    EXPECT_EQ(run("sample " + quote(file.string()) + " --out " + quote((dir_ / "o").string())), 2)
        << c.table;
    EXPECT_NE(stderr_.find(c.message), std::string::npos) << c.table << "\n" << stderr_;
    EXPECT_FALSE(fs::exists(dir_ / "o" / "evaluations.csv")) << c.table;
  }
}

}  // namespace
