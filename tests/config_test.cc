#include "app/config.h"

#include <gtest/gtest.h>
#include <toml++/toml.h>
#include <unistd.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "optim/key_registry.h"

namespace pistonopt {
namespace {

namespace fs = std::filesystem;

const fs::path kSourceDir = PISTONOPT_SOURCE_DIR;

// The required keys of the base case; everything else from the defaults.
std::map<std::string, std::string> minimal_config() {
  return {
      {"piston.diameter_mm", "25.40"},
      {"piston.length_mm", "16.57"},
      {"piston.mass_kg", "0.031"},
      {"piston.cm_from_skirt_mm", "8.965"},
      {"piston.wristpin_from_skirt_mm", "6.665"},
      {"piston.clearance_um", "3"},  // an integer where a float is expected is fine
      {"groove.edge_from_skirt_mm", "7.04"},
      {"groove.width_mm", "2.82"},
      {"crank.speed_rpm", "3000"},
      {"crank.radius_mm", "11.40"},
      {"crank.rod_length_mm", "47.00"},
      {"crank.offset_mm", "2.7"},
      {"crank.rod_mass_kg", "0.027"},
      {"lubricant.viscosity_Pa_s", "0.002"},
      {"pressure.shell_bar", "0.624"},
      {"pressure.discharge_bar", "7.6"},
  };
}

// Renders dotted keys as TOML tables; a key without a dot goes to the top level.
std::string render(const std::map<std::string, std::string>& values) {
  std::ostringstream top;
  std::map<std::string, std::ostringstream> sections;
  for (const auto& [key, literal] : values) {
    const auto dot = key.find('.');
    if (dot == std::string::npos) {
      top << key << " = " << literal << "\n";
    } else {
      sections[key.substr(0, dot)] << key.substr(dot + 1) << " = " << literal << "\n";
    }
  }
  std::string text = top.str();
  for (const auto& [name, body] : sections) text += "\n[" + name + "]\n" + body.str();
  return text;
}

class ConfigTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("pistonopt_config_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    std::ofstream(dir_ / "malformed.csv") << "crank_deg,p_bar\n0,1.0\n90,abc\n180,2.0\n";
    std::ofstream(dir_ / "good.csv") << "# angle, bar\n0,7.0\n90,1.0\n180,0.6\n270,2.0\n";
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }

  PistonModelOptions load(const std::map<std::string, std::string>& values,
                          const std::vector<std::string>& overrides = {}) const {
    return load_config_string(render(values), dir_.string(), overrides, "test.toml");
  }

