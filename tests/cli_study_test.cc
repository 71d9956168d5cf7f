// Runs `pistonopt study`: exit codes, the files written, --json.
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

class CliStudyTest : public pistonopt_test::CliFixture {
 protected:
  // A study of the base config on a coarse grid with the given groups and cases.
  fs::path write_study(const std::string& cases) {
    const fs::path path = dir_ / "study.toml";
    std::ofstream(path) << "base = " << '"' << (kSourceDir / "configs/base.toml").string() << '"'
                        << "\nset = [\"numerics.axial_nodes = 9\", "
                           "\"numerics.circumferential_nodes = 5\", \"numerics.step_deg = 2\"]\n"
                        << cases;
    return path;
  }
};

const char* kTwoCases = R"(
[[group]]
name = "g"
[[group.case]]
name = "base"
description = "base case"
[[group.case]]
name = "one_cycle"
description = "too few cycles"
set = ["numerics.max_cycles = 1"]
)";

TEST_F(CliStudyTest, OneCaseNotConvergedExitsWith3AndWritesEverything) {
  const fs::path study = write_study(kTwoCases);
  const fs::path out = dir_ / "out";
  EXPECT_EQ(run("study " + quote(study.string()) + " --jobs 2 --out " + quote(out.string())), 3)
      << stderr_;
  EXPECT_NE(stdout_.find("P_total [W]"), std::string::npos) << stdout_;
  EXPECT_NE(stdout_.find("not_converged"), std::string::npos) << stdout_;
  EXPECT_NE(stderr_.find("one_cycle"), std::string::npos) << stderr_;
  for (const char* file : {"study.csv", "study.md", "study.json", "base/summary.json",
                           "base/cycle.csv", "one_cycle/summary.json", "one_cycle/cycle.csv"}) {
    EXPECT_TRUE(fs::exists(out / file)) << file;
  }
  EXPECT_EQ(read(out / "base/cycle.csv").rfind("crank_deg,", 0), 0u);
  const nlohmann::json base = nlohmann::json::parse(read(out / "base/summary.json"));
  EXPECT_TRUE(base.at("converged").get<bool>());
  EXPECT_EQ(
      nlohmann::json::parse(read(out / "one_cycle/summary.json")).at("status").get<std::string>(),
      "not_converged");
  for (const auto& entry : fs::recursive_directory_iterator(out)) {
    EXPECT_NE(entry.path().filename().string().front(), '.') << "left behind: " << entry.path();
  }
}

// Every case directory has a resolved.toml that `pistonopt simulate` runs to
// the case's figures bit for bit; study.json and each summary.json say which
// program wrote them and hold the inputs, the case's own set included.
TEST_F(CliStudyTest, ResolvedTomlOfACaseReproducesIt) {
  const fs::path study = write_study(kTwoCases);
  const fs::path out = dir_ / "out";
  EXPECT_EQ(run("study " + quote(study.string()) + " --jobs 2 --out " + quote(out.string())), 3)
      << stderr_;
  const nlohmann::json doc = nlohmann::json::parse(read(out / "study.json"));
  EXPECT_NE(doc.at("version").get<std::string>().find(", commit "), std::string::npos);
  EXPECT_EQ(doc.at("inputs").at("numerics.axial_nodes").get<int>(), 9);
  EXPECT_EQ(doc.at("inputs").at("numerics.max_cycles").get<int>(), 60);
  for (const char* name : {"base", "one_cycle"}) {
    SCOPED_TRACE(name);
    nlohmann::json summary = nlohmann::json::parse(read(out / name / "summary.json"));
    EXPECT_EQ(summary.at("version"), doc.at("version"));
    ASSERT_TRUE(fs::exists(out / name / "resolved.toml"));
    const int code = run("simulate " + quote((out / name / "resolved.toml").string()) + " --json");
    EXPECT_EQ(code, summary.at("converged").get<bool>() ? 0 : 3) << stderr_;
    nlohmann::json simulated = nlohmann::json::parse(stdout_);
    EXPECT_EQ(simulated.at("inputs"), summary.at("inputs"));
    for (const char* key :
         {"name", "group", "description", "set", "version", "inputs", "wall_time_s", "warnings"}) {
      summary.erase(key);
      simulated.erase(key);
    }
    EXPECT_EQ(simulated, summary);
  }
  const nlohmann::json one = nlohmann::json::parse(read(out / "one_cycle/summary.json"));
  EXPECT_EQ(one.at("inputs").at("numerics.max_cycles").get<int>(), 1) << "the case's own set";
}

