#include "app/report/study_output.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "app/config.h"

namespace pistonopt {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

std::size_t display_width(const std::string& text) {
  std::size_t n = 0;
  for (const char c : text) n += (static_cast<unsigned char>(c) & 0xC0) != 0x80 ? 1 : 0;
  return n;
}

std::vector<StepRecord> cycle(double offset_m) {
  std::vector<StepRecord> steps(36);
  for (std::size_t k = 0; k < steps.size(); ++k) {
    StepRecord& s = steps[k];
    s.crank_deg = 10.0 * static_cast<double>(k + 1);
    s.film_skirt_thrust_m = 2e-6 + offset_m;
    s.film_skirt_anti_m = 3e-6 + offset_m;
    s.film_head_thrust_m = 2.5e-6 + offset_m;
    s.film_head_anti_m = 3.5e-6 + offset_m;
    s.min_film_m = 2e-6 + offset_m;
  }
  return steps;
}

// Two groups: a converged case and a case with an invalid config; a case that
// did not converge. No simulation runs: the results are made up.
struct Sample {
  Study study;
  StudyResult result;
};

Sample sample() {
  Sample s;
  s.study.source = "sample.toml";
  s.study.base_config = "configs/base.toml";
  s.study.overrides = {"numerics.axial_nodes=9"};
  s.study.base = load_model_config(std::string(PISTONOPT_SOURCE_DIR) + "/configs/base.toml",
                                   s.study.overrides);
  s.study.groups = {{"base | first", "base_first"}, {"groove", "groove"}};
  s.study.cases = {
      {"base", 0, "the base, with a comma", {}},
      {"bad", 0, "clearance \"negative\"", {"piston.clearance_um=-1"}},
      {"short", 1, "one cycle", {"numerics.max_cycles=1", "groove.width_mm=3"}},
  };
  s.result.cases.resize(3);
  StudyCaseResult& base = s.result.cases[0];
  base.status = CaseStatus::converged;
  base.simulation.summary.status = SimulationStatus::converged;
  base.simulation.summary.power_hydrodynamic_W = 2.682311;
  base.simulation.summary.power_boundary_W = 5.25e-11;
  base.simulation.summary.power_total_W = 2.682311;
  base.simulation.summary.min_film_m = 2.2919e-6;
  base.simulation.summary.min_film_crank_deg = 0.5;
  base.simulation.summary.cycles = 5;
  base.simulation.steps = cycle(0.0);
  StudyCaseResult& bad = s.result.cases[1];
  bad.status = CaseStatus::invalid_config;
  bad.message = "piston.clearance_um = -1 is out of range";
  StudyCaseResult& short_run = s.result.cases[2];
  short_run.status = CaseStatus::not_converged;
  short_run.message = "periodic state not reached";
  short_run.simulation.summary.status = SimulationStatus::not_converged;
  short_run.simulation.summary.message = short_run.message;
  short_run.simulation.summary.power_total_W = 2.5;
  short_run.simulation.summary.cycles = 2;
  short_run.simulation.steps = cycle(0.3e-6);
  return s;
}

TEST(StudyOutputTest, JsonHasEveryCaseWithTheSummaryKeysOfSimulate) {
  const Sample s = sample();
  // ordered_json: the keys in document order.
  const nlohmann::ordered_json doc = nlohmann::ordered_json::parse(study_json(s.study, s.result));
  EXPECT_EQ(doc.at("base").get<std::string>(), "configs/base.toml");
  ASSERT_EQ(doc.at("set").size(), 1u);
  const auto& cases = doc.at("cases");
  ASSERT_EQ(cases.size(), 3u);

  // Keys: the case's own, then exactly summary_json's, in its order, then its inputs.
  std::vector<std::string> expected = {"name", "group", "description", "set"};
  for (const auto& field : summary_fields(SimulationSummary{})) expected.push_back(field.key);
  expected.emplace_back("inputs");
  for (const auto& c : cases) {
    std::vector<std::string> keys;
    for (const auto& member : c.items()) keys.push_back(member.key());
    EXPECT_EQ(keys, expected);
  }
  EXPECT_EQ(cases[0].at("name").get<std::string>(), "base");
  EXPECT_EQ(cases[0].at("group").get<std::string>(), "base | first");
  EXPECT_TRUE(cases[0].at("converged").get<bool>());
  EXPECT_EQ(cases[0].at("power_hydrodynamic_W").get<double>(), 2.682311);
  EXPECT_EQ(cases[0].at("min_film_um").get<double>(), 2.2919e-6 * 1e6);

  EXPECT_EQ(cases[1].at("status").get<std::string>(), "invalid_config");
  EXPECT_FALSE(cases[1].at("converged").get<bool>());
  EXPECT_EQ(cases[1].at("message").get<std::string>(), "piston.clearance_um = -1 is out of range");
  EXPECT_EQ(cases[1].at("description").get<std::string>(), "clearance \"negative\"");
  EXPECT_TRUE(cases[1].at("power_total_W").is_null())
      << "a case that was not simulated has no numbers";
  EXPECT_EQ(cases[1].at("set").at(0).get<std::string>(), "piston.clearance_um=-1");

  EXPECT_EQ(cases[2].at("status").get<std::string>(), "not_converged");
  EXPECT_EQ(cases[2].at("power_total_W").get<double>(), 2.5) << "the last cycle's figures are kept";
  EXPECT_EQ(cases[2].at("set").size(), 2u);

  // The per-case summary.json is the same object after the version.
  nlohmann::ordered_json one = nlohmann::ordered_json::parse(study_case_json(s.study, s.result, 2));
  EXPECT_EQ(one.begin().key(), "version");
  EXPECT_EQ(one.at("version").get<std::string>(), doc.at("version").get<std::string>());
  one.erase("version");
  EXPECT_EQ(one, cases[2]);

  // study.json says which program wrote it; the inputs: the base config's with
  // the shared set, each case's its own (null when its config does not build).
  EXPECT_EQ(doc.begin().key(), "version");
  EXPECT_EQ(doc.at("inputs").size(), key_registry().size());
  EXPECT_TRUE(cases[1].at("inputs").is_null()) << "clearance -1 does not load";
}

TEST(StudyOutputTest, TextTableIsAlignedAndGrouped) {
  const Sample s = sample();
  const std::vector<std::string> lines = lines_of(study_table_text(s.study, s.result));
  ASSERT_EQ(lines.size(), 6u);  // header, 2 group lines, 3 cases
  const std::string& header = lines[0];
  for (const char* column :
       {"case", "what changed", "P_hyd [W]", "P_bdy [W]", "P_total [W]", "wear [m³/s]",
        "h_min [µm]", "at crank [deg]", "cycles", "converged"}) {
    EXPECT_NE(header.find(column), std::string::npos) << column;
  }
  EXPECT_EQ(lines[1], "[base | first]");
  EXPECT_EQ(lines[4], "[groove]");
  // The last column starts at the same character in every row.
  const std::size_t at = display_width(header.substr(0, header.find("converged")));
  const auto last_column = [](const std::string& line) {
    const auto no = line.find("  no (");
    return no != std::string::npos ? display_width(line.substr(0, no)) + 2
                                   : display_width(line) - 3;  // "yes"
  };
  for (const std::size_t row : {2u, 3u, 5u}) {
    EXPECT_EQ(last_column(lines[row]), at) << lines[row];
  }
  EXPECT_NE(lines[2].find("2.68231"), std::string::npos) << lines[2];
  EXPECT_NE(lines[2].find("2.2919"), std::string::npos) << lines[2];
  EXPECT_NE(lines[3].find("no (invalid_config: piston.clearance_um = -1 is out of range)"),
            std::string::npos)
      << lines[3];
  EXPECT_NE(lines[5].find("no (not_converged: periodic state not reached)"), std::string::npos)
      << lines[5];
}

// A case that failed numerically has no figures (its summary's zeros are not
// results): the text and markdown tables show "–", as the CSV shows nan and
// the JSON null.
TEST(StudyOutputTest, ACaseThatFailedNumericallyShowsNoFigures) {
  Sample s = sample();
  StudyCaseResult& c = s.result.cases[2];
  c.status = CaseStatus::numerical_failure;
  c.message = "Newton failed at 212.5 deg";
  c.simulation.summary.status = SimulationStatus::numerical_failure;
  c.simulation.summary.message = c.message;
  c.simulation.summary.power_total_W = 0.0;
  c.simulation.summary.min_film_m = 0.0;
  const std::vector<std::string> lines = lines_of(study_table_text(s.study, s.result));
  ASSERT_EQ(lines.size(), 6u);
  EXPECT_NE(lines[5].find("no (numerical_failure: Newton failed at 212.5 deg)"), std::string::npos)
      << lines[5];
  EXPECT_EQ(lines[5].find(" 0 "), std::string::npos) << lines[5];
  EXPECT_NE(lines[5].find("–"), std::string::npos) << lines[5];
  const std::string markdown = study_table_markdown(s.study, s.result);
  EXPECT_NE(markdown.find("| short | one cycle | – | – | – |"), std::string::npos) << markdown;
}

TEST(StudyOutputTest, MarkdownTableHasOneRowPerCaseAndEscapesPipes) {
  const Sample s = sample();
  const std::vector<std::string> lines = lines_of(study_table_markdown(s.study, s.result));
  ASSERT_EQ(lines.size(), 5u);  // header, rule, 3 cases
  EXPECT_EQ(lines[0].rfind("| group | case | what changed | P_hyd [W] |", 0), 0u) << lines[0];
  EXPECT_EQ(lines[1], "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---|");
  EXPECT_EQ(lines[2].rfind("| base \\| first | base |", 0), 0u) << lines[2];
  EXPECT_EQ(lines[3].rfind("|  | bad |", 0), 0u) << "the group is named on its first row only";
  EXPECT_EQ(lines[4].rfind("| groove | short |", 0), 0u) << lines[4];
  for (const auto& line : lines) {
    // Unescaped pipes delimit exactly 12 cells.
    std::size_t pipes = 0;
    for (std::size_t k = 0; k < line.size(); ++k)
      pipes += line[k] == '|' && (k == 0 || line[k - 1] != '\\');
    EXPECT_EQ(pipes, 12u) << line;
  }
}

TEST(StudyOutputTest, CsvHasTheSummaryColumnsAndQuotesText) {
  const Sample s = sample();
  const std::vector<std::string> lines = lines_of(study_csv(s.study, s.result));
  ASSERT_EQ(lines.size(), 4u);
  std::string header = "group,case,description,set";
  for (const auto& field : summary_fields(SimulationSummary{})) header += "," + field.key;
  EXPECT_EQ(lines[0], header);
  EXPECT_EQ(
      lines[1].rfind("base | first,base,\"the base, with a comma\",,converged,true,,2.682311,", 0),
      0u)
      << lines[1];
  EXPECT_EQ(lines[2].rfind("base | first,bad,\"clearance \"\"negative\"\"\",piston.clearance_um=-1,"
                           "invalid_config,false,",
                           0),
            0u)
      << lines[2];
  EXPECT_NE(lines[2].find(",nan,"), std::string::npos) << lines[2];
  EXPECT_NE(lines[3].find("numerics.max_cycles=1; groove.width_mm=3"), std::string::npos);
}

class StudyFilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("pistonopt_study_output_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }
  fs::path dir_;
};

TEST_F(StudyFilesTest, WritesTablesAndPerCaseFilesAtomically) {
  const Sample s = sample();
  // A stale cycle.csv of the case that is now invalid must not survive.
  fs::create_directories(dir_ / "bad");
  std::ofstream(dir_ / "bad" / "cycle.csv") << "stale\n";

  const auto written = write_study_results(dir_, s.study, s.result);
  EXPECT_EQ(read(dir_ / "study.csv"), study_csv(s.study, s.result));
  EXPECT_EQ(read(dir_ / "study.md"), study_table_markdown(s.study, s.result));
  EXPECT_EQ(read(dir_ / "study.json"), study_json(s.study, s.result));
  EXPECT_EQ(read(dir_ / "base" / "summary.json"), study_case_json(s.study, s.result, 0));
  EXPECT_EQ(read(dir_ / "base" / "cycle.csv"), cycle_csv(s.result.cases[0].simulation.steps));
  EXPECT_TRUE(fs::exists(dir_ / "short" / "cycle.csv"));
  EXPECT_TRUE(fs::exists(dir_ / "bad" / "summary.json"));
  EXPECT_FALSE(fs::exists(dir_ / "bad" / "cycle.csv"));
  // A resolved.toml for each case whose config builds, none for the bad one.
  EXPECT_TRUE(fs::exists(dir_ / "base" / "resolved.toml"));
  EXPECT_TRUE(fs::exists(dir_ / "short" / "resolved.toml"));
  EXPECT_FALSE(fs::exists(dir_ / "bad" / "resolved.toml"));
  EXPECT_EQ(written.size(), 3u + 2u + 2u + 1u + 2u);
  for (const auto& entry : fs::recursive_directory_iterator(dir_)) {
    EXPECT_NE(entry.path().filename().string().front(), '.') << "left behind: " << entry.path();
  }
}

TEST_F(StudyFilesTest, DrawsOneOverlayPairPerGroup) {
  if (!gnuplot_available()) GTEST_SKIP() << "gnuplot not installed";
  Sample s = sample();
  s.study.reference = "base";
  write_study_results(dir_, s.study, s.result);
  const PlotReport report = write_study_plots(dir_, s.study, s.result);
  ASSERT_TRUE(report.ok) << report.message;
  EXPECT_EQ(report.files.size(), 4u);
  for (const char* name : {"base_first_films.png", "base_first_min_film.png", "groove_films.png",
                           "groove_min_film.png"}) {
    EXPECT_GT(fs::file_size(dir_ / name), 1000u) << name;
  }
  const std::string script = read(dir_ / "study_plots.gp");
  // The reference is drawn in the other group too, and every case of a group is a line.
  EXPECT_NE(script.find("'base/cycle.csv'"), std::string::npos);
  EXPECT_NE(script.find("base (reference)"), std::string::npos);
  EXPECT_NE(script.find("'short/cycle.csv'"), std::string::npos);
  EXPECT_EQ(script.find("'bad/cycle.csv'"), std::string::npos) << "bad was not simulated";
  // The four corner panels of a group share one film axis above every corner film.
  const auto at = script.find("film_top = ");
  ASSERT_NE(at, std::string::npos) << script;
  const double top = std::stod(script.substr(at + 11));
  double corner = 0.0;
  for (const auto& c : s.result.cases) {
    for (const StepRecord& step : c.simulation.steps) {
      corner = std::max({corner, step.film_skirt_thrust_m * 1e6, step.film_head_anti_m * 1e6,
                         step.film_skirt_anti_m * 1e6, step.film_head_thrust_m * 1e6});
    }
  }
  EXPECT_GT(corner, 0.0);
  EXPECT_GE(top, corner);
  for (const auto& entry : fs::directory_iterator(dir_)) {
    EXPECT_NE(entry.path().filename().string().front(), '.') << "left behind: " << entry.path();
  }
}

}  // namespace
}  // namespace pistonopt