  fs::path dir_;
};

struct BadCase {
  const char* name;
  // key -> TOML literal; std::nullopt removes the key from the minimal config.
  std::vector<std::pair<std::string, std::optional<std::string>>> edits;
  std::vector<std::string> overrides;
  std::vector<std::string> expected;  // substrings of the error message
};

const std::vector<BadCase> kBadCases = {
    {"typo key",
     {{"piston.clearence_um", "3.0"}},
     {},
     {"unknown key piston.clearence_um", "did you mean piston.clearance_um"}},
    {"unknown section",
     {{"pistn.diameter_mm", "25.4"}},
     {},
     {"unknown table [pistn]", "did you mean piston"}},
    {"top-level key", {{"clearance_um", "3.0"}}, {}, {"unknown key clearance_um"}},
    {"wrong type string for float",
     {{"piston.clearance_um", "\"three\""}},
     {},
     {"piston.clearance_um", "got string \"three\"", "expected float"}},
    {"wrong type float for integer",
     {{"numerics.axial_nodes", "33.5"}},
     {},
     {"numerics.axial_nodes", "got float 33.5", "expected integer"}},
    {"wrong type integer for boolean",
     {{"groove.enabled", "1"}},
     {},
     {"groove.enabled", "got integer 1", "expected boolean"}},
    {"wrong type array",
     {{"piston.mass_kg", "[0.031]"}},
     {},
     {"piston.mass_kg", "got array", "expected float"}},
    {"section is not a table",
     {{"lubricant.viscosity_Pa_s", std::nullopt}, {"lubricant", "0.002"}},
     {},
     {"lubricant must be a table"}},
    {"TOML syntax error", {{"piston.clearance_um", "3.0.0"}}, {}, {"test.toml:", "syntax"}},
    {"not finite", {{"piston.clearance_um", "nan"}}, {}, {"piston.clearance_um", "finite"}},
    {"clearance 0",
     {{"piston.clearance_um", "0"}},
     {},
     {"piston.clearance_um = 0", "inside (0, piston.diameter_mm / 2 = 12700 um)"}},
    {"negative clearance",
     {{"piston.clearance_um", "-3.0"}},
     {},
     {"piston.clearance_um = -3", "inside (0, piston.diameter_mm / 2 = 12700 um)"}},
    {"clearance beyond the radius",
     {{"piston.clearance_um", "13000"}},
     {},
     {"piston.clearance_um = 13000", "radius"}},
    {"non-positive diameter", {{"piston.diameter_mm", "0"}}, {}, {"piston.diameter_mm = 0"}},
    {"groove outside the piston",
     {{"groove.edge_from_skirt_mm", "20.0"}},
     {},
     {"groove.edge_from_skirt_mm = 20", "piston.length_mm = 16.57"}},
    {"groove touching the skirt end",
     {{"groove.edge_from_skirt_mm", "0.0"}},
     {},
     {"groove.edge_from_skirt_mm = 0"}},
    {"groove overlapping the head end",
     {{"groove.edge_from_skirt_mm", "15.0"}},
     {},
     {"groove.width_mm = 2.82", "groove.edge_from_skirt_mm + groove.width_mm = 17.82",
      "piston.length_mm = 16.57", "head end"}},
    {"zero groove width", {{"groove.width_mm", "0"}}, {}, {"groove.width_mm = 0"}},
    {"zero groove depth", {{"groove.depth_mm", "0"}}, {}, {"groove.depth_mm = 0"}},
    {"wristpin outside",
     {{"piston.wristpin_from_skirt_mm", "17.0"}},
     {},
     {"piston.wristpin_from_skirt_mm = 17", "(0, piston.length_mm = 16.57)"}},
    {"cm outside",
     {{"piston.cm_from_skirt_mm", "-1.0"}},
     {},
     {"piston.cm_from_skirt_mm = -1", "(0, piston.length_mm = 16.57)"}},
    {"two axial nodes",
     {{"numerics.axial_nodes", "2"}},
     {},
     {"numerics.axial_nodes = 2", "[3, 2001]"}},
    {"three axial nodes with a groove",
     {{"numerics.axial_nodes", "3"}},
     {},
     {"numerics.axial_nodes = 3", "[4, 2001] with a groove"}},
    {"skirt land takes every interval",
     {{"numerics.axial_nodes", "9"}, {"numerics.skirt_land_intervals", "7"}},
     {},
     {"numerics.skirt_land_intervals = 7", "[0, numerics.axial_nodes - 3 = 6] with a groove"}},
    {"negative skirt land intervals",
     {{"numerics.skirt_land_intervals", "-1"}},
     {},
     {"numerics.skirt_land_intervals = -1"}},
    {"two circumferential nodes",
     {{"numerics.circumferential_nodes", "2"}},
     {},
     {"numerics.circumferential_nodes = 2"}},
    {"negative viscosity",
     {{"lubricant.viscosity_Pa_s", "-0.002"}},
     {},
     {"lubricant.viscosity_Pa_s = -0.002", "> 0"}},
    {"step not dividing 360",
     {{"numerics.step_deg", "0.7"}},
     {},
     {"numerics.step_deg = 0.7", "divisor of 360"}},
    {"step too large",
     {{"numerics.step_deg", "12.0"}},
     {},
     {"numerics.step_deg = 12", "[0.0036, 10]"}},
    {"zero max cycles", {{"numerics.max_cycles", "0"}}, {}, {"numerics.max_cycles = 0"}},
    {"coarse start factor too large",
     {{"numerics.coarse_start_factor", "9"}},
     {},
     {"numerics.coarse_start_factor = 9", "[1, 8]"}},
    {"zero coarse start factor",
     {{"numerics.coarse_start_factor", "0"}},
     {},
     {"numerics.coarse_start_factor = 0", "[1, 8]"}},
    {"film floor too large",
     {{"numerics.film_floor_fraction", "0.6"}},
     {},
     {"numerics.film_floor_fraction = 0.6", "(0, 0.5]"}},
    {"pattern ratio out of the tables",
     {{"surface.pattern_ratio", "10"}},
     {},
     {"surface.pattern_ratio = 10", "[1/9, 9]"}},
    {"negative boundary friction",
     {{"surface.boundary_friction", "-0.1"}},
     {},
     {"surface.boundary_friction = -0.1", ">= 0"}},
    {"zero hardness", {{"surface.hardness_Pa", "0"}}, {}, {"surface.hardness_Pa = 0"}},
    {"patch angle beyond 90",
     {{"model.patch_half_angle_deg", "95.0"}},
     {},
     {"model.patch_half_angle_deg = 95", "(0, 90]"}},
    {"rod too short to turn",
     {{"crank.rod_length_mm", "10.0"}},
     {},
     {"crank.rod_length_mm = 10", "crank.radius_mm + |crank.offset_mm| = 14.1 "}},
    {"rod cm beyond the rod",
     {{"crank.rod_cm_from_big_end_mm", "50.0"}},
     {},
     {"crank.rod_cm_from_big_end_mm = 50"}},
    {"zero speed", {{"crank.speed_rpm", "0"}}, {}, {"crank.speed_rpm = 0"}},
    {"discharge below shell",
     {{"pressure.discharge_bar", "0.5"}},
     {},
     {"pressure.discharge_bar = 0.5", "pressure.shell_bar = 0.624"}},
    {"polytropic exponent",
     {{"pressure.polytropic_exponent", "2.5"}},
     {},
     {"pressure.polytropic_exponent = 2.5"}},
    {"missing table file",
     {{"pressure.source", "\"table\""}, {"pressure.table", "\"missing.csv\""}},
     {},
     {"pressure.table = \"missing.csv\"", "no such file", "missing.csv"}},
    {"malformed table",
     {{"pressure.source", "\"table\""}, {"pressure.table", "\"malformed.csv\""}},
     {},
     {"pressure.table = \"malformed.csv\"", "not a valid pressure table", "malformed.csv:3"}},
    {"empty table path",
     {{"pressure.source", "\"table\""}, {"pressure.table", "\"\""}},
     {},
     {"pressure.table = \"\"", "non-empty"}},
    {"missing required key",
     {{"piston.clearance_um", std::nullopt}},
     {},
     {"missing required key piston.clearance_um", "radial clearance"}},
    {"missing groove width",
     {{"groove.width_mm", std::nullopt}},
     {},
     {"missing required key groove.width_mm", "groove.enabled = true",
      "groove.edge_from_skirt_mm + groove.width_mm < piston.length_mm"}},
    {"missing discharge pressure",
     {{"pressure.discharge_bar", std::nullopt}},
     {},
     {"missing required key pressure.discharge_bar", "pressure.source = \"ideal\""}},
    {"missing table",
     {{"pressure.source", "\"table\""}},
     {},
     {"missing required key pressure.table"}},
    {"bad enum string",
     {{"model.cavitation", "\"reynold\""}},
     {},
     {"model.cavitation = \"reynold\"", "\"half_sommerfeld\", \"reynolds\""}},
    {"bad pressure source",
     {{"pressure.source", "\"file\""}},
     {},
     {"pressure.source = \"file\"", "\"ideal\", \"table\""}},
    {"bad Reynolds model",
     {{"model.reynolds", "\"rough\""}},
     {},
     {"model.reynolds = \"rough\"", "\"standard\", \"average\""}},
    {"piston roughness without bore roughness",
     {{"surface.piston_roughness_um", "0.3"}},
     {},
     {"surface.piston_roughness_um", "surface.bore_roughness_um"}},
    {"negative bore roughness",
     {{"surface.piston_roughness_um", "0.3"}, {"surface.bore_roughness_um", "-0.1"}},
     {},
     {"surface.bore_roughness_um = -0.1", ">= 0"}},
    {"combined roughness contradicts the two surfaces",
     {{"surface.roughness_um", "0.36"},
      {"surface.piston_roughness_um", "0.3"},
      {"surface.bore_roughness_um", "0.4"}},
     {},
     {"surface.roughness_um = 0.36", "0.5"}},
    {"--set unknown key",
     {},
     {"piston.clearence_um=3"},
     {"--set piston.clearence_um=3", "unknown key piston.clearence_um",
      "did you mean piston.clearance_um"}},
    {"--set key without its unit",
     {},
     {"piston.inertia=2e-6"},
     {"unknown key piston.inertia", "did you mean piston.inertia_kg_m2"}},
    {"--set unknown section", {}, {"cylinder.bore_mm=25"}, {"unknown key cylinder.bore_mm"}},
    {"--set wrong type",
     {},
     {"numerics.axial_nodes=many"},
     {"--set numerics.axial_nodes=many", "got string \"many\"", "expected integer"}},
    {"--set wrong type boolean",
     {},
     {"model.inertia=1"},
     {"model.inertia", "got integer 1", "expected boolean"}},
    {"--set out of range",
     {},
     {"piston.clearance_um=-1"},
     {"--set piston.clearance_um=-1", "piston.clearance_um = -1", "inside (0, "}},
    {"--set without value", {}, {"piston.clearance_um"}, {"KEY=VALUE"}},
    {"--set bad enum",
     {},
     {"model.patches=triple"},
     {"model.patches = \"triple\"", "\"double\", \"single\""}},
    {"unknown linear solver",
     {},
     {"numerics.linear_solver=cholmod"},
     {"numerics.linear_solver = \"cholmod\"", "\"banded_ldlt\", \"simplicial_ldlt\""}},
    {"unknown periodic method",
     {},
     {"numerics.periodic_method=newton_picard"},
     {"numerics.periodic_method = \"newton_picard\"", "\"shooting_fd_monodromy\""}},
    {"solver flag not a bool",
     {},
     {"numerics.accept_small_newton_update=1"},
     {"numerics.accept_small_newton_update"}},
};

TEST_F(ConfigTest, BadConfigsAreRejectedNamingTheKeyAndValue) {
  for (const BadCase& c : kBadCases) {
    SCOPED_TRACE(c.name);
    auto values = minimal_config();
    for (const auto& [key, literal] : c.edits) {
      if (literal) {
        values[key] = *literal;
      } else {
        values.erase(key);
      }
    }
    try {
      (void)load(values, c.overrides);
      ADD_FAILURE() << "no ConfigError for: " << c.name;
    } catch (const ConfigError& e) {
      const std::string message = e.what();
      for (const auto& expected : c.expected) {
        EXPECT_NE(message.find(expected), std::string::npos)
            << "message: " << message << "\nexpected to contain: " << expected;
      }
    }
  }
}

TEST_F(ConfigTest, ErrorCarriesTheKeyAndTheLine) {
  auto values = minimal_config();
  values["piston.clearance_um"] = "0";
  try {
    (void)load(values);
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "piston.clearance_um");
    // "test.toml:LINE: piston.clearance_um = 0 ..."
    const std::string message = e.what();
    ASSERT_EQ(message.rfind("test.toml:", 0), 0u) << message;
    EXPECT_TRUE(std::isdigit(static_cast<unsigned char>(message[10]))) << message;
  }
}

