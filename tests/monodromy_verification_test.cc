// The monodromy matrix of a cycle, propagated from the crank steps' Jacobians,
// against central finite differences of the cycle map, with and without the
// piston's inertia (a verification: 17 simulated cycles per case).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "app/config.h"
#include "model/secondary_dynamics.h"

namespace pistonopt {
namespace {

PistonModelOptions thesis_grid_options(bool inertia) {
  return load_config(std::string(PISTONOPT_SOURCE_DIR "/configs/base.toml"),
                     {"numerics.axial_nodes=17", "numerics.circumferential_nodes=11",
                      std::string("model.inertia=") + (inertia ? "true" : "false")});
}

DynamicsState scale_of(const PistonModelOptions& o) {
  const double c = o.piston.clearance_m, L = o.piston.length_m, w = o.crank.speed_rad_s;
  DynamicsState s;
  s << c, c / L, c, c / L, c * w, c * w / L, c * w, c * w / L;
  return s;
}

// The third cycle from rest, with its monodromy, against central finite
// differences of the cycle map; cut_steps: the steps it takes in substeps.
void expect_monodromy_matches_finite_differences(const PistonModelOptions& o,
                                                 SecondaryDynamics& dyn, int cut_steps) {
  DynamicsState y = dyn.integrate_cycle(DynamicsState::Zero(), true, false, false).end;
  y = dyn.integrate_cycle(y, false, false, false).end;
  const CycleResult base = dyn.integrate_cycle(y, false, false, true);
  ASSERT_TRUE(base.ok) << base.message;
  ASSERT_EQ(base.cut_steps, cut_steps);
  const DynamicsState s = scale_of(o);
  const Monodromy S = s.asDiagonal(), Si = s.cwiseInverse().asDiagonal();
  const Monodromy analytic = Si * base.monodromy * S;
  Monodromy fd;
  for (int j = 0; j < 8; ++j) {
    // Central differences with 1e-5 of each state's scale: truncation ~1e-10,
    // Newton tolerance noise ~1e-9 / 1e-5 = 1e-4 of a unit column at most.
    const double h = 1e-5 * s[j];
    DynamicsState yp = y, ym = y;
    yp[j] += h;
    ym[j] -= h;
    const CycleResult a = dyn.integrate_cycle(yp, false, false, false);
    const CycleResult b = dyn.integrate_cycle(ym, false, false, false);
    ASSERT_TRUE(a.ok && b.ok);
    fd.col(j) = Si * (a.end - b.end) / (2 * h) * s[j];
  }
  // Pose columns carry the dynamics (entries of order 1); the velocity inputs
  // act only through the inertia terms (entries ~1e-5).
  EXPECT_LT((analytic - fd).cwiseAbs().maxCoeff(), 1e-4 * fd.cwiseAbs().maxCoeff());
  EXPECT_GT(fd.cwiseAbs().maxCoeff(), 0.1);
}

class MonodromyTest : public ::testing::TestWithParam<bool> {};

TEST_P(MonodromyTest, MatchesFiniteDifferencesOfTheCycleMap) {
  const PistonModelOptions o = thesis_grid_options(GetParam());
  SecondaryDynamics dyn(o, MeshOptions{17, 11, 0});
  expect_monodromy_matches_finite_differences(o, dyn, 0);
}

INSTANTIATE_TEST_SUITE_P(Inertia, MonodromyTest, ::testing::Bool());

// The same through a step taken in substeps (SecondaryDynamics::cut_step): the
// sensitivities carried through its backward-Euler substeps and handed on as
// the BDF2 history of a step from q_n, v_n.
TEST(MonodromyThroughACutStep, MatchesFiniteDifferencesOfTheCycleMap) {
  const PistonModelOptions o = thesis_grid_options(true);
  SecondaryDynamics dyn(o, MeshOptions{17, 11, 0});
  dyn.set_forced_cut_step(240);  // 120 deg at 0.5 deg steps
  expect_monodromy_matches_finite_differences(o, dyn, 1);
}

}  // namespace
}  // namespace pistonopt
