// Thermal growth of piston and bore (ThermalOptions, docs/model.md "Thermal
// clearance"): the running clearance and the hot head's taper by hand, a
// thermal run against the cold run at that clearance, the loader's checks, and
// a piston hotter than its bore runs on a thinner film with more friction.
#include <gtest/gtest.h>

#include <cmath>

#include "app/config.h"
#include "model/piston_film.h"
#include "model/piston_simulation.h"
#include "optim/model_config.h"

namespace pistonopt {
namespace {

// The hot piston: 65 degC in a 60 degC bore, clearance given at 20 degC,
// both 11e-6 /K.
PistonModelOptions hot_piston() {
  PistonModelOptions o;
  o.thermal.enabled = true;
  o.thermal.piston_temperature_C = 65.0;
  o.thermal.bore_temperature_C = 60.0;
  o.thermal.reference_temperature_C = 20.0;
  o.thermal.piston_expansion_per_K = 11e-6;
  o.thermal.bore_expansion_per_K = 11e-6;
  return o;
}

TEST(ThermalClearance, TheRunningClearanceIsTheRadialGrowthByHand) {
  PistonModelOptions o = hot_piston();
  // c + R (alpha (60 - 20) - alpha (65 - 20)) = 3 um - 12.7 mm x 11e-6 x 5 = 2.3015 um.
  EXPECT_NEAR(running_clearance_m(o), 3e-6 - 12.7e-3 * 11e-6 * 5.0, 1e-18);
  EXPECT_NEAR(running_clearance_m(o), 2.3015e-6, 1e-12);
  o.thermal.enabled = false;  // off: the clearance as given, bit for bit
  EXPECT_EQ(running_clearance_m(o), o.piston.clearance_m);
  EXPECT_EQ(centred_film_m(o, 7e-3, 1.0), o.piston.clearance_m);
}

TEST(ThermalClearance, AHotterHeadTapersTheHotPiston) {
  PistonModelOptions o = hot_piston();
  o.thermal.head_excess_K = 10.0;
  const double c_run = running_clearance_m(o), L = o.piston.length_m;
  // The head end grows R alpha 10 K = 1.397 um more than the skirt end, linearly.
  EXPECT_NEAR(centred_film_m(o, 0.0, 0.0), c_run, 1e-18);
  EXPECT_NEAR(centred_film_m(o, L, 0.0), c_run - 12.7e-3 * 11e-6 * 10.0, 1e-18);
  EXPECT_NEAR(centred_film_m(o, 0.5 * L, 2.0), c_run - 0.5 * 12.7e-3 * 11e-6 * 10.0, 1e-18);
  PistonFilm film(o, MeshOptions{17, 11, 0});
  film.evaluate(Pose{}, Pose{}, 1.0, 0.0, false);
  const PistonMesh& m = film.mesh();
  for (int k = 0; k < m.node_count(); ++k) {
    const auto ks = static_cast<size_t>(k);
    EXPECT_NEAR(film.films()[k], centred_film_m(o, m.node_xi()[ks], 0.0), 1e-18) << k;
  }
}

const std::string kBase = PISTONOPT_SOURCE_DIR "/configs/base.toml";
const std::vector<std::string> kCoarse = {
    "numerics.axial_nodes = 9", "numerics.circumferential_nodes = 5", "numerics.step_deg = 2"};

std::vector<std::string> with(std::vector<std::string> sets, const std::vector<std::string>& more) {
  sets.insert(sets.end(), more.begin(), more.end());
  return sets;
}

const std::vector<std::string> kHot = {
    "thermal.piston_temperature_C = 65", "thermal.bore_temperature_C = 60",
    "thermal.reference_temperature_C = 20", "thermal.piston_expansion_per_K = 11e-6",
    "thermal.bore_expansion_per_K = 11e-6"};

TEST(ThermalClearance, AThermalRunIsTheColdRunAtTheRunningClearance) {
  const SimulationResult hot = simulate(load_config(kBase, with(kCoarse, kHot)));
  const SimulationResult cold =
      simulate(load_config(kBase, with(kCoarse, {"piston.clearance_um = 2.3015"})));
  ASSERT_TRUE(hot.summary.converged() && cold.summary.converged());
  // The same film everywhere; only the scales of the solver tolerances (the
  // given clearance) differ.
  EXPECT_NEAR(hot.summary.power_total_W / cold.summary.power_total_W, 1.0, 1e-5);
  EXPECT_NEAR(hot.summary.min_film_m / cold.summary.min_film_m, 1.0, 1e-4);
}

TEST(ThermalClearance, AHotPistonRunsOnAThinnerFilmWithMoreFriction) {
  const SimulationResult hot = simulate(load_config(kBase, with(kCoarse, kHot)));
  const SimulationResult plain = simulate(load_config(kBase, kCoarse));
  ASSERT_TRUE(hot.summary.converged() && plain.summary.converged());
  EXPECT_LT(hot.summary.min_film_m, 0.9 * plain.summary.min_film_m);
  EXPECT_GT(hot.summary.power_total_W, 1.1 * plain.summary.power_total_W);
}

std::string load_error(const std::vector<std::string>& sets) {
  try {
    (void)load_config(kBase, with(kCoarse, sets));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ThermalClearance, AnyThermalKeyNeedsTheOthersAndAClosedClearanceIsRefused) {
  EXPECT_NE(load_error({"thermal.piston_temperature_C = 65"})
                .find("missing required key thermal.bore_temperature_C"),
            std::string::npos);
  EXPECT_NE(load_error({"thermal.head_excess_K = 5"})
                .find("missing required key thermal.piston_temperature_C"),
            std::string::npos);
  // 200 K hotter than its bore: the piston no longer fits.
  std::vector<std::string> closing = kHot;
  closing[0] = "thermal.piston_temperature_C = 265";
  const std::string closed = load_error(closing);
  EXPECT_NE(closed.find("thermal.piston_temperature_C = 265"), std::string::npos) << closed;
  EXPECT_NE(closed.find("the clearance closes"), std::string::npos) << closed;
  // The hot head closes it before the skirt does.
  std::vector<std::string> head = kHot;
  head.emplace_back("thermal.head_excess_K = 20");
  EXPECT_NE(load_error(head).find("16.57 mm from the skirt end"), std::string::npos)
      << load_error(head);
}

}  // namespace
}  // namespace pistonopt