TEST_F(ConfigTest, MissingConfigFileIsAConfigError) {
  EXPECT_THROW((void)load_config((dir_ / "no_such.toml").string()), ConfigError);
}

TEST_F(ConfigTest, BaseConfigLoadsInSiUnits) {
  const PistonModelOptions o = load_config((kSourceDir / "configs/base.toml").string());
  const auto near = [](double a, double b) { return std::abs(a - b) <= 1e-14 * std::abs(b); };
  EXPECT_TRUE(near(o.piston.clearance_m, 3e-6)) << o.piston.clearance_m;
  EXPECT_TRUE(near(o.piston.diameter_m, 25.40e-3));
  EXPECT_TRUE(near(o.piston.length_m, 16.57e-3));
  EXPECT_TRUE(near(o.piston.cm_from_skirt_m, 8.965e-3));
  EXPECT_TRUE(near(o.piston.wristpin_from_skirt_m, 6.665e-3));
  EXPECT_TRUE(near(o.piston.inertia_kg_m2, 1.959e-6));
  EXPECT_TRUE(o.groove.enabled);
  EXPECT_TRUE(near(o.groove.edge_from_skirt_m, 7.04e-3));
  EXPECT_TRUE(near(o.groove.width_m, 2.82e-3));
  EXPECT_TRUE(near(o.groove.depth_m, 0.3e-3));
  EXPECT_NEAR(o.crank.speed_rad_s, 314.159265358979, 1e-9);
  EXPECT_TRUE(near(o.crank.crank_radius_m, 11.40e-3));
  EXPECT_TRUE(near(o.crank.rod_length_m, 47.00e-3));
  EXPECT_TRUE(near(o.crank.offset_m, 2.7e-3));
  EXPECT_TRUE(near(o.crank.rod_cm_from_big_end_m, 15.667e-3));
  EXPECT_TRUE(near(o.lubricant.viscosity_Pa_s, 0.002));
  EXPECT_TRUE(near(o.surface.roughness_m, 0.36e-6));
  EXPECT_TRUE(near(o.surface.pattern_ratio, 6.0));
  EXPECT_EQ(o.model.reynolds, ReynoldsModel::standard);
  EXPECT_EQ(o.model.cavitation, CavitationModel::half_sommerfeld);
  EXPECT_EQ(o.model.patches, PatchLayout::double_patch);
  EXPECT_TRUE(near(o.model.patch_half_angle_rad, 50.0 * std::numbers::pi / 180.0));
  EXPECT_TRUE(near(o.numerics.step_rad, 0.5 * std::numbers::pi / 180.0));
  EXPECT_TRUE(near(o.pressure.shell_Pa, 0.624e5));
  EXPECT_EQ(o.pressure.ideal.suction_Pa, o.pressure.shell_Pa);
  EXPECT_EQ(o.pressure.source, PressureSource::ideal);
  EXPECT_TRUE(near(o.pressure.ideal.discharge_Pa, 7.6e5));
  EXPECT_TRUE(near(o.pressure.ideal.polytropic_exponent, 1.1));
  EXPECT_TRUE(near(o.pressure.ideal.clearance_volume_fraction, 0.03));
  EXPECT_TRUE(near(o.pressure.ideal.suction_valve_drop_Pa, 0.05e5));
  EXPECT_TRUE(near(o.pressure.ideal.discharge_valve_overpressure_Pa, 0.4e5));
}

