// The messages of an MPI run (app/cluster/wire.h): what is encoded comes back
// bit for bit, and a message cut short, too long or with an unknown status is
// an error, never a read past its end.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "app/cluster/wire.h"

namespace {

using pistonopt::DesignStatus;
using pistonopt::EvaluatorResult;
using pistonopt::SimulationResult;
using pistonopt::SimulationStatus;
namespace cluster = pistonopt::cluster;

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_same_bits(const std::vector<double>& back, const std::vector<double>& sent) {
  ASSERT_EQ(back.size(), sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i) EXPECT_TRUE(same_bits(back[i], sent[i])) << i;
}

TEST(ClusterWire, ADesignAndItsStartComeBackBitForBit) {
  const std::vector<double> x = {0.1, -0.0, 1e-308, 5e-324, std::numeric_limits<double>::max()};
  std::vector<double> start(24, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < 8; ++i) start[i] = 1e-6 * static_cast<double>(i) - 3e-7;
  const cluster::DesignRequest back = cluster::decode_design(cluster::encode_design({x, start}));
  expect_same_bits(back.x, x);
  expect_same_bits(back.start, start);
  const cluster::DesignRequest cold = cluster::decode_design(cluster::encode_design({x, {}}));
  expect_same_bits(cold.x, x);
  EXPECT_TRUE(cold.start.empty());
  EXPECT_TRUE(cluster::decode_design(cluster::encode_design({})).x.empty());
}

TEST(ClusterWire, AnEvaluationComesBackWithItsStatusReasonFiguresAndOrbit) {
  EvaluatorResult r;
  r.ok = false;
  r.status = DesignStatus::numerical_failure;
  r.reason = "Newton failed at crank step 17 (\u00b5m, 2 lines\nhere)";
  r.figures = {{"power_total_W", 2.682961},
               {"min_film_um", std::numeric_limits<double>::quiet_NaN()},
               {"wear_rate_m3_per_s", -std::numeric_limits<double>::infinity()}};
  r.orbit = {2.5e-7, -1e-4, std::numeric_limits<double>::quiet_NaN(), -0.0};
  const EvaluatorResult back = cluster::decode_result(cluster::encode_result(r));
  expect_same_bits(back.orbit, r.orbit);
  EXPECT_EQ(back.ok, r.ok);
  EXPECT_EQ(back.status, r.status);
  EXPECT_EQ(back.reason, r.reason);
  ASSERT_EQ(back.figures.size(), r.figures.size());
  for (const auto& [name, value] : r.figures) {
    ASSERT_EQ(back.figures.count(name), 1u) << name;
    EXPECT_TRUE(same_bits(back.figures.at(name), value)) << name;
  }
}

SimulationResult every_field_set() {
  SimulationResult s;
  auto& m = s.summary;
  m.status = SimulationStatus::not_converged;
  m.message = "cycle budget spent";
  double v = 1.0;
  for (double* f :
       {&m.power_hydrodynamic_W, &m.power_boundary_W, &m.power_total_W, &m.wear_rate_m3_per_s,
        &m.min_film_m, &m.min_film_crank_deg, &m.min_film_xi_m, &m.min_film_theta_deg,
        &m.contact_fraction, &m.head_land_flow_m3_per_s, &m.indicated_power_W, &m.periodic_residual,
        &m.wall_time_s, &m.min_film_mesh_error, &m.power_total_mesh_error}) {
    *f = (v += 0.125);
  }
  m.cycles = 11;
  m.coarse_cycles = 12;
  m.coarse_steps_per_cycle = 13;
  m.steps_integrated = 1L << 40;
  m.shooting_iterations = 14;
  m.steps_per_cycle = 15;
  m.newton_iterations = 16;
  m.film_evaluations = (1L << 41) + 1;
  m.film_jacobians = (1L << 42) + 3;
  m.cut_steps = 5;
  pistonopt::StepRecord step;
  step.crank_deg = 42.0;
  step.eom_residual = 1e-9;
  step.head_land_flow_m3_s = -3.5e-9;
  s.steps = {step, step};
  s.steps[1].crank_deg = 43.0;
  pistonopt::PressureSnapshot snap;
  snap.crank_deg = 90.0;
  snap.xi_m = {0.0, 0.01};
  snap.theta_deg = {0.0, 90.0, 180.0};
  snap.pressure_Pa = {{1.0, 2.0}, {3.0, 4.0}, {5.0, 6.0}};
  snap.film_m = {{1e-6, 2e-6}, {3e-6, 4e-6}, {5e-6, 6e-6}};
  snap.contact_pressure_Pa = {{0.0, 0.0}, {0.0, 7.0}, {0.0, 0.0}};
  s.snapshots = {snap};
  s.periodic_state = {1.0, 2.0, 3.0};
  s.coarse_periodic_state = {4.0};
  s.coarse_defect = {5.0, 6.0};
  return s;
}

TEST(ClusterWire, ASimulationComesBackWholeSummaryStepsSnapshotsAndStates) {
  const SimulationResult s = every_field_set();
  const SimulationResult b = cluster::decode_simulation(cluster::encode_simulation(s));
  const auto& m = s.summary;
  const auto& n = b.summary;
  EXPECT_EQ(n.status, m.status);
  EXPECT_EQ(n.message, m.message);
  EXPECT_EQ(n.power_hydrodynamic_W, m.power_hydrodynamic_W);
  EXPECT_EQ(n.power_boundary_W, m.power_boundary_W);
  EXPECT_EQ(n.power_total_W, m.power_total_W);
  EXPECT_EQ(n.wear_rate_m3_per_s, m.wear_rate_m3_per_s);
  EXPECT_EQ(n.min_film_m, m.min_film_m);
  EXPECT_EQ(n.min_film_crank_deg, m.min_film_crank_deg);
  EXPECT_EQ(n.min_film_xi_m, m.min_film_xi_m);
  EXPECT_EQ(n.min_film_theta_deg, m.min_film_theta_deg);
  EXPECT_EQ(n.contact_fraction, m.contact_fraction);
  EXPECT_EQ(n.head_land_flow_m3_per_s, m.head_land_flow_m3_per_s);
  EXPECT_EQ(n.indicated_power_W, m.indicated_power_W);
  EXPECT_EQ(n.periodic_residual, m.periodic_residual);
  EXPECT_EQ(n.wall_time_s, m.wall_time_s);
  EXPECT_EQ(n.min_film_mesh_error, m.min_film_mesh_error);
  EXPECT_EQ(n.power_total_mesh_error, m.power_total_mesh_error);
  EXPECT_EQ(n.cycles, m.cycles);
  EXPECT_EQ(n.coarse_cycles, m.coarse_cycles);
  EXPECT_EQ(n.coarse_steps_per_cycle, m.coarse_steps_per_cycle);
  EXPECT_EQ(n.steps_integrated, m.steps_integrated);
  EXPECT_EQ(n.shooting_iterations, m.shooting_iterations);
  EXPECT_EQ(n.steps_per_cycle, m.steps_per_cycle);
  EXPECT_EQ(n.newton_iterations, m.newton_iterations);
  EXPECT_EQ(n.film_evaluations, m.film_evaluations);
  EXPECT_EQ(n.film_jacobians, m.film_jacobians);
  EXPECT_EQ(n.cut_steps, m.cut_steps);
  ASSERT_EQ(b.steps.size(), 2u);
  EXPECT_EQ(std::memcmp(b.steps.data(), s.steps.data(), 2 * sizeof(pistonopt::StepRecord)), 0);
  ASSERT_EQ(b.snapshots.size(), 1u);
  EXPECT_EQ(b.snapshots[0].crank_deg, 90.0);
  EXPECT_EQ(b.snapshots[0].xi_m, s.snapshots[0].xi_m);
  EXPECT_EQ(b.snapshots[0].theta_deg, s.snapshots[0].theta_deg);
  EXPECT_EQ(b.snapshots[0].pressure_Pa, s.snapshots[0].pressure_Pa);
  EXPECT_EQ(b.snapshots[0].film_m, s.snapshots[0].film_m);
  EXPECT_EQ(b.snapshots[0].contact_pressure_Pa, s.snapshots[0].contact_pressure_Pa);
  EXPECT_EQ(b.periodic_state, s.periodic_state);
  EXPECT_EQ(b.coarse_periodic_state, s.coarse_periodic_state);
  EXPECT_EQ(b.coarse_defect, s.coarse_defect);
}

TEST(ClusterWire, EveryMessageCutShortIsAnError) {
  const std::string whole = cluster::encode_simulation(every_field_set());
  for (std::size_t n = 0; n < whole.size(); ++n) {
    EXPECT_THROW(cluster::decode_simulation(std::string_view(whole).substr(0, n)),
                 cluster::WireError)
        << n << " of " << whole.size() << " bytes";
  }
  EvaluatorResult r;
  r.figures = {{"power_total_W", 1.0}};
  r.orbit = {1.0, 2.0};
  const std::string result = cluster::encode_result(r);
  for (std::size_t n = 0; n < result.size(); ++n) {
    EXPECT_THROW(cluster::decode_result(std::string_view(result).substr(0, n)), cluster::WireError);
  }
}

TEST(ClusterWire, BytesLeftOverOrAnUnknownStatusAreErrors) {
  EXPECT_THROW(cluster::decode_design(cluster::encode_design({{1.0}, {}}) + "x"),
               cluster::WireError);
  const std::string design = cluster::encode_design({{1.0}, {2.0, 3.0}});
  for (std::size_t n = 0; n < design.size(); ++n) {
    EXPECT_THROW(cluster::decode_design(std::string_view(design).substr(0, n)), cluster::WireError);
  }
  EvaluatorResult r;
  std::string bytes = cluster::encode_result(r);
  bytes[1] = 99;  // the status follows the ok byte
  EXPECT_THROW(cluster::decode_result(bytes), cluster::WireError);
  // A length prefix larger than the message is refused before anything is allocated.
  cluster::WireWriter w;
  w.put(static_cast<std::uint64_t>(1) << 60);
  EXPECT_THROW(cluster::decode_design(w.take()), cluster::WireError);
}

}  // namespace
