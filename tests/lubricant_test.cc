#include "model/lubricant.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/config.h"
#include "tests/cli_fixture.h"

namespace pistonopt {
namespace {

double walther_z(double nu_m2_s) { return std::log10(std::log10(nu_m2_s * 1e6 + 0.7)); }
double log_kelvin(double t_C) { return std::log10(t_C + 273.15); }

// The line passes through both data-sheet points.
TEST(Walther, ReproducesTheDataSheetPoints) {
  EXPECT_NEAR(walther_viscosity_m2_s(10e-6, 2.7e-6, 40.0), 10e-6, 1e-15);
  EXPECT_NEAR(walther_viscosity_m2_s(10e-6, 2.7e-6, 100.0), 2.7e-6, 1e-15);
  EXPECT_NEAR(walther_viscosity_m2_s(68e-6, 8.6e-6, 40.0), 68e-6, 1e-14);
}

// ASTM D341's defining property, checked by bisection rather than by the
// closed form: log log(nu + 0.7) is linear in log T through the two points.
TEST(Walther, EveryTemperatureLiesOnTheLineThroughThePoints) {
  const double nu40 = 32e-6, nu100 = 5.4e-6;
  const double slope = (walther_z(nu100) - walther_z(nu40)) / (log_kelvin(100) - log_kelvin(40));
  for (const double t : {0.0, 25.0, 60.0, 80.0, 120.0}) {
    const double target = walther_z(nu40) + slope * (log_kelvin(t) - log_kelvin(40));
    double lo = 2e-6, hi = 1e-2;  // walther_z rises with nu
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      (walther_z(mid) < target ? lo : hi) = mid;
    }
    EXPECT_NEAR(walther_viscosity_m2_s(nu40, nu100, t), lo, 1e-12 * lo) << t;
  }
  EXPECT_GT(walther_viscosity_m2_s(nu40, nu100, 60.0), walther_viscosity_m2_s(nu40, nu100, 80.0));
}

TEST(Walther, OutsideTheFormsRangeIsRefused) {
  EXPECT_THROW((void)walther_viscosity_m2_s(10e-6, 1.9e-6, 60.0), std::invalid_argument);
  EXPECT_THROW((void)walther_viscosity_m2_s(3e-6, 3e-6, 60.0), std::invalid_argument);
}

TEST(OilDensity, ExpandsLinearlyFrom15C) {
  EXPECT_EQ(oil_density_kg_m3(960.0, 15.0), 960.0);
  EXPECT_NEAR(oil_density_kg_m3(960.0, 115.0), 960.0 * (1.0 - 0.065), 1e-12);
}

const std::string kConfigs = PISTONOPT_SOURCE_DIR "/configs";
const std::string kBase = kConfigs + "/base.toml";
const std::vector<std::string> kVg10 = {"lubricant.temperature_C = 40", "lubricant.grade = 10",
                                        "lubricant.viscosity_100C_mm2_s = 2.7",
                                        "lubricant.density_15C_kg_m3 = 960"};

// configs/base.toml with its [lubricant] table last, so that a line appended goes into it.
std::string base_text() {
  std::string text = pistonopt_test::read(kBase);
  const std::size_t at = text.find("[lubricant]");
  const std::size_t next = text.find("\n[", at + 1);
  const std::string lubricant = text.substr(at, next - at + 1);
  text.erase(at, next - at + 1);
  return text + "\n" + lubricant;
}

// At 40 degC the viscosity is the grade's: 10 mm^2/s x 960 (1 - 6.5e-4 x 25) kg/m^3;
// the temperature, given after the file, replaces the file's viscosity.
TEST(LubricantConfig, TheTemperatureAndTheDataSheetGiveTheViscosity) {
  const PistonModelOptions o = load_config(kBase, kVg10);
  EXPECT_NEAR(o.lubricant.viscosity_Pa_s, 10e-6 * 960.0 * (1.0 - 6.5e-4 * 25.0), 1e-16);
  std::vector<std::string> hot = kVg10;
  hot.push_back("lubricant.temperature_C = 100");
  EXPECT_NEAR(load_config(kBase, hot).lubricant.viscosity_Pa_s,
              2.7e-6 * 960.0 * (1.0 - 6.5e-4 * 85.0), 1e-16);
  // A viscosity given by an override replaces a temperature of the file.
  EXPECT_EQ(load_config_string(base_text() + "temperature_C = 80\n", kConfigs,
                               {"lubricant.viscosity_Pa_s = 0.003"})
                .lubricant.viscosity_Pa_s,
            0.003);
}

std::string error_of(const std::vector<std::string>& overrides, bool in_file = false) {
  try {
    if (in_file) {
      (void)load_config_string(base_text() + "temperature_C = 40\n", kConfigs, overrides,
                               "oil.toml");
    } else {
      (void)load_config(kBase, overrides);
    }
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(LubricantConfig, MistakesNameTheKey) {
  EXPECT_NE(error_of({}, true).find("both given in the same layer"), std::string::npos);
  std::vector<std::string> both = kVg10;
  both.push_back("lubricant.viscosity_Pa_s = 0.003");  // overrides are one layer
  EXPECT_NE(error_of(both).find("both given in the same layer"), std::string::npos);
  EXPECT_NE(
      error_of({"lubricant.grade = 10"}).find("lubricant.grade = 10 needs lubricant.temperature_C"),
      std::string::npos);
  auto with = [](std::string extra) {
    std::vector<std::string> o = kVg10;
    o.push_back(std::move(extra));
    return o;
  };
  EXPECT_NE(error_of(with("lubricant.grade = 12"))
                .find("is out of range: must be an ISO 3448 grade: 2, 3, 5, 7, 10"),
            std::string::npos);
  EXPECT_NE(error_of(with("lubricant.viscosity_40C_mm2_s = 12")).find("+-10 %"), std::string::npos);
  EXPECT_NE(error_of(with("lubricant.viscosity_100C_mm2_s = 11")).find("below the viscosity at 40"),
            std::string::npos);
  EXPECT_NE(error_of(with("lubricant.temperature_C = 180")).find("lubricant.temperature_C = 180"),
            std::string::npos);
  std::vector<std::string> no_density(kVg10.begin(), kVg10.end() - 1);
  EXPECT_NE(error_of(no_density).find("missing required key lubricant.density_15C_kg_m3"),
            std::string::npos);
}

}  // namespace
}  // namespace pistonopt