TEST_F(ConfigTest, BaseConfigStatesEveryKey) {
  const toml::table base = toml::parse_file((kSourceDir / "configs/base.toml").string());
  for (const auto& spec : key_registry()) {
    if (spec.name == "pressure.table") continue;  // only with source = "table"
    // The oil's data sheet: only instead of lubricant.viscosity_Pa_s (in a comment there).
    if (spec.name.rfind("lubricant.", 0) == 0 && spec.name != "lubricant.viscosity_Pa_s") {
      continue;
    }
    // Thermal growth: any key turns it on (in a comment there).
    if (spec.name.rfind("thermal.", 0) == 0) continue;
    // The bore's length: omitted, the piston never leaves the bore (in a comment there).
    if (spec.name == "bore.length_mm") continue;
    EXPECT_TRUE(base.at_path(spec.name)) << spec.name << " is not stated in configs/base.toml";
  }
}

TEST_F(ConfigTest, BaseTableConfigDiffersFromBaseOnlyInThePressureSource) {
  const PistonModelOptions base = load_config((kSourceDir / "configs/base.toml").string());
  const PistonModelOptions table = load_config((kSourceDir / "configs/base_table.toml").string());
  EXPECT_EQ(table.pressure.source, PressureSource::table);
  EXPECT_EQ(fs::path(table.pressure.table_path),
            (kSourceDir / "configs/pressure_r600a_lbp.csv").lexically_normal());
  // Same machine, model and numerics.
  const auto same = [](double a, double b) { return a == b; };
  EXPECT_TRUE(same(table.piston.clearance_m, base.piston.clearance_m));
  EXPECT_TRUE(same(table.piston.inertia_kg_m2, base.piston.inertia_kg_m2));
  EXPECT_TRUE(same(table.piston.wristpin_from_skirt_m, base.piston.wristpin_from_skirt_m));
  EXPECT_TRUE(same(table.groove.edge_from_skirt_m, base.groove.edge_from_skirt_m));
  EXPECT_TRUE(same(table.groove.width_m, base.groove.width_m));
  EXPECT_TRUE(same(table.crank.rod_cm_from_big_end_m, base.crank.rod_cm_from_big_end_m));
  EXPECT_TRUE(same(table.lubricant.viscosity_Pa_s, base.lubricant.viscosity_Pa_s));
  EXPECT_TRUE(same(table.surface.hardness_Pa, base.surface.hardness_Pa));
  EXPECT_EQ(table.model.cavitation, base.model.cavitation);
  EXPECT_EQ(table.numerics.axial_nodes, base.numerics.axial_nodes);
  EXPECT_EQ(table.numerics.circumferential_nodes, base.numerics.circumferential_nodes);
  EXPECT_TRUE(same(table.numerics.step_rad, base.numerics.step_rad));
  EXPECT_TRUE(same(table.pressure.shell_Pa, base.pressure.shell_Pa));
}

