// Verification of whole converged cycles (docs/model.md sections 5-6):
// periodicity and uniqueness of the orbit, inertia vs quasi-static, step-size
// convergence, the single/double-patch code paths, continuity in the design
// variables, the Couette size of the loss, and the hard designs (no groove,
// groove 2 mm towards the head) against long plain cycle repetition.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "app/config.h"
#include "model/piston_simulation.h"
#include "model/secondary_dynamics.h"

namespace pistonopt {
namespace {

PistonModelOptions options(std::vector<std::string> overrides = {}, bool thesis = true) {
  if (thesis) {
    overrides.insert(overrides.begin(), "numerics.circumferential_nodes=11");
    overrides.insert(overrides.begin(), "numerics.axial_nodes=17");
  }
  return load_config(std::string(PISTONOPT_SOURCE_DIR "/configs/base.toml"), overrides);
}

SimulationResult run(const PistonModelOptions& o, const SimulationRequest& r = {}) {
  SimulationResult res = simulate(o, r);
  EXPECT_TRUE(res.summary.converged()) << res.summary.brief();
  return res;
}

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

// The converged state is periodic: one cycle from it, integrated again by a
// fresh SecondaryDynamics that evaluates every Newton update (no shooting, no
// state carried over from the run), ends where it started to the periodic
// tolerance, passes through the reported cycle's poses and gives its figures.
TEST(PistonSimulation, BaseCaseIsPeriodicAndSatisfiesTheEquationsOfMotion) {
  const PistonModelOptions o = options();
  const SimulationResult r = run(o);
  const double tol = o.numerics.periodic_tolerance;
  EXPECT_LE(r.summary.periodic_residual, tol);
  ASSERT_EQ(static_cast<int>(r.steps.size()), r.summary.steps_per_cycle);
  for (const StepRecord& s : r.steps) EXPECT_LE(s.eom_residual, 1e-7) << s.crank_deg;
  EXPECT_GT(r.summary.min_film_m, 0.0);
  ASSERT_EQ(r.periodic_state.size(), 8u);
  DynamicsState start;
  for (int k = 0; k < 8; ++k) start[k] = r.periodic_state[static_cast<size_t>(k)];
  const double c = o.piston.clearance_m, L = o.piston.length_m, w = o.crank.speed_rad_s;
  // The reported cycle ends at the pose it starts from (x_cm, phi at crank 0).
  EXPECT_NEAR(r.steps.back().x_cm_m, start[2], tol * c);
  EXPECT_NEAR(r.steps.back().tilt_rad, start[3], tol * c / L);

  PistonModelOptions every_update = o;
  every_update.numerics.accept_small_newton_update = false;
  SecondaryDynamics dyn(every_update,
                        MeshOptions{o.numerics.axial_nodes, o.numerics.circumferential_nodes,
                                    o.numerics.skirt_land_intervals});
  ASSERT_EQ(dyn.steps_per_cycle(), r.summary.steps_per_cycle);
  const CycleResult cycle = dyn.integrate_cycle(start, false, true, false);
  ASSERT_TRUE(cycle.ok) << cycle.message;
  ASSERT_EQ(cycle.steps.size(), r.steps.size());
  // End against start: the poses in clearances to the periodic tolerance, and
  // the residual the run reports is this cycle's; the rates in clearances per
  // step, a BDF2 rate being a difference of poses over a step with
  // coefficients summing to 4 in magnitude.
  const DynamicsState scale =
      (DynamicsState() << c, c / L, c, c / L, c * w, c * w / L, c * w, c * w / L).finished();
  const DynamicsState mismatch = ((cycle.end - start).array() / scale.array()).matrix();
  const double poses = mismatch.head<4>().cwiseAbs().maxCoeff();
  const double rates = mismatch.tail<4>().cwiseAbs().maxCoeff() * o.numerics.step_rad;
  std::printf(
      "re-integrated cycle: end - start %.2e (poses), %.2e (rates, per step); reported "
      "residual %.2e\n",
      poses, rates, r.summary.periodic_residual);
  EXPECT_LE(poses, tol);
  EXPECT_NEAR(std::max(std::abs(mismatch[2]), std::abs(mismatch[3])), r.summary.periodic_residual,
              1e-3 * tol);
  EXPECT_LE(rates, 4.0 * tol);
  // The re-integrated cycle against the reported one, step by step and in its figures.
  double worst = 0.0;
  for (size_t k = 0; k < r.steps.size(); ++k) {
    const StepRecord &a = cycle.steps[k], &b = r.steps[k];
    ASSERT_EQ(a.crank_deg, b.crank_deg);
    worst = std::max(
        {worst, std::abs(a.x_cm_m - b.x_cm_m) / c, std::abs(a.tilt_rad - b.tilt_rad) * L / c});
  }
  const CycleTotals& t = cycle.totals;
  const SimulationSummary& s = r.summary;
  std::printf("re-integrated cycle: poses within %.2e c, P_total within %.2e (relative)\n", worst,
              rel(t.power_hyd_W + t.power_bdy_W, s.power_total_W));
  EXPECT_LT(worst, 1e-3 * tol);
  EXPECT_LT(rel(t.power_hyd_W, s.power_hydrodynamic_W), 1e-8);
  EXPECT_NEAR(t.power_bdy_W, s.power_boundary_W, 1e-8 * s.power_total_W);
  EXPECT_LT(rel(t.power_hyd_W + t.power_bdy_W, s.power_total_W), 1e-8);
  EXPECT_LT(rel(t.min_film_m, s.min_film_m), 1e-8);
  EXPECT_EQ(t.min_film_crank_deg, s.min_film_crank_deg);
  EXPECT_EQ(t.contact_fraction, s.contact_fraction);
  // The run takes the loads of an update it accepts unevaluated from a pose up
  // to 1e-5 c away; the wear (asperity contact, steep in the film) and the net
  // head-land flow (a difference of larger flows) feel that most.
  const double wear = o.surface.wear_coefficient / o.surface.hardness_Pa * t.contact_work_rate_W;
  EXPECT_LT(rel(wear, s.wear_rate_m3_per_s), 1e-6);
  EXPECT_LT(rel(t.head_land_flow_m3_s, s.head_land_flow_m3_per_s), 1e-5);
}

TEST(PistonSimulation, TwoInitialStatesReachTheSameOrbit) {
  const PistonModelOptions o = options();
  SimulationRequest a, b;
  b.initial_x_cm_m = -1.0e-6;
  b.initial_tilt_rad = 1.0e-4;
  const SimulationResult ra = run(o, a), rb = run(o, b);
  // Both periodic to 1e-5 (scaled): the orbits agree to a few 1e-5 c.
  const double c = o.piston.clearance_m, L = o.piston.length_m;
  double worst = 0.0;
  for (size_t k = 0; k < ra.steps.size(); ++k) {
    worst = std::max({worst, std::abs(ra.steps[k].x_cm_m - rb.steps[k].x_cm_m) / c,
                      std::abs(ra.steps[k].tilt_rad - rb.steps[k].tilt_rad) * L / c});
  }
  EXPECT_LT(worst, 1e-3);
  EXPECT_LT(rel(ra.summary.power_total_W, rb.summary.power_total_W), 1e-4);
}

TEST(PistonSimulation, InertiaOnAndOffAgreeForTheBaseCase) {
  const SimulationResult on = run(options({"model.inertia=true"}));
  const SimulationResult off = run(options({"model.inertia=false"}));
  EXPECT_LT(rel(off.summary.power_hydrodynamic_W, on.summary.power_hydrodynamic_W), 0.01);
  EXPECT_LT(rel(off.summary.power_total_W, on.summary.power_total_W), 0.01);
  EXPECT_LT(std::abs(off.summary.min_film_m - on.summary.min_film_m), 0.02e-6);
}

TEST(PistonSimulation, HalvingTheStepChangesLossesBelowHalfAPercent) {
  const SimulationResult coarse = run(options({"numerics.step_deg=0.5"}));
  const SimulationResult fine = run(options({"numerics.step_deg=0.25"}));
  EXPECT_LT(rel(coarse.summary.power_total_W, fine.summary.power_total_W), 0.005);
  EXPECT_LT(rel(coarse.summary.min_film_m, fine.summary.min_film_m), 0.005);
}

TEST(PistonSimulation, SinglePatchEqualsDoublePatchWithFullCoverage) {
  const SimulationResult single = run(options({"model.patches=\"single\""}));
  const SimulationResult full =
      run(options({"model.patches=\"double\"", "model.patch_half_angle_deg=90"}));
  EXPECT_NEAR(single.summary.power_total_W, full.summary.power_total_W,
              1e-12 * single.summary.power_total_W);
  EXPECT_DOUBLE_EQ(single.summary.min_film_m, full.summary.min_film_m);
  // And the full circumference differs from the 50-degree patches (the edge
  // conditions and the extra area matter).
  const SimulationResult base = run(options());
  EXPECT_GT(rel(single.summary.power_hydrodynamic_W, base.summary.power_hydrodynamic_W), 0.2);
}

// Moving a design variable by 0.01 mm (far less than a cell, ~1 mm here) must
// not make the objective jump: the grid follows the groove edges.
class ContinuityTest : public ::testing::TestWithParam<const char*> {};

TEST_P(ContinuityTest, SmallDesignMoveGivesSmallChange) {
  const std::string key = GetParam();
  const PistonModelOptions base = options();
  double value_mm = 0.0;
  if (key == "groove.edge_from_skirt_mm") value_mm = base.groove.edge_from_skirt_m * 1e3;
  if (key == "groove.width_mm") value_mm = base.groove.width_m * 1e3;
  if (key == "piston.wristpin_from_skirt_mm") value_mm = base.piston.wristpin_from_skirt_m * 1e3;
  const SimulationResult r0 = run(base);
  for (double d : {-0.01, 0.01}) {
    const SimulationResult r1 = run(options({key + "=" + std::to_string(value_mm + d)}));
    const double change = rel(r1.summary.power_total_W, r0.summary.power_total_W);
    EXPECT_LT(change, 0.002) << key << " moved by " << d << " mm";
    // And it is a smooth response, not exactly constant (the move is seen).
    EXPECT_GT(change, 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(DesignVariables, ContinuityTest,
                         ::testing::Values("groove.edge_from_skirt_mm", "groove.width_mm",
                                           "piston.wristpin_from_skirt_mm"));

// A centred piston would dissipate mu <U^2> A_land / c (Couette flow over the
// lubricated land of both patches). The simulated piston runs eccentric and
// tilted, which raises the mean of 1/h: the loss is of that size, somewhat above.
TEST(PistonSimulation, HydrodynamicLossIsOfTheCouetteSize) {
  const PistonModelOptions o = options();
  const SimulationResult r = run(o);
  SliderCrank crank(o.crank);
  double u2 = 0.0;
  const int n = 3600;
  for (int k = 0; k < n; ++k) {
    const double U = crank.evaluate(2.0 * std::numbers::pi * k / n).velocity_m_s;
    u2 += U * U / n;
  }
  const double R = 0.5 * o.piston.diameter_m;
  const double arc = 2.0 * 2.0 * o.model.patch_half_angle_rad * R;
  const double land = (o.piston.length_m - o.groove.width_m) * arc;
  const double couette = o.lubricant.viscosity_Pa_s * u2 * land / o.piston.clearance_m;
  EXPECT_NEAR(couette, 2.66, 0.02);  // the published figure for the base case
  EXPECT_GT(r.summary.power_hydrodynamic_W, couette);
  EXPECT_LT(r.summary.power_hydrodynamic_W, 1.15 * couette);
}

// A warm start from the periodic orbit of a neighbouring design (what an
// optimiser does) reaches the same orbit as a cold start, in fewer cycles.
TEST(PistonSimulation, WarmStartFromANeighbourReachesTheColdOrbit) {
  const SimulationResult base = run(options());
  ASSERT_EQ(base.periodic_state.size(), 8u);
  const PistonModelOptions moved =
      options({"groove.edge_from_skirt_mm=7.14", "piston.wristpin_from_skirt_mm=6.765"});
  const SimulationResult cold = run(moved);
  SimulationRequest warm_request;
  warm_request.warm_start_state = base.periodic_state;
  const SimulationResult warm = run(moved, warm_request);
  std::printf("cold: %d cycles, warm: %d cycles, P_total difference %.2e\n", cold.summary.cycles,
              warm.summary.cycles, rel(warm.summary.power_total_W, cold.summary.power_total_W));
  EXPECT_LT(warm.summary.cycles, cold.summary.cycles);
  EXPECT_LE(warm.summary.periodic_residual, 1e-5);
  EXPECT_LT(rel(warm.summary.power_total_W, cold.summary.power_total_W), 1e-5);
  EXPECT_NEAR(warm.summary.min_film_m, cold.summary.min_film_m, 1e-4 * cold.summary.min_film_m);
  // A garbage warm start falls back to the cold start.
  SimulationRequest bad;
  bad.warm_start_state = std::vector<double>(8, std::nan(""));
  const SimulationResult fallback = run(moved, bad);
  EXPECT_EQ(fallback.summary.power_total_W, cold.summary.power_total_W);
}

// The two-level start (NumericsOptions::coarse_start_factor, default 4): the
// coarse level is only a start. Cold, it reaches the single-level orbit; warm
// from a neighbour's fine and coarse orbits and defect it reaches the cold orbit
// with fewer fine-step cycles than the one-level warm start; a factor that does
// not divide the cycle, or a coarse step above 2 deg, runs one level; a warm
// start whose coarse state is garbage falls back to the one-level warm start.
TEST(PistonSimulation, TwoLevelStartReachesTheSingleLevelOrbit) {
  PistonModelOptions single = options();
  single.numerics.coarse_start_factor = 1;
  const SimulationResult one = run(single);
  const SimulationResult two = run(options());
  EXPECT_EQ(one.summary.coarse_cycles, 0);
  EXPECT_GT(two.summary.coarse_cycles, 0);
  // Cold: the first level at 4 deg (one halving above the factor's 2 deg),
  // then one cycle each at 2 deg and 1 deg leave the fine start within the
  // tolerance (README: 1.7e-6), so one fine cycle; fewer crank steps than one
  // level.
  EXPECT_EQ(two.summary.coarse_steps_per_cycle, 90);
  EXPECT_EQ(one.summary.steps_integrated, 720L * one.summary.cycles);
  EXPECT_EQ(two.summary.cycles - two.summary.coarse_cycles, 1);
  EXPECT_LT(two.summary.steps_integrated, one.summary.steps_integrated);
  std::printf("cold: one level %d cycles; two levels %d coarse + 1 fine, residual %.2e\n",
              one.summary.cycles, two.summary.coarse_cycles, two.summary.periodic_residual);
  EXPECT_LE(two.summary.periodic_residual, 1e-5);
  EXPECT_LT(rel(two.summary.power_total_W, one.summary.power_total_W), 1e-5);
  EXPECT_NEAR(two.summary.min_film_m, one.summary.min_film_m, 1e-4 * one.summary.min_film_m);
  ASSERT_EQ(two.coarse_periodic_state.size(), 8u);
  ASSERT_EQ(two.coarse_defect.size(), 8u);
  EXPECT_TRUE(one.coarse_periodic_state.empty());
  // The defect is the step's discretisation difference of the orbit: small
  // against the clearance, not zero.
  const double c = single.piston.clearance_m;
  EXPECT_GT(
      std::abs(two.coarse_defect[2]) + std::abs(two.coarse_defect[3]) * single.piston.length_m,
      1e-6 * c);
  EXPECT_LT(std::abs(two.coarse_defect[2]), 0.05 * c);

  const PistonModelOptions moved =
      options({"groove.edge_from_skirt_mm=7.14", "groove.width_mm=2.89",
               "piston.wristpin_from_skirt_mm=6.765"});
  const SimulationResult cold = run(moved);
  SimulationRequest one_level;
  one_level.warm_start_state = two.periodic_state;
  const SimulationResult warm_one = run(moved, one_level);
  EXPECT_EQ(warm_one.summary.coarse_cycles, 0);  // no coarse state: one level
  SimulationRequest two_level = one_level;
  two_level.warm_start_coarse_state = two.coarse_periodic_state;
  two_level.warm_start_defect = two.coarse_defect;
  const SimulationResult warm_two = run(moved, two_level);
  EXPECT_GT(warm_two.summary.coarse_cycles, 0);
  // Warm: the coarse level at the factor's 2 deg only, started from the cold
  // run's 2 deg orbit.
  EXPECT_EQ(warm_two.summary.coarse_steps_per_cycle, 180);
  const int fine_two = warm_two.summary.cycles - warm_two.summary.coarse_cycles;
  std::printf("warm start: one level %d cycles; two levels %d coarse + %d fine, residual %.2e\n",
              warm_one.summary.cycles, warm_two.summary.coarse_cycles, fine_two,
              warm_two.summary.periodic_residual);
  // The neighbour's defect leaves the fine start within the tolerance (README:
  // ~2e-6): one fine cycle.
  EXPECT_EQ(fine_two, 1);
  EXPECT_LT(fine_two, warm_one.summary.cycles);
  EXPECT_LE(warm_two.summary.periodic_residual, 1e-5);
  EXPECT_LT(rel(warm_two.summary.power_total_W, cold.summary.power_total_W), 1e-5);
  EXPECT_NEAR(warm_two.summary.min_film_m, cold.summary.min_film_m, 1e-4 * cold.summary.min_film_m);
  // Garbage coarse state: the one-level warm start, to the same numbers.
  SimulationRequest garbage = one_level;
  garbage.warm_start_coarse_state = std::vector<double>(8, std::nan(""));
  garbage.warm_start_defect = two.coarse_defect;
  const SimulationResult fallback = run(moved, garbage);
  EXPECT_EQ(fallback.summary.coarse_cycles, 0);
  EXPECT_EQ(fallback.summary.power_total_W, warm_one.summary.power_total_W);
  // Factors the cycle cannot use run one level, to the single-level numbers.
  for (const int factor : {7, 8}) {
    PistonModelOptions o = options();
    o.numerics.coarse_start_factor = factor;  // 720 % 7 != 0; 8 x 0.5 deg > 2 deg
    const SimulationResult r = run(o);
    EXPECT_EQ(r.summary.coarse_cycles, 0) << factor;
    EXPECT_EQ(r.summary.power_total_W, one.summary.power_total_W) << factor;
  }
}

// The average flow model tends to the standard Reynolds equation as the
// roughness vanishes (every factor -> its smooth-surface value).
TEST(PistonSimulation, AverageModelTendsToStandardAsRoughnessVanishes) {
  std::vector<double> differences;
  for (double sigma_um : {0.36, 0.1, 0.01}) {
    const std::string s = std::to_string(sigma_um),
                      half = std::to_string(sigma_um / std::sqrt(2.0));
    const std::vector<std::string> rough = {"surface.roughness_um=" + s,
                                            "surface.piston_roughness_um=" + half,
                                            "surface.bore_roughness_um=" + half};
    std::vector<std::string> standard = rough, average = rough;
    average.push_back("model.reynolds=\"average\"");
    const SimulationResult rs = run(options(standard)), ra = run(options(average));
    differences.push_back(rel(ra.summary.power_total_W, rs.summary.power_total_W));
    std::printf("sigma %.2f um: P_total standard %.6f W, average %.6f W, difference %.2e\n",
                sigma_um, rs.summary.power_total_W, ra.summary.power_total_W, differences.back());
  }
  EXPECT_GT(differences[0], 0.005) << "at sigma = 0.36 um the models must differ";
  EXPECT_LT(differences[1], differences[0]);
  EXPECT_LT(differences[2], differences[1]);
  EXPECT_LT(differences[2], 0.005);
}

// The hard designs: the shooting must reach the orbit that long plain cycle
// repetition (the physical cycle-to-cycle dynamics) settles on, not a spurious
// contact orbit, and never produce NaN.
struct HardDesign {
  const char* name;
  std::vector<std::string> overrides;
  int plain_cycles;
};

class HardDesignTest : public ::testing::TestWithParam<HardDesign> {};

TEST_P(HardDesignTest, ShootingReachesThePlainRepetitionOrbit) {
  const HardDesign d = GetParam();
  PistonModelOptions o = options(d.overrides);
  const SimulationResult r = simulate(o);
  ASSERT_TRUE(r.summary.converged()) << d.name << ": " << r.summary.brief();
  EXPECT_TRUE(std::isfinite(r.summary.power_total_W));
  EXPECT_GT(r.summary.min_film_m, 0.0) << "no orbit in deep interpenetration";
  // Reference: plain repetition from rest until the pose changes by < 2e-6 c per
  // cycle. The no-groove slow mode contracts by only ~1.3 % per cycle; when the
  // cycle budget ends first, the limit is estimated by Aitken's delta-squared
  // extrapolation of the geometric approach (samples m cycles apart).
  SecondaryDynamics dyn(o, MeshOptions{o.numerics.axial_nodes, o.numerics.circumferential_nodes,
                                       o.numerics.skirt_land_intervals});
  DynamicsState y = dyn.integrate_cycle(DynamicsState::Zero(), true, false, false).end;
  std::vector<double> power, film;
  int k = 0;
  bool settled = false;
  for (; k < d.plain_cycles && !settled; ++k) {
    const CycleResult c = dyn.integrate_cycle(y, false, false, false);
    ASSERT_TRUE(c.ok) << c.message;
    const double change =
        std::max(std::abs(c.end[2] - y[2]) / o.piston.clearance_m,
                 std::abs(c.end[3] - y[3]) * o.piston.length_m / o.piston.clearance_m);
    y = c.end;
    power.push_back(c.totals.power_hyd_W + c.totals.power_bdy_W);
    film.push_back(c.totals.min_film_m);
    settled = change < 2e-6;
  }
  auto limit = [&](const std::vector<double>& v) {
    if (settled) return v.back();
    const size_t m = v.size() / 6, n = v.size() - 1;
    const double a0 = v[n - 2 * m], a1 = v[n - m], a2 = v[n];
    const double d2 = (a2 - a1) - (a1 - a0);
    return std::abs(d2) > 0.0 ? a2 - (a2 - a1) * (a2 - a1) / d2 : a2;
  };
  EXPECT_LT(rel(r.summary.power_total_W, limit(power)), 1e-3) << "settled: " << settled;
  EXPECT_NEAR(r.summary.min_film_m, limit(film), 0.01e-6) << "settled: " << settled;
  // Work in fine cycles (the two-level start's cycles have fewer steps): at
  // most half of plain repetition's (the mixed-lubrication orbit of the groove
  // towards the skirt takes 27.5 against 71).
  const double fine_cycles =
      static_cast<double>(r.summary.steps_integrated) / r.summary.steps_per_cycle;
  EXPECT_LT(fine_cycles, k / 2.0) << "shooting should beat plain repetition (" << k << " cycles)";
}

INSTANTIATE_TEST_SUITE_P(
    Designs, HardDesignTest,
    ::testing::Values(HardDesign{"no_groove", {"groove.enabled=false"}, 500},
                      HardDesign{"groove_2mm_to_head", {"groove.edge_from_skirt_mm=9.04"}, 400},
                      HardDesign{"groove_4mm_to_skirt", {"groove.edge_from_skirt_mm=3.04"}, 400}),
    [](const ::testing::TestParamInfo<HardDesign>& p) { return std::string(p.param.name); });

}  // namespace
}  // namespace pistonopt
