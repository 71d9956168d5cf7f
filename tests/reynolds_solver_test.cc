// Verification of the finite-volume Reynolds solver against analytic solutions
// (docs/model.md section 3): the infinitely wide inclined slider pad, the long-strip
// squeeze film, the observed order of convergence, and the complementarity
// conditions of the Reynolds (Swift-Stieber) cavitation solution.
#include "model/reynolds_solver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace pistonopt {
namespace {

// A piston-shaped mesh used as a rectangle: no groove, full circumference, so
// with a film independent of theta the solution is one-dimensional in xi.
struct Strip {
  PistonGeometry piston;
  GrooveGeometry groove;
  ModelOptions model;
  Strip(double length_m, CavitationModel cav = CavitationModel::half_sommerfeld) {
    piston.length_m = length_m;
    groove.enabled = false;
    model.patches = PatchLayout::single_patch;
    model.cavitation = cav;
  }
};

ReynoldsOptions exact_options(CavitationModel cav, double mu) {
  ReynoldsOptions o;
  o.cavitation = cav;
  o.viscosity_Pa_s = mu;
  o.film_floor_m = 1e-15;  // h_eff = h to 1e-19 relative for micrometre films
  return o;
}

// Inclined pad: B = 16.575 mm, h1 = 10 um (inlet), h0 = 5.02 um (outlet),
// mu = 1 mPa s, U = 10 m/s. Returns max |p - p_exact| / max p_exact.
double inclined_pad_error(int axial_nodes, double* peak = nullptr) {
  const double B = 16.575e-3, h1 = 10e-6, h0 = 5.02e-6, mu = 1e-3, U = 10.0;
  Strip s(B);
  MeshOptions mo{axial_nodes, 5, 0};
  PistonMesh mesh(s.piston, s.groove, s.model, mo);
  FilmFactorModel factors(ReynoldsModel::standard, SurfaceOptions{});
  ReynoldsSolver solver(mesh, factors, exact_options(CavitationModel::half_sommerfeld, mu));
  const int n = mesh.node_count();
  Eigen::VectorXd h(n), hdot = Eigen::VectorXd::Zero(n);
  // The bore slides at -U (towards xi = 0): the inlet is the head end xi = B.
  for (int k = 0; k < n; ++k) h[k] = h0 + (h1 - h0) * mesh.node_xi()[static_cast<size_t>(k)] / B;
  EXPECT_TRUE(solver.solve(h, hdot, U, 0.0));
  const double H1 = h1 / h0;
  double err = 0.0, pmax = 0.0;
  for (int k = 0; k < n; ++k) {
    const double X = (B - mesh.node_xi()[static_cast<size_t>(k)]) / B;
    const double H = H1 - (H1 - 1.0) * X;
    const double exact =
        6.0 * mu * U * B / (h0 * h0) * (H1 - 1.0) * X * (1.0 - X) / ((H1 + 1.0) * H * H);
    err = std::max(err, std::abs(solver.pressure()[k] - exact));
    pmax = std::max(pmax, exact);
  }
  if (peak) *peak = pmax;
  return err / pmax;
}

TEST(ReynoldsSolver, InclinedPadMatchesAnalyticSolution) {
  double peak = 0.0;
  const double err = inclined_pad_error(33, &peak);
  EXPECT_LT(err, 0.005) << "error relative to the peak on a 33-node grid";
  // The sampled analytic peak against the closed-form maximum
  // p_max = 6 mu U B / h0^2 (H1 - 1) / (4 H1 (H1 + 1)) at X = H1 / (H1 + 1):
  // checks the transcription of the formula (sampling error is O(dx^2)).
  const double H1 = 10.0 / 5.02;
  const double pmax =
      6e-3 * 10.0 * 16.575e-3 / (5.02e-6 * 5.02e-6) * (H1 - 1.0) / (4.0 * H1 * (H1 + 1.0));
  EXPECT_NEAR(peak / pmax, 1.0, 0.01);
}

TEST(ReynoldsSolver, InclinedPadConvergesAtSecondOrder) {
  std::vector<double> errors;
  for (int n : {17, 33, 65, 129}) errors.push_back(inclined_pad_error(n));
  for (size_t k = 1; k < errors.size(); ++k) {
    const double order = std::log2(errors[k - 1] / errors[k]);
    EXPECT_GT(order, 1.9) << "refinement " << k;
    EXPECT_LT(order, 2.2) << "refinement " << k;
  }
}

TEST(ReynoldsSolver, LongStripSqueezeFilm) {
  const double B = 10e-3, h = 4e-6, mu = 2e-3, hdot = -1e-4;  // approaching
  Strip s(B);
  const int nx = 33;
  PistonMesh mesh(s.piston, s.groove, s.model, MeshOptions{nx, 5, 0});
  FilmFactorModel factors(ReynoldsModel::standard, SurfaceOptions{});
  ReynoldsSolver solver(mesh, factors, exact_options(CavitationModel::reynolds, mu));
  const int n = mesh.node_count();
  Eigen::VectorXd hv = Eigen::VectorXd::Constant(n, h), hd = Eigen::VectorXd::Constant(n, hdot);
  ASSERT_TRUE(solver.solve(hv, hd, 0.0, 0.0));
  // The FV scheme is exact for the quadratic solution: pointwise to roundoff.
  double pmax = 0.0, err = 0.0, load = 0.0;
  for (int k = 0; k < n; ++k) {
    const double x = mesh.node_xi()[static_cast<size_t>(k)] - 0.5 * B;
    const double exact = 6.0 * mu * hdot * (x * x - 0.25 * B * B) / (h * h * h);
    pmax = std::max(pmax, exact);
    err = std::max(err, std::abs(solver.pressure()[k] - exact));
  }
  EXPECT_LT(err / pmax, 1e-10);
  // Load per unit length by the nodal (trapezoidal) quadrature along one line:
  // its error for a parabola is exactly (dx / B)^2 of the load.
  const auto& patch = mesh.patches()[0];
  for (int i = 0; i < nx; ++i) {
    load += solver.pressure()[mesh.node(0, i, patch.n_theta / 2)] * mesh.axial_extent(i);
  }
  const double W = -mu * hdot * B * B * B / (h * h * h);
  const double dx = B / (nx - 1);
  EXPECT_NEAR(load / W, 1.0 - (dx / B) * (dx / B), 1e-10);
}

// A tilted, eccentric piston film with cavitation on part of the patches.
struct PistonCase {
  PistonModelOptions o;
  PistonMesh mesh;
  FilmFactorModel factors;
  Eigen::VectorXd h, hdot;
  explicit PistonCase(CavitationModel cav)
      : mesh(o.piston, o.groove, o.model, MeshOptions{33, 21, 0}),
        factors(ReynoldsModel::standard, o.surface) {
    o.model.cavitation = cav;
    const int n = mesh.node_count();
    h.resize(n);
    hdot.resize(n);
    for (int k = 0; k < n; ++k) {
      const double xi = mesh.node_xi()[static_cast<size_t>(k)];
      const double c = mesh.cos_theta()[static_cast<size_t>(k)];
      h[k] = 3e-6 - (1.2e-6 + (xi - 8.965e-3) * 1.5e-4) * c;
      hdot[k] = -(2e-4 + (xi - 8.965e-3) * 0.05) * c;
    }
  }
};

TEST(ReynoldsSolver, ComplementarityHoldsForReynoldsCavitation) {
  PistonCase pc(CavitationModel::reynolds);
  ReynoldsSolver solver(pc.mesh, pc.factors,
                        exact_options(CavitationModel::reynolds, pc.o.lubricant.viscosity_Pa_s));
  ASSERT_TRUE(solver.solve(pc.h, pc.hdot, 3.0, 3e5));
  const Eigen::VectorXd& p = solver.pressure();
  const Eigen::VectorXd w = solver.discrete_residual(p);
  int cavitated = 0, positive = 0;
  // Residual scale: the largest single flux term of the equation.
  const double scale =
      w.cwiseAbs().maxCoeff() +
      solver.discrete_residual(Eigen::VectorXd::Zero(p.size())).cwiseAbs().maxCoeff();
  for (int k = 0; k < p.size(); ++k) {
    EXPECT_GE(p[k], 0.0);
    if (pc.mesh.is_dirichlet()[static_cast<size_t>(k)]) continue;
    if (p[k] > 0.0) {
      ++positive;
      EXPECT_LT(std::abs(w[k]), 1e-10 * scale) << "node " << k;
    } else {
      ++cavitated;
      EXPECT_GT(w[k], -1e-10 * scale) << "multiplier must be >= 0 at node " << k;
    }
  }
  EXPECT_GT(cavitated, 10) << "the case must actually cavitate";
  EXPECT_GT(positive, 10);
}

TEST(ReynoldsSolver, HalfSommerfeldClipsTheUnconstrainedSolution) {
  PistonCase pc(CavitationModel::half_sommerfeld);
  ReynoldsSolver hs(pc.mesh, pc.factors,
                    exact_options(CavitationModel::half_sommerfeld, pc.o.lubricant.viscosity_Pa_s));
  ReynoldsSolver rey(pc.mesh, pc.factors,
                     exact_options(CavitationModel::reynolds, pc.o.lubricant.viscosity_Pa_s));
  ASSERT_TRUE(hs.solve(pc.h, pc.hdot, 3.0, 3e5));
  ASSERT_TRUE(rey.solve(pc.h, pc.hdot, 3.0, 3e5));
  // Both non-negative, and they differ: the half-Sommerfeld field keeps the
  // unconstrained pressure next to the cut, Swift-Stieber re-solves with p = 0 there.
  double diff = 0.0;
  for (int k = 0; k < hs.pressure().size(); ++k) {
    EXPECT_GE(hs.pressure()[k], 0.0);
    diff = std::max(diff, std::abs(hs.pressure()[k] - rey.pressure()[k]));
  }
  EXPECT_GT(diff, 1.0);
}

// dp/d(direction) from the factorisation against central finite differences.
TEST(ReynoldsSolver, PressureDerivativesMatchFiniteDifferences) {
  for (CavitationModel cav : {CavitationModel::half_sommerfeld, CavitationModel::reynolds}) {
    PistonCase pc(cav);
    ReynoldsOptions ro = exact_options(cav, pc.o.lubricant.viscosity_Pa_s);
    ro.film_floor_m = 3e-8;
    ReynoldsSolver solver(pc.mesh, pc.factors, ro);
    const int n = pc.mesh.node_count();
    Eigen::MatrixXd dir(n, 1);
    for (int k = 0; k < n; ++k) dir(k, 0) = -pc.mesh.cos_theta()[static_cast<size_t>(k)];
    ASSERT_TRUE(solver.solve(pc.h, pc.hdot, 3.0, 3e5));
    const Eigen::VectorXd dq = solver.gap_derivative(dir).col(0);
    const Eigen::VectorXd dv = solver.squeeze_derivative(dir).col(0);
    const double eps = 1e-10, veps = 1e-7;
    auto force = [&](const Eigen::VectorXd& p) {  // a smooth functional of p
      double F = 0.0;
      for (int k = 0; k < n; ++k)
        F += p[k] * dir(k, 0) * pc.mesh.land_area()[static_cast<size_t>(k)];
      return F;
    };
    ASSERT_TRUE(solver.solve(pc.h + eps * dir.col(0), pc.hdot, 3.0, 3e5));
    const double Fp = force(solver.pressure());
    ASSERT_TRUE(solver.solve(pc.h - eps * dir.col(0), pc.hdot, 3.0, 3e5));
    const double Fm = force(solver.pressure());
    ASSERT_TRUE(solver.solve(pc.h, pc.hdot + veps * dir.col(0), 3.0, 3e5));
    const double Vp = force(solver.pressure());
    ASSERT_TRUE(solver.solve(pc.h, pc.hdot - veps * dir.col(0), 3.0, 3e5));
    const double Vm = force(solver.pressure());
    Eigen::VectorXd dqf = dq, dvf = dv;
    EXPECT_NEAR(force(dqf), (Fp - Fm) / (2 * eps), 1e-5 * std::abs(force(dqf)));
    EXPECT_NEAR(force(dvf), (Vp - Vm) / (2 * veps), 1e-6 * std::abs(force(dvf)));
  }
}

}  // namespace
}  // namespace pistonopt