TEST_F(ConfigTest, DefaultsFillIn) {
  const PistonModelOptions o = load(minimal_config());
  const PistonModelOptions defaults;
  EXPECT_EQ(o.numerics.axial_nodes, defaults.numerics.axial_nodes);
  EXPECT_EQ(o.numerics.circumferential_nodes, defaults.numerics.circumferential_nodes);
  EXPECT_EQ(o.numerics.step_rad, defaults.numerics.step_rad);
  EXPECT_EQ(o.numerics.periodic_tolerance, defaults.numerics.periodic_tolerance);
  EXPECT_EQ(o.numerics.max_cycles, defaults.numerics.max_cycles);
  EXPECT_EQ(o.numerics.film_floor_fraction, defaults.numerics.film_floor_fraction);
  EXPECT_EQ(o.surface.roughness_m, defaults.surface.roughness_m);
  EXPECT_EQ(o.surface.sigma_eta_beta, defaults.surface.sigma_eta_beta);
  EXPECT_EQ(o.surface.wear_coefficient, defaults.surface.wear_coefficient);
  EXPECT_EQ(o.groove.depth_m, defaults.groove.depth_m);
  EXPECT_EQ(o.model.cavitation, CavitationModel::reynolds);  // the tool's default
  EXPECT_EQ(o.model.patch_edge, defaults.model.patch_edge);
  EXPECT_EQ(o.model.inertia, defaults.model.inertia);
  EXPECT_EQ(o.pressure.ideal.polytropic_exponent, defaults.pressure.ideal.polytropic_exponent);
  EXPECT_EQ(o.pressure.interpolation, defaults.pressure.interpolation);
  // Derived defaults: solid-cylinder inertia and the rod's centre of mass at l / 3.
  const double r = 0.5 * 25.40e-3;
  const double l = 16.57e-3;
  EXPECT_NEAR(o.piston.inertia_kg_m2, 0.031 * (3 * r * r + l * l) / 12.0, 1e-20);
  EXPECT_NEAR(o.piston.inertia_kg_m2, 1.959e-6, 1e-9);
  EXPECT_NEAR(o.crank.rod_cm_from_big_end_m, 47.00e-3 / 3.0, 1e-15);

  auto values = minimal_config();
  values["crank.rod_length_mm"] = "60";
  EXPECT_NEAR(load(values).crank.rod_cm_from_big_end_m, 20e-3, 1e-15);
}

