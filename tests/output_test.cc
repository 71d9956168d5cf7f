#include "app/output.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "app/config.h"
#include "app/version.h"

namespace pistonopt {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::size_t count(const std::string& text, char c) {
  std::size_t n = 0;
  for (const char x : text) n += x == c ? 1 : 0;
  return n;
}

// The base config with one key set on the command line.
ModelConfig sample_config() {
  return load_model_config(std::string(PISTONOPT_SOURCE_DIR) + "/configs/base.toml",
                           {"numerics.step_deg=2"});
}

SimulationSummary sample_summary() {
  SimulationSummary s;
  s.status = SimulationStatus::converged;
  s.power_hydrodynamic_W = 2.5;
  s.power_boundary_W = 0.125;
  s.power_total_W = 2.625;
  s.wear_rate_m3_per_s = 1.25e-15;
  s.min_film_m = 1.5e-6;
  s.min_film_crank_deg = 187.5;
  s.min_film_xi_m = 16.57e-3;
  s.head_land_flow_m3_per_s = 3e-9;
  s.cycles = 7;
  s.periodic_residual = 1e-7;
  return s;
}

TEST(OutputTest, SummaryJsonHasTheKeysInTheirUnits) {
  const std::string json = summary_json(sample_summary(), sample_config());
  for (const char* key :
       {"power_hydrodynamic_W", "power_boundary_W", "power_total_W", "wear_rate_m3_per_s",
        "min_film_um", "min_film_crank_deg", "contact_fraction", "head_land_flow_mm3_per_s",
        "cycles", "converged", "periodic_residual", "wall_time_s", "status", "message",
        "min_film_xi_mm", "min_film_theta_deg", "shooting_iterations", "steps_per_cycle"}) {
    const std::string quoted = std::string("\"").append(key).append("\": ");
    EXPECT_NE(json.find(quoted), std::string::npos) << key;
  }
  EXPECT_NE(json.find("\"min_film_um\": 1.5,"), std::string::npos) << json;
  EXPECT_NE(json.find("\"head_land_flow_mm3_per_s\": 3,"), std::string::npos) << json;
  EXPECT_NE(json.find("\"min_film_xi_mm\": 16.57,"), std::string::npos) << json;
  EXPECT_NE(json.find("\"converged\": true"), std::string::npos);
  EXPECT_NE(json.find("\"cycles\": 7,"), std::string::npos);
  EXPECT_EQ(count(json, '{'), 2u) << "the summary and its inputs";
  EXPECT_EQ(count(json, '}'), 2u);
}

// The summary says which program wrote it and every key's value in the run:
// as given (the file's, then --set's), else the default, null where none applies.
TEST(OutputTest, SummaryJsonHasTheVersionAndEveryInput) {
  const nlohmann::json doc = nlohmann::json::parse(summary_json(sample_summary(), sample_config()));
  EXPECT_EQ(doc.at("version").get<std::string>(), version_label());
  const nlohmann::json& inputs = doc.at("inputs");
  EXPECT_EQ(inputs.size(), key_registry().size());
  for (const KeySpec& spec : key_registry()) EXPECT_TRUE(inputs.contains(spec.name)) << spec.name;
  EXPECT_EQ(inputs.at("numerics.step_deg").get<double>(), 2.0) << "given by --set";
  EXPECT_EQ(inputs.at("piston.clearance_um").get<double>(), 3.0) << "given in the file";
  EXPECT_EQ(inputs.at("model.cavitation").get<std::string>(), "half_sommerfeld");
  EXPECT_TRUE(inputs.at("lubricant.temperature_C").is_null()) << "the viscosity is given";
  EXPECT_TRUE(inputs.at("lubricant.viscosity_100C_mm2_s").is_null());
  EXPECT_TRUE(inputs.at("pressure.table").is_null()) << "the ideal cycle";
}

// A key not given has its default, one derived from other keys its derived value.
TEST(OutputTest, SummaryJsonInputsHoldTheDefaultsOfKeysNotGiven) {
  std::string text = read(std::string(PISTONOPT_SOURCE_DIR) + "/configs/base.toml");
  for (const std::string line :
       {"film_floor_fraction = 0.01\n", "inertia_kg_m2 = 1.959e-6\n", "grid = \"custom\"\n"}) {
    const auto at = text.find(line);
    ASSERT_NE(at, std::string::npos) << line;
    text.erase(at, line.size());
  }
  const ModelConfig config = load_model_config_string(text);
  ASSERT_EQ(config.find("numerics.film_floor_fraction"), nullptr);
  const nlohmann::json inputs =
      nlohmann::json::parse(summary_json(sample_summary(), config)).at("inputs");
  EXPECT_EQ(inputs.at("numerics.film_floor_fraction").get<double>(), 0.01);
  EXPECT_EQ(inputs.at("numerics.grid").get<std::string>(), "custom");
  EXPECT_EQ(inputs.at("piston.inertia_kg_m2").get<double>(),
            build_options(config).piston.inertia_kg_m2);
}

TEST(OutputTest, NonFiniteNumbersBecomeNullAndStringsAreEscaped) {
  SimulationSummary s = sample_summary();
  s.status = SimulationStatus::numerical_failure;
  s.periodic_residual = std::numeric_limits<double>::quiet_NaN();
  s.power_total_W = std::numeric_limits<double>::infinity();
  s.message = "Newton \"failed\"\nat 12 deg";
  const std::string json = summary_json(s, sample_config());
  EXPECT_NE(json.find("\"periodic_residual\": null"), std::string::npos) << json;
  EXPECT_NE(json.find("\"power_total_W\": null"), std::string::npos) << json;
  EXPECT_EQ(json.find("nan"), std::string::npos) << json;
  EXPECT_EQ(json.find("inf"), std::string::npos) << json;
  EXPECT_NE(json.find("\"converged\": false"), std::string::npos);
  EXPECT_NE(json.find("\"status\": \"numerical_failure\""), std::string::npos);
  EXPECT_NE(json.find("\"message\": \"Newton \\\"failed\\\"\\nat 12 deg\""), std::string::npos)
      << json;
}

TEST(OutputTest, NumbersRoundTrip) {
  SimulationSummary s = sample_summary();
  s.power_total_W = 0.1 + 0.2;
  const std::string json = summary_json(s, sample_config());
  const std::string key = "\"power_total_W\": ";
  const auto at = json.find(key) + key.size();
  EXPECT_EQ(std::stod(json.substr(at)), 0.1 + 0.2);
}

TEST(OutputTest, TextSummarySaysWhenNotConverged) {
  SimulationSummary s = sample_summary();
  EXPECT_EQ(summary_text(s).find("NOT"), std::string::npos);
  s.status = SimulationStatus::not_converged;
  s.message = "cycle budget spent";
  const std::string text = summary_text(s);
  EXPECT_NE(text.find("NOT at the periodic steady state"), std::string::npos);
  EXPECT_NE(text.find("cycle budget spent"), std::string::npos);
  EXPECT_NE(text.find("2.625 W"), std::string::npos) << text;
}

TEST(OutputTest, CycleCsvHasOneRowPerStepWithUnitsInTheHeader) {
  std::vector<StepRecord> steps(3);
  for (std::size_t i = 0; i < steps.size(); ++i) {
    steps[i].crank_deg = 120.0 * static_cast<double>(i + 1);
    steps[i].cylinder_pressure_Pa = 7.6e5;
    steps[i].film_skirt_thrust_m = 2.5e-6;
    steps[i].x_cm_m = -1e-6;
    steps[i].tilt_rad = 2e-4;
  }
  steps[1].power_hyd_W = std::numeric_limits<double>::quiet_NaN();
  const std::string csv = cycle_csv(steps);
  std::istringstream lines(csv);
  std::string header;
  std::getline(lines, header);
  EXPECT_EQ(header.rfind("crank_deg,p_cyl_bar,U_m_s,F_pin_N,x_cm_um,tilt_mrad,", 0), 0u);
  EXPECT_NE(header.find("h_skirt_thrust_um,h_skirt_anti_um,h_head_thrust_um,h_head_anti_um"),
            std::string::npos);
  const std::size_t columns = count(header, ',') + 1;
  EXPECT_EQ(columns, cycle_csv_columns().size());
  std::string row;
  std::size_t rows = 0;
  while (std::getline(lines, row)) {
    ++rows;
    EXPECT_EQ(count(row, ',') + 1, columns) << row;
  }
  EXPECT_EQ(rows, steps.size());
  EXPECT_NE(csv.find("\n120,7.6,0,0,-1,0.2,0,0,2.5,"), std::string::npos) << csv;
}

TEST(OutputTest, FilesAreWrittenThroughATemporaryAndRenamed) {
  const fs::path dir = fs::temp_directory_path() /
                       ("pistonopt_output_test_" + std::to_string(::getpid())) / "nested";
  SimulationResult result;
  result.summary = sample_summary();
  result.steps.resize(2);
  const auto files = write_results(dir, result, sample_config());
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(read(dir / "summary.json"), summary_json(result.summary, sample_config()));
  EXPECT_EQ(read(dir / "cycle.csv"), cycle_csv(result.steps));
  write_file_atomic(dir / "summary.json", "{}\n");  // replaces an existing file
  EXPECT_EQ(read(dir / "summary.json"), "{}\n");
  std::size_t entries = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    ++entries;
    EXPECT_NE(entry.path().filename().string().front(), '.') << entry.path();
  }
  EXPECT_EQ(entries, 2u);
  EXPECT_THROW(write_file_atomic(dir / "no_such_dir" / "x.txt", "x"), std::runtime_error);
  fs::remove_all(dir.parent_path());
}

TEST(OutputTest, PlotsWithoutStepsAreSkippedWithAReason) {
  const fs::path dir =
      fs::temp_directory_path() / ("pistonopt_output_plot_test_" + std::to_string(::getpid()));
  const PlotReport report = write_plots(dir, SimulationResult{}, PistonModelOptions{}, "t");
  EXPECT_FALSE(report.ok);
  EXPECT_FALSE(report.message.empty());
  EXPECT_TRUE(report.files.empty());
  std::error_code ignored;
  fs::remove_all(dir, ignored);
}

}  // namespace
}  // namespace pistonopt
