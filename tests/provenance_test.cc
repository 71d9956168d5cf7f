// The resolved config of a run: one layer (effective_config), every key's value
// (resolved_keys, inputs_json) and its TOML text (config_toml), which loads
// back to the same run.
#include "app/provenance.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "app/config.h"
#include "app/report/json_output.h"

namespace pistonopt {
namespace {

namespace fs = std::filesystem;

const fs::path kConfigDir = fs::path(PISTONOPT_SOURCE_DIR) / "configs";

std::string read(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// base.toml with one line replaced.
std::string base_with(const std::string& from, const std::string& to) {
  std::string text = read(kConfigDir / "base.toml");
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

const std::vector<std::string> kOilSheet = {"lubricant.temperature_C=60", "lubricant.grade=10",
                                            "lubricant.viscosity_100C_mm2_s=2.7",
                                            "lubricant.density_15C_kg_m3=960"};

class Provenance : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("pistonopt_provenance_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }

  // config_toml of config written to dir/name and loaded again.
  ModelConfig round_trip(const ModelConfig& config, const fs::path& dir) {
    fs::create_directories(dir);
    const fs::path path = dir / "resolved.toml";
    std::ofstream(path) << config_toml(config, "# a test\n", dir);
    return load_model_config(path.string());
  }

  fs::path dir_;
};

bool any_override(const ModelConfig& config) {
  for (const auto& [key, given] : config.values()) {
    if (given.from_override) return true;
  }
  return false;
}

// A grid preset set later replaces the file's node counts: they are dropped.
TEST_F(Provenance, EffectiveConfigDropsNodeCountsUnderALaterPreset) {
  const ModelConfig config =
      load_model_config_string(read(kConfigDir / "base.toml"), ".", {"numerics.grid=thesis"});
  const ModelConfig one = effective_config(config);
  EXPECT_EQ(one.find("numerics.axial_nodes"), nullptr);
  EXPECT_EQ(one.find("numerics.circumferential_nodes"), nullptr);
  EXPECT_FALSE(any_override(one));
  EXPECT_EQ(build_options(one).numerics.axial_nodes, 17);
  EXPECT_EQ(build_options(one).numerics.circumferential_nodes, 11);
}

// Node counts set later replace the file's preset: the preset is dropped.
TEST_F(Provenance, EffectiveConfigDropsAPresetUnderLaterNodeCounts) {
  std::string text = base_with("grid = \"custom\"", "grid = \"thesis\"");
  text.erase(text.find("axial_nodes = 33\n"), 17);
  text.erase(text.find("circumferential_nodes = 21\n"), 27);
  const ModelConfig config = load_model_config_string(text, ".", {"numerics.axial_nodes=9"});
  const ModelConfig one = effective_config(config);
  EXPECT_EQ(one.find("numerics.grid"), nullptr);
  EXPECT_EQ(build_options(one).numerics.axial_nodes, 9);
  EXPECT_EQ(build_options(one).numerics.circumferential_nodes,
            build_options(config).numerics.circumferential_nodes);
}

// The oil: the temperature with its data sheet set later replaces the file's
// viscosity, and the other way round.
TEST_F(Provenance, EffectiveConfigKeepsTheLaterOfViscosityAndTemperature) {
  const ModelConfig by_temperature =
      load_model_config_string(read(kConfigDir / "base.toml"), ".", kOilSheet);
  const ModelConfig one = effective_config(by_temperature);
  EXPECT_EQ(one.find("lubricant.viscosity_Pa_s"), nullptr);
  ASSERT_NE(one.find("lubricant.temperature_C"), nullptr);
  EXPECT_EQ(build_options(one).lubricant.viscosity_Pa_s,
            build_options(by_temperature).lubricant.viscosity_Pa_s);

  std::string text = base_with("viscosity_Pa_s = 0.002\n",
                               "temperature_C = 60\ngrade = 10\nviscosity_100C_mm2_s = 2.7\n"
                               "density_15C_kg_m3 = 960\n");
  const ModelConfig by_viscosity =
      load_model_config_string(text, ".", {"lubricant.viscosity_Pa_s=0.004"});
  const ModelConfig two = effective_config(by_viscosity);
  EXPECT_EQ(two.find("lubricant.temperature_C"), nullptr);
  EXPECT_EQ(two.find("lubricant.grade"), nullptr);
  EXPECT_EQ(two.find("lubricant.density_15C_kg_m3"), nullptr);
  EXPECT_EQ(build_options(two).lubricant.viscosity_Pa_s, 0.004);
}

// Both of a pair in one layer is the error build_options reports.
TEST_F(Provenance, EffectiveConfigRejectsAContradictionInOneLayer) {
  const ModelConfig config = load_model_config_string(
      read(kConfigDir / "base.toml"), ".", {"numerics.grid=thesis", "numerics.axial_nodes=9"});
  EXPECT_THROW((void)effective_config(config), ConfigError);
}

// The TOML text loads back to the same value of every key, with the layers
// resolved; a key given is written as an assignment, one not given as a comment.
TEST_F(Provenance, ConfigTomlLoadsBackToEveryKeysValue) {
  std::vector<std::string> sets = kOilSheet;
  sets.insert(sets.end(), {"numerics.grid=thesis", "numerics.step_deg=2"});
  const ModelConfig config = load_model_config_string(read(kConfigDir / "base.toml"), ".", sets);
  const std::string text = config_toml(config, "# a test\n", dir_);
  EXPECT_EQ(text.rfind("# a test\n\n[piston]\n", 0), 0u) << text;
  EXPECT_NE(text.find("\nstep_deg = 2.0\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\ngrid = \"thesis\"\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\n# axial_nodes = 17  (not given)\n"), std::string::npos) << text;
  EXPECT_EQ(text.find("viscosity_Pa_s"), std::string::npos) << "replaced by the temperature";
  const ModelConfig again = round_trip(config, dir_);
  EXPECT_EQ(inputs_json(again), inputs_json(config));
  EXPECT_EQ(build_options(again).lubricant.viscosity_Pa_s,
            build_options(config).lubricant.viscosity_Pa_s);
}

// A pressure table is found from wherever the file is written.
TEST_F(Provenance, ConfigTomlFindsThePressureTable) {
  const ModelConfig config = load_model_config((kConfigDir / "base_table.toml").string());
  const fs::path out = dir_ / "deep" / "er";
  const ModelConfig again = round_trip(config, out);
  const PistonModelOptions a = build_options(config), b = build_options(again);
  EXPECT_EQ(fs::weakly_canonical(b.pressure.table_path),
            fs::weakly_canonical(kConfigDir / "pressure_r600a_lbp.csv"));
  EXPECT_EQ(b.pressure.table.crank_deg, a.pressure.table.crank_deg);
  EXPECT_EQ(b.pressure.table.absolute_Pa, a.pressure.table.absolute_Pa);
  EXPECT_EQ(inputs_json(again), inputs_json(config));
  const std::string text = read(out / "resolved.toml");
  EXPECT_NE(text.find("table = \"../../"), std::string::npos) << "relative to the file: " << text;
}

}  // namespace
}  // namespace pistonopt