TEST_F(ConfigTest, GrooveCanBeDisabledWithoutItsGeometry) {
  auto values = minimal_config();
  values.erase("groove.edge_from_skirt_mm");
  values.erase("groove.width_mm");
  values["groove.enabled"] = "false";
  EXPECT_FALSE(load(values).groove.enabled);
}

// The numerics variants of the Performance section are config keys.
TEST_F(ConfigTest, SolverVariantsAreConfigKeys) {
  const PistonModelOptions defaults = load(minimal_config(), {});
  EXPECT_EQ(defaults.numerics.linear_solver, LinearSolverKind::banded_ldlt);
  EXPECT_EQ(defaults.numerics.integrator, IntegratorKind::bdf2);
  EXPECT_EQ(defaults.numerics.jacobian, JacobianKind::analytic);
  EXPECT_EQ(defaults.numerics.periodic_method, PeriodicMethod::shooting);
  EXPECT_TRUE(defaults.numerics.accept_small_newton_update);
  const PistonModelOptions o =
      load(minimal_config(),
           {"numerics.linear_solver=simplicial_ldlt", "numerics.integrator=backward_euler",
            "numerics.jacobian=finite_difference", "numerics.periodic_method=plain",
            "numerics.accept_small_newton_update=false"});
  EXPECT_EQ(o.numerics.linear_solver, LinearSolverKind::simplicial_ldlt);
  EXPECT_EQ(o.numerics.integrator, IntegratorKind::backward_euler);
  EXPECT_EQ(o.numerics.jacobian, JacobianKind::finite_difference);
  EXPECT_EQ(o.numerics.periodic_method, PeriodicMethod::plain);
  EXPECT_FALSE(o.numerics.accept_small_newton_update);
  EXPECT_EQ(load(minimal_config(), {"numerics.periodic_method=shooting_fd_monodromy"})
                .numerics.periodic_method,
            PeriodicMethod::shooting_fd_monodromy);
}

