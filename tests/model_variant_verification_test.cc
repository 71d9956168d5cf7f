// Every numerics variant the model offers (NumericsOptions: linear solver,
// Newton update acceptance, integrator, Jacobian, route to the periodic state,
// two-level start) reaches the same converged cycle of the base case at the
// thesis grid as the reference numerics (Eigen SimplicialLDLT, every Newton
// update evaluated, BDF2, analytic Jacobians, shooting with the propagated
// monodromy, no two-level start).
//
// Tolerances:
//  - variants that solve the same discrete equations (solver, Newton acceptance,
//    Jacobians, monodromy, two-level start): the orbits differ only within the
//    periodic tolerance 1e-5, which the slow tilt mode (multiplier ~0.99)
//    amplifies to ~1e-3 of the pose at most; P_hyd, P_total and the head-land
//    flow move by less than 1e-4 relative, h_min by less than 2e-4;
//  - backward Euler is another (first-order) discretisation in time: within the
//    0.5 % the README's time-step study allows for the step (measured: P_total
//    +1.5e-4, h_min -0.38 %); its P_bdy, the contact tail at a 0.4 % thinner
//    film, is 12 % higher and held to 50 % only;
//  - P_bdy, the far tail of the Greenwood-Tripp integral (~1e-11 W, a
//    relative sensitivity to h_min of ~25), within 1 % for the first group.
// Plain cycle repetition (PeriodicMethod::plain) needs ~150 cycles here (5 s):
// it is benchmarked (bench/piston_simulation_benchmark.cc) and is the reference
// of the hard-design tests in piston_simulation_verification_test.cc, not run here.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "app/config.h"
#include "model/piston_simulation.h"

namespace pistonopt {
namespace {

PistonModelOptions thesis_base() {
  return load_config(std::string(PISTONOPT_SOURCE_DIR "/configs/base.toml"),
                     {"numerics.axial_nodes=17", "numerics.circumferential_nodes=11"});
}

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

const SimulationSummary& reference() {
  static const SimulationSummary s = [] {
    PistonModelOptions o = thesis_base();
    o.numerics.linear_solver = LinearSolverKind::simplicial_ldlt;
    o.numerics.accept_small_newton_update = false;
    o.numerics.coarse_start_factor = 1;
    return simulate(o).summary;
  }();
  return s;
}

struct Variant {
  const char* name;
  void (*apply)(NumericsOptions&);
  double tolerance;          // P_hyd, P_total, head-land flow (relative)
  double film_tolerance;     // h_min (relative)
  double contact_tolerance;  // P_bdy (relative)
};

class ModelVariantTest : public ::testing::TestWithParam<Variant> {};

TEST_P(ModelVariantTest, SameCycleFiguresAsTheReference) {
  const Variant v = GetParam();
  PistonModelOptions o = thesis_base();
  v.apply(o.numerics);
  const SimulationSummary s = simulate(o).summary;
  const SimulationSummary& r = reference();
  ASSERT_TRUE(r.converged()) << r.brief();
  ASSERT_TRUE(s.converged()) << v.name << ": " << s.brief();
  EXPECT_LE(s.periodic_residual, o.numerics.periodic_tolerance);
  EXPECT_LT(rel(s.power_hydrodynamic_W, r.power_hydrodynamic_W), v.tolerance) << v.name;
  EXPECT_LT(rel(s.power_total_W, r.power_total_W), v.tolerance) << v.name;
  EXPECT_LT(rel(s.head_land_flow_m3_per_s, r.head_land_flow_m3_per_s), v.tolerance) << v.name;
  EXPECT_LT(rel(s.min_film_m, r.min_film_m), v.film_tolerance) << v.name;
  EXPECT_LT(rel(s.power_boundary_W, r.power_boundary_W), v.contact_tolerance) << v.name;
  EXPECT_GT(s.film_evaluations, 0);
}

INSTANTIATE_TEST_SUITE_P(
    Numerics, ModelVariantTest,
    ::testing::Values(
        Variant{"default", [](NumericsOptions&) {}, 1e-4, 2e-4, 0.01},
        Variant{"banded_every_update",
                [](NumericsOptions& n) { n.accept_small_newton_update = false; }, 1e-4, 2e-4, 0.01},
        Variant{"simplicial_small_updates",
                [](NumericsOptions& n) { n.linear_solver = LinearSolverKind::simplicial_ldlt; },
                1e-4, 2e-4, 0.01},
        Variant{"fd_jacobian",
                [](NumericsOptions& n) { n.jacobian = JacobianKind::finite_difference; }, 1e-4,
                2e-4, 0.01},
        Variant{"fd_monodromy",
                [](NumericsOptions& n) {
                  n.periodic_method = PeriodicMethod::shooting_fd_monodromy;
                  n.max_cycles = 200;
                },
                1e-4, 2e-4, 0.01},
        Variant{"single_level", [](NumericsOptions& n) { n.coarse_start_factor = 1; }, 1e-4, 2e-4,
                0.01},
        Variant{"coarse_x2", [](NumericsOptions& n) { n.coarse_start_factor = 2; }, 1e-4, 2e-4,
                0.01},
        Variant{"backward_euler",
                [](NumericsOptions& n) { n.integrator = IntegratorKind::backward_euler; }, 0.005,
                0.005, 0.5}),
    [](const ::testing::TestParamInfo<Variant>& p) { return std::string(p.param.name); });

}  // namespace
}  // namespace pistonopt