TEST_F(CliStudyTest, JsonParsesAndHasTheCases) {
  const fs::path study = write_study(kTwoCases);
  EXPECT_EQ(run("study " + quote(study.string()) + " --json"), 3) << stderr_;
  const nlohmann::json doc = nlohmann::json::parse(stdout_);
  const auto& cases = doc.at("cases");
  ASSERT_EQ(cases.size(), 2u);
  EXPECT_EQ(cases[0].at("name").get<std::string>(), "base");
  EXPECT_EQ(cases[0].at("group").get<std::string>(), "g");
  EXPECT_TRUE(cases[0].at("converged").get<bool>());
  EXPECT_GT(cases[0].at("power_total_W").get<double>(), 2.0);
  EXPECT_FALSE(cases[1].at("converged").get<bool>());
  EXPECT_EQ(stderr_.find("[1/2]"), std::string::npos) << "no progress with --json";
}

TEST_F(CliStudyTest, AllConvergedExitsWith0AndSetAppliesToEveryCase) {
  const fs::path study = write_study(R"(
[[group]]
name = "g"
[[group.case]]
name = "base"
[[group.case]]
name = "thin_oil"
set = ["lubricant.viscosity_Pa_s = 0.001"]
)");
  EXPECT_EQ(run("study " + quote(study.string()) + " --json --set lubricant.viscosity_Pa_s=0.004"),
            0)
      << stderr_;
  const nlohmann::json doc = nlohmann::json::parse(stdout_);
  const auto& cases = doc.at("cases");
  ASSERT_EQ(cases.size(), 2u);
  // 4 mPa s (--set) against the case's own 1 mPa s: about 4 times the viscous loss.
  const double ratio = cases[0].at("power_hydrodynamic_W").get<double>() /
                       cases[1].at("power_hydrodynamic_W").get<double>();
  EXPECT_GT(ratio, 3.5);
  EXPECT_LT(ratio, 4.5);
}

TEST_F(CliStudyTest, InvalidCaseConfigIsARowNotAnError) {
  const fs::path study = write_study(R"(
[[group]]
name = "g"
[[group.case]]
name = "base"
[[group.case]]
name = "negative_clearance"
set = ["piston.clearance_um = -1"]
)");
  EXPECT_EQ(run("study " + quote(study.string())), 3) << stderr_;
  EXPECT_NE(stdout_.find("invalid_config"), std::string::npos) << stdout_;
  EXPECT_NE(stdout_.find("piston.clearance_um = -1"), std::string::npos) << stdout_;
}

TEST_F(CliStudyTest, BadStudyFileOrCommandLineExitsWith2AndWritesNothing) {
  const fs::path out = dir_ / "out";
  const fs::path duplicate = write_study(R"(
[[group]]
name = "g"
[[group.case]]
name = "a"
[[group.case]]
name = "a"
)");
  EXPECT_EQ(run("study " + quote(duplicate.string()) + " --out " + quote(out.string())), 2);
  EXPECT_NE(stderr_.find("duplicate case name"), std::string::npos) << stderr_;
  EXPECT_EQ(stdout_, "");
  EXPECT_FALSE(fs::exists(out));

  const fs::path study = write_study(kTwoCases);
  EXPECT_EQ(run("study " + quote(study.string()) + " --set piston.clearence_um=3 --out " +
                quote(out.string())),
            2);
  EXPECT_NE(stderr_.find("piston.clearence_um"), std::string::npos) << stderr_;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(run("study " + quote(study.string()) + " --plot"), 2) << "--plot needs --out";
  EXPECT_EQ(run("study " + quote(study.string()) + " --jobs 0"), 2);
  EXPECT_EQ(run("study " + quote((dir_ / "none.toml").string())), 2);
  EXPECT_EQ(run("study"), 2);
}

}  // namespace