TEST_F(ConfigTest, OverridesWork) {
  const PistonModelOptions o =
      load(minimal_config(),
           {"piston.clearance_um=4.5", "model.inertia=false", "model.cavitation=half_sommerfeld",
            "numerics.axial_nodes = 17", "crank.speed_rpm=3600", "model.patches=\"single\"",
            "groove.edge_from_skirt_mm=5.04", "groove.width_mm=4.82",
            "piston.clearance_um=4"});  // the last one wins
  EXPECT_NEAR(o.piston.clearance_m, 4e-6, 1e-20);
  EXPECT_FALSE(o.model.inertia);
  EXPECT_EQ(o.model.cavitation, CavitationModel::half_sommerfeld);
  EXPECT_EQ(o.model.patches, PatchLayout::single_patch);
  EXPECT_EQ(o.numerics.axial_nodes, 17);
  EXPECT_NEAR(o.crank.speed_rad_s, 3600 * 2 * std::numbers::pi / 60, 1e-12);
  EXPECT_NEAR(o.groove.edge_from_skirt_m, 5.04e-3, 1e-18);
  EXPECT_NEAR(o.groove.width_m, 4.82e-3, 1e-18);
}

TEST_F(ConfigTest, PressureTableIsResolvedAgainstTheConfigDirectory) {
  auto values = minimal_config();
  values["pressure.source"] = "\"table\"";
  values["pressure.table"] = "\"good.csv\"";
  values["pressure.interpolation"] = "\"linear\"";
  const PistonModelOptions o = load(values);
  EXPECT_EQ(o.pressure.source, PressureSource::table);
  EXPECT_EQ(o.pressure.interpolation, PressureInterpolation::linear);
  EXPECT_EQ(fs::path(o.pressure.table_path), (dir_ / "good.csv").lexically_normal());

  // From a file: relative to the file's directory, not to the current one.
  const fs::path sub = dir_ / "sub";
  fs::create_directories(sub);
  fs::copy_file(dir_ / "good.csv", sub / "good.csv");
  std::ofstream(sub / "c.toml") << render(values);
  const PistonModelOptions from_file = load_config((sub / "c.toml").string());
  EXPECT_EQ(fs::path(from_file.pressure.table_path), (sub / "good.csv").lexically_normal());

  // --set with an absolute path.
  const PistonModelOptions overridden =
      load(values, {"pressure.table=" + (sub / "good.csv").string()});
  EXPECT_EQ(fs::path(overridden.pressure.table_path), (sub / "good.csv").lexically_normal());
}

