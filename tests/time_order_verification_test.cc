// Observed order in time of the crank-step integrator on the periodic orbit:
// the orbit at the steps h, h/2, h/4; the differences e(h) = |F(h) - F(h/2)| of
// a figure F shrink as h^p, p = log2(e(h) / e(h/2)). BDF2 shows p near 2,
// backward Euler p near 1: the procedure tells the two integrators apart.
//
// The forcing is smooth: a cylinder-pressure table on 1-deg knots (monotone
// cubic, continuous slope; every knot a step point of all three steps). The
// ideal cycle is not: it is a linear interpolant of 0.1-deg knots (a slope jump
// at each, off the step points) with large slope jumps at the valve events, and
// its orders scatter (-0.2 to 4.1 over the triples of steps from 2 deg down to
// 0.125 deg).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "model/piston_options.h"
#include "model/piston_simulation.h"

namespace pistonopt {
namespace {

// Steps [deg] where BDF2's differences are in their asymptotic range: the
// power's orders over the triples from 2 deg down are 4.8, 0.7, 1.4, then 2.0
// here and 2.2 at half these steps.
constexpr double kStepsDeg[] = {0.25, 0.125, 0.0625};

struct Orders {
  double power = 0.0;       // of the cycle-mean total power
  double trajectory = 0.0;  // of the pose (x_cm, tilt) over the crank angles of the step h
};

class TimeOrder : public ::testing::Test {
 protected:
  void SetUp() override {
    // 0.624 bar (suction) to 7.6 bar at crank angle 0, smooth and periodic.
    for (int deg = 0; deg < 360; ++deg) {
      const double s = 0.5 * (1.0 + std::cos(deg * std::numbers::pi / 180.0));
      table_.crank_deg.push_back(deg);
      table_.absolute_Pa.push_back((0.624 + (7.6 - 0.624) * std::pow(s, 8)) * 1e5);
    }
  }

  // The base case's piston on the 17 x 11 grid, one level (no coarse start),
  // the periodic state to 1e-10 so that the shooting's error lies far below the
  // differences of the step.
  PistonModelOptions options_at(IntegratorKind integrator, double step_deg) const {
    PistonModelOptions o;
    o.numerics.axial_nodes = 17;
    o.numerics.circumferential_nodes = 11;
    o.numerics.integrator = integrator;
    o.numerics.step_rad = step_deg * std::numbers::pi / 180.0;
    o.numerics.periodic_tolerance = 1e-10;
    o.numerics.coarse_start_factor = 1;
    o.pressure.source = PressureSource::table;
    o.pressure.table = table_;
    return o;
  }

  Orders observed_orders(IntegratorKind integrator, const char* name) const {
    std::vector<SimulationResult> runs;
    for (const double h : kStepsDeg) {
      runs.push_back(simulate(options_at(integrator, h)));
      const SimulationResult& r = runs.back();
      EXPECT_TRUE(r.summary.converged()) << name << " at " << h << " deg: " << r.summary.brief();
      EXPECT_LE(r.summary.periodic_residual, 1e-10) << name << " at " << h << " deg";
      EXPECT_EQ(static_cast<int>(r.steps.size()), r.summary.steps_per_cycle);
      std::printf("%s %.4f deg: P_total %.10f W, %d cycles, %.2f s\n", name, h,
                  r.summary.power_total_W, r.summary.cycles, r.summary.wall_time_s);
    }
    const PistonModelOptions o = options_at(integrator, kStepsDeg[0]);
    const double c = o.piston.clearance_m, L = o.piston.length_m;
    // Differences between the runs at h and h/2: of the cycle-mean power, and
    // the largest of the pose in clearances (x_cm / c, tilt L / c) over the
    // crank angles of the run at h (its step k is step 2k at h/2).
    std::vector<double> power, trajectory;
    for (std::size_t i = 0; i + 1 < runs.size(); ++i) {
      const SimulationResult &a = runs[i], &b = runs[i + 1];
      if (a.steps.empty() || b.steps.size() != 2 * a.steps.size()) {
        ADD_FAILURE() << name << ": no cycle to compare at " << kStepsDeg[i] << " deg";
        return {};
      }
      power.push_back(std::abs(a.summary.power_total_W - b.summary.power_total_W));
      double worst = 0.0;
      for (std::size_t k = 0; k < a.steps.size(); ++k) {
        const StepRecord &sa = a.steps[k], &sb = b.steps[2 * k + 1];
        EXPECT_NEAR(sa.crank_deg, sb.crank_deg, 1e-9);
        worst = std::max({worst, std::abs(sa.x_cm_m - sb.x_cm_m) / c,
                          std::abs(sa.tilt_rad - sb.tilt_rad) * L / c});
      }
      trajectory.push_back(worst);
    }
    Orders p;
    p.power = std::log2(power[0] / power[1]);
    p.trajectory = std::log2(trajectory[0] / trajectory[1]);
    std::printf(
        "%s: power differences %.3e, %.3e W: order %.2f; pose differences %.3e, %.3e: "
        "order %.2f\n",
        name, power[0], power[1], p.power, trajectory[0], trajectory[1], p.trajectory);
    return p;
  }

  PressureSamples table_;
};

TEST_F(TimeOrder, Bdf2IsSecondOrderOnThePeriodicOrbit) {
  const Orders p = observed_orders(IntegratorKind::bdf2, "bdf2");
  EXPECT_GT(p.power, 1.8);
  EXPECT_GT(p.trajectory, 1.8);
}

TEST_F(TimeOrder, BackwardEulerIsFirstOrderOnThePeriodicOrbit) {
  const Orders p = observed_orders(IntegratorKind::backward_euler, "backward_euler");
  EXPECT_LT(p.power, 1.3);
  EXPECT_LT(p.trajectory, 1.3);
}

}  // namespace
}  // namespace pistonopt
