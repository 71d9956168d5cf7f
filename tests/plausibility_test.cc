// Warnings of optim/plausibility.h: the base case has none; a viscosity in
// mPa s under the Pa_s key, a clearance in mm under the um key and a film in
// boundary lubrication for most of the cycle, and a friction power above a fifth
// of the indicated power, each give one naming the key or the figure; the input
// warnings come from the registry's typical bands.
#include "optim/plausibility.h"

#include <gtest/gtest.h>

#include <string>

#include "app/config.h"
#include "optim/key_registry.h"

namespace pistonopt {
namespace {

PistonModelOptions base(std::vector<std::string> overrides = {}) {
  return load_config(std::string(PISTONOPT_SOURCE_DIR "/configs/base.toml"), overrides);
}

TEST(Plausibility, TheBaseCaseHasNoWarnings) {
  EXPECT_TRUE(input_warnings(base()).empty());
  for (const KeySpec& spec : key_registry()) {
    if (!spec.typical) continue;
    EXPECT_LT(spec.typical->first, spec.typical->second) << spec.name;
    EXPECT_TRUE(spec.range.contains(spec.typical->first) || !spec.range.alone) << spec.name;
  }
}

TEST(Plausibility, UnitSlipsAreNamed) {
  const auto viscosity = input_warnings(base({"lubricant.viscosity_Pa_s=5"}));
  ASSERT_EQ(viscosity.size(), 1u);
  EXPECT_NE(viscosity[0].find("lubricant.viscosity_Pa_s = 5 lies far outside"), std::string::npos)
      << viscosity[0];
  EXPECT_NE(viscosity[0].find("is the value in Pa_s?"), std::string::npos) << viscosity[0];
  const auto clearance = input_warnings(base({"piston.clearance_um=0.004"}));
  ASSERT_EQ(clearance.size(), 1u);
  EXPECT_NE(clearance[0].find("piston.clearance_um = 0.004"), std::string::npos) << clearance[0];
}

TEST(Plausibility, BoundaryLubricationOverMostOfTheCycleIsNamed) {
  SimulationSummary summary;
  summary.status = SimulationStatus::converged;
  summary.contact_fraction = 0.8;
  summary.min_film_m = 0.004e-6;
  const auto warnings = result_warnings(summary);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("below 3 sigma of the roughness for 80 % of the cycle"),
            std::string::npos)
      << warnings[0];
  summary.contact_fraction = 0.2;
  EXPECT_TRUE(result_warnings(summary).empty());
  summary.contact_fraction = 0.8;
  summary.status = SimulationStatus::numerical_failure;  // no completed cycle: no figures
  EXPECT_TRUE(result_warnings(summary).empty());
}

TEST(Plausibility, FrictionAboveAFifthOfTheIndicatedPowerIsNamed) {
  SimulationSummary summary;
  summary.status = SimulationStatus::converged;
  summary.indicated_power_W = 69.3;
  summary.power_total_W = 2.68;  // the base case: 3.9 %
  EXPECT_TRUE(result_warnings(summary).empty());
  summary.power_total_W = 0.19 * 69.3;
  EXPECT_TRUE(result_warnings(summary).empty());
  summary.power_total_W = 6652.0;  // a viscosity of 5 Pa s
  const auto warnings = result_warnings(summary);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("the friction power (6652 W) is 9598.8 % of the indicated power"),
            std::string::npos)
      << warnings[0];
  summary.status = SimulationStatus::numerical_failure;
  EXPECT_TRUE(result_warnings(summary).empty());
}

// The simulation states the indicated power of its pressure cycle: the base
// case's ideal cycle and its measured table.
TEST(Plausibility, TheBaseCaseLosesAFewPercentOfItsIndicatedPower) {
  for (const char* source : {"base.toml", "base_table.toml"}) {
    const PistonModelOptions o = load_config(std::string(PISTONOPT_SOURCE_DIR "/configs/") + source,
                                             {"numerics.grid=thesis"});
    const SimulationResult r = simulate(o);
    ASSERT_TRUE(r.summary.converged()) << source;
    const double share = r.summary.power_total_W / r.summary.indicated_power_W;
    EXPECT_GT(share, 0.01) << source;
    EXPECT_LT(share, 0.1) << source;
    EXPECT_TRUE(result_warnings(r.summary).empty()) << source;
  }
}

}  // namespace
}  // namespace pistonopt