// docs/configuration.md is generated (pistonopt keys --markdown): it must be
// what the registry gives now.
TEST_F(ConfigTest, ConfigurationDocIsWhatTheRegistryGenerates) {
  std::ifstream in(kSourceDir / "docs" / "configuration.md");
  ASSERT_TRUE(in) << "docs/configuration.md missing";
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), registry_markdown())
      << "docs/configuration.md is out of date: run build/pistonopt keys --markdown > "
         "docs/configuration.md";
}

TEST(PistonModelOptionsTest, DefaultsAreValid) { EXPECT_NO_THROW(PistonModelOptions{}.validate()); }

TEST(PistonModelOptionsTest, ValidateNamesTheField) {
  const auto message_of = [](const PistonModelOptions& o) -> std::string {
    try {
      o.validate();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return {};
  };
  PistonModelOptions o;
  o.piston.clearance_m = -1e-6;
  EXPECT_NE(message_of(o).find("piston.clearance_m = -1e-06"), std::string::npos) << message_of(o);
  o = {};
  o.groove.width_m = 10e-3;
  EXPECT_NE(message_of(o).find("groove.edge_from_skirt_m + groove.width_m"), std::string::npos);
  o = {};
  o.numerics.step_rad = 0.7 * std::numbers::pi / 180;
  EXPECT_NE(message_of(o).find("numerics.step_rad"), std::string::npos);
  o = {};
  o.numerics.circumferential_nodes = 2;
  EXPECT_NE(message_of(o).find("numerics.circumferential_nodes = 2"), std::string::npos);
  o = {};
  o.surface.piston_roughness_m = 0.3e-6;
  o.surface.bore_roughness_m = 0.4e-6;
  EXPECT_NE(message_of(o).find("surface.roughness_m"), std::string::npos);
  o = {};
  o.pressure.source = PressureSource::table;
  EXPECT_NE(message_of(o).find("pressure.table has 0 angles"), std::string::npos);
  o = {};
  o.groove.enabled = false;
  o.groove.width_m = 100.0;  // ignored without a groove
  EXPECT_EQ(message_of(o), "");
}

}  // namespace
}  // namespace pistonopt

namespace pistonopt {
namespace {

TEST(GridPresetTest, ThesisPresetFromSetReplacesTheFileGrid) {
  const std::string base = PISTONOPT_SOURCE_DIR "/configs/base.toml";
  const PistonModelOptions o = load_config(base, {"numerics.grid=thesis"});
  EXPECT_EQ(o.numerics.axial_nodes, 17);
  EXPECT_EQ(o.numerics.circumferential_nodes, 11);
  // Node counts given by --set alongside the preset contradict it.
  try {
    (void)load_config(base, {"numerics.grid=thesis", "numerics.axial_nodes=9"});
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "numerics.grid");
    EXPECT_NE(std::string(e.what()).find("numerics.axial_nodes"), std::string::npos) << e.what();
  }
  // A preset in the file, node counts by --set: the --set wins.
  const std::string text = "[numerics]\ngrid = \"thesis\"\n";
  EXPECT_THROW((void)load_config_string(text + "axial_nodes = 9\n"), ConfigError);
  const PistonModelOptions custom = load_config(base, {"numerics.grid=custom"});
  EXPECT_EQ(custom.numerics.axial_nodes, load_config(base).numerics.axial_nodes);
}

}  // namespace
}  // namespace pistonopt
