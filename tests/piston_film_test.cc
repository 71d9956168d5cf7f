// The film-load Jacobians dG/d(pose) and dG/d(rates), which Newton and the
// monodromy propagation rely on, against central finite differences of the
// loads themselves (Ceres GradientChecker style), with and without asperity
// contact and for both cavitation models.
#include "model/piston_film.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pistonopt {
namespace {

struct JacobianCase {
  CavitationModel cavitation;
  double x_cm_m;    // eccentricity
  double tilt_rad;  // tilt
  bool expect_contact;
  ReynoldsModel reynolds = ReynoldsModel::standard;
  bool poiseuille = false;
  bool unequal_roughness = false;  // piston 0.3 um, bore 0.2 um
  double U = 2.5;                  // sliding velocity [m/s]; 0: pure squeeze
  bool profiled = false;           // taper 1 um, barrel 0.5 um at 8 mm, ovality 0.5 um
  double uncovered_m = 0.0;        // the skirt's length outside the bore [m]
};

class PistonFilmJacobian : public ::testing::TestWithParam<JacobianCase> {};

TEST_P(PistonFilmJacobian, MatchesFiniteDifferences) {
  const JacobianCase jc = GetParam();
  PistonModelOptions o;
  o.model.cavitation = jc.cavitation;
  o.model.reynolds = jc.reynolds;
  o.model.poiseuille_shear = jc.poiseuille;
  if (jc.unequal_roughness) {
    o.surface.piston_roughness_m = 0.3e-6;
    o.surface.bore_roughness_m = 0.2e-6;
    o.surface.roughness_m = std::hypot(0.3e-6, 0.2e-6);
  }
  if (jc.profiled) {
    o.profile.taper_m = 1e-6;
    o.profile.barrel_m = 0.5e-6;
    o.profile.barrel_from_skirt_m = 8e-3;
    o.profile.ovality_m = 0.5e-6;
  }
  PistonFilm film(o, MeshOptions{17, 11, 0});
  film.set_uncovered_length(jc.uncovered_m);
  const Pose q{jc.x_cm_m, jc.tilt_rad};
  const Pose v{2e-4, -0.03};
  const double U = jc.U, p_head = 4e5;
  const FilmLoad ref = film.evaluate(q, v, U, p_head, true);
  ASSERT_TRUE(ref.ok);
  const Eigen::Matrix2d dq = ref.d_pose, dv = ref.d_rate;
  if (jc.expect_contact) {
    EXPECT_GT(std::abs(ref.contact_force_N), 1.0);
  } else {
    EXPECT_LT(std::abs(ref.contact_force_N), 1e-3);
  }
  const double c = o.piston.clearance_m, L = o.piston.length_m;
  // Steps: 1e-5 of the clearance in pose, 1e-5 of the rates' scale; central
  // differences then carry ~1e-10 truncation, while the half-Sommerfeld clipping
  // and the active set are piecewise smooth: a node switching inside the step
  // shows up as a ~1e-4 relative deviation at most. Tolerance: 2e-4 of the
  // column's norm.
  const double hq[2] = {1e-5 * c, 1e-5 * c / L};
  const double hv[2] = {1e-5 * 0.01, 1e-5 * 0.01 / L};
  // Force and moment rows are compared separately (their units differ; a
  // force-dominated norm would hide moment errors), each entry against 2e-4 of
  // the largest entry of its row and matrix.
  const double row_q[2] = {dq.row(0).cwiseAbs().maxCoeff(), dq.row(1).cwiseAbs().maxCoeff()};
  const double row_v[2] = {dv.row(0).cwiseAbs().maxCoeff(), dv.row(1).cwiseAbs().maxCoeff()};
  for (int j = 0; j < 2; ++j) {
    Pose qp = q, qm = q, vp = v, vm = v;
    (j == 0 ? qp.x_cm_m : qp.tilt_rad) += hq[j];
    (j == 0 ? qm.x_cm_m : qm.tilt_rad) -= hq[j];
    (j == 0 ? vp.x_cm_m : vp.tilt_rad) += hv[j];
    (j == 0 ? vm.x_cm_m : vm.tilt_rad) -= hv[j];
    const Eigen::Vector2d Gqp = film.evaluate(qp, v, U, p_head, false).load;
    const Eigen::Vector2d Gqm = film.evaluate(qm, v, U, p_head, false).load;
    const Eigen::Vector2d Gvp = film.evaluate(q, vp, U, p_head, false).load;
    const Eigen::Vector2d Gvm = film.evaluate(q, vm, U, p_head, false).load;
    const Eigen::Vector2d fdq = (Gqp - Gqm) / (2 * hq[j]);
    const Eigen::Vector2d fdv = (Gvp - Gvm) / (2 * hv[j]);
    for (int i = 0; i < 2; ++i) {
      EXPECT_LT(std::abs(fdq[i] - dq(i, j)), 2e-4 * row_q[i]) << "pose entry " << i << j;
      EXPECT_LT(std::abs(fdv[i] - dv(i, j)), 2e-4 * row_v[i]) << "rate entry " << i << j;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, PistonFilmJacobian,
    ::testing::Values(
        JacobianCase{CavitationModel::half_sommerfeld, 0.8e-6, 5e-5, false},
        JacobianCase{CavitationModel::reynolds, 0.8e-6, 5e-5, false},
        JacobianCase{CavitationModel::half_sommerfeld, 1.9e-6, 1.2e-4, true},
        JacobianCase{CavitationModel::reynolds, 1.9e-6, 1.2e-4, true},
        JacobianCase{CavitationModel::reynolds, 0.8e-6, 5e-5, false, ReynoldsModel::standard, true},
        JacobianCase{CavitationModel::reynolds, 0.8e-6, 5e-5, false, ReynoldsModel::average},
        JacobianCase{CavitationModel::half_sommerfeld, 1.9e-6, 1.2e-4, true, ReynoldsModel::average,
                     true},
        JacobianCase{CavitationModel::reynolds, 1.9e-6, 1.2e-4, true, ReynoldsModel::average, true,
                     true},
        // Pure squeeze near contact: d(h_T)/dt = Phi(H) dh/dt depends on the pose.
        JacobianCase{CavitationModel::reynolds, 1.9e-6, 1.2e-4, true, ReynoldsModel::average, false,
                     false, 0.0},
        // A profiled piston in contact at the head end: the relief enters every
        // film-dependent term.
        JacobianCase{CavitationModel::reynolds, 2.8e-6, 1.2e-4, true, ReynoldsModel::average, true,
                     false, 2.5, true},
        // The skirt partly outside the bore, its edge at 2.5 mm inside the
        // control volume of the node at 2.64 mm (17 axial nodes: 0.88 mm on the
        // skirt land): nodes below it vented, that node's area cut to 2/3; in
        // contact on the skirt next to the edge with the head tilted away.
        JacobianCase{CavitationModel::reynolds, 0.8e-6, 5e-5, false, ReynoldsModel::standard, false,
                     false, 2.5, false, 2.5e-3},
        JacobianCase{CavitationModel::half_sommerfeld, 1.9e-6, -1.2e-4, true,
                     ReynoldsModel::average, true, false, 2.5, false, 2.5e-3},
        JacobianCase{CavitationModel::reynolds, 1.9e-6, -1.2e-4, true, ReynoldsModel::average, true,
                     true, 2.5, false, 2.5e-3}));

// A centred piston carries no lateral load and its hydrodynamic loss is the
// Couette value mu U^2 A / c over the lubricated land plus the groove's.
TEST(PistonFilm, CentredPistonIsSymmetricAndCouette) {
  PistonModelOptions o;
  PistonFilm film(o, MeshOptions{17, 11, 0});
  const double U = 3.0;
  const FilmLoad f = film.evaluate(Pose{}, Pose{}, U, 5e5, false);
  EXPECT_LT(std::abs(f.film_force_N), 1e-9 * 5e5 * 1e-4);
  const double R = 0.5 * o.piston.diameter_m, c = o.piston.clearance_m;
  const double arc = 2.0 * 2.0 * o.model.patch_half_angle_rad * R;  // both patches
  const double land = (o.piston.length_m - o.groove.width_m) * arc;
  const double groove = o.groove.width_m * arc;
  const double mu = o.lubricant.viscosity_Pa_s;
  const double h_eff = 0.5 * (c + std::sqrt(c * c + std::pow(0.01 * c, 2)));
  const double expected = mu * U * U * (land / h_eff + groove / (h_eff + o.groove.depth_m));
  EXPECT_NEAR(f.power_hyd_W / expected, 1.0, 1e-12);
  EXPECT_NEAR(f.friction_hyd_N, -f.power_hyd_W / U, 1e-12);
}

// Moment of a pure tilt: film pressure resists tilting (restoring moment).
TEST(PistonFilm, SqueezeResistsLateralMotion) {
  PistonModelOptions o;
  PistonFilm film(o, MeshOptions{17, 11, 0});
  const FilmLoad f = film.evaluate(Pose{}, Pose{1e-4, 0.0}, 0.0, 0.0, true);
  EXPECT_LT(f.film_force_N, 0.0) << "moving towards +x squeezes the thrust-side film";
  const FilmLoad g = film.evaluate(Pose{}, Pose{0.0, 0.05}, 0.0, 0.0, true);
  EXPECT_LT(g.film_moment_N_m, 0.0) << "tilting the head towards +x is resisted";
  EXPECT_LT(f.d_rate(0, 0), 0.0);
  EXPECT_LT(g.d_rate(1, 1), 0.0);
}

}  // namespace
}  // namespace pistonopt

namespace pistonopt {
namespace {

// Head-land flow of a centred piston (uniform film): with U only, pure Couette
// flow -U h/2 per unit width towards the skirt; with p_head only, the head land
// carries the linear pressure rise of its Dirichlet edges exactly (FV is exact
// for linear p), so the Poiseuille flow is h^3 p_head / (12 mu L_head) per unit
// width towards the groove. Width: the lubricated arc of both patches, both halves.
TEST(PistonFilm, HeadLandFlowOfACentredPiston) {
  PistonModelOptions o;
  o.model.cavitation = CavitationModel::half_sommerfeld;
  PistonFilm film(o, MeshOptions{17, 11, 0});
  const double R = 0.5 * o.piston.diameter_m, c = o.piston.clearance_m;
  const double h = film.reynolds().effective_film(c);
  const double arc = 2.0 * 2.0 * o.model.patch_half_angle_rad * R;
  const double U = 3.0, p_head = 5e5, mu = o.lubricant.viscosity_Pa_s;
  const double head_land = o.piston.length_m - o.groove.edge_from_skirt_m - o.groove.width_m;
  const FilmLoad couette = film.evaluate(Pose{}, Pose{}, U, 0.0, false);
  EXPECT_NEAR(couette.head_land_flow_m3_s, 0.5 * U * h * arc, 1e-12 * U * h * arc);
  const FilmLoad poiseuille = film.evaluate(Pose{}, Pose{}, 0.0, p_head, false);
  const double expected = h * h * h / (12.0 * mu) * p_head / head_land * arc;
  EXPECT_NEAR(poiseuille.head_land_flow_m3_s, expected, 1e-9 * expected);
}

// The friction moment of an eccentric piston against an independent quadrature
// of M_f = 2 mu U R L_land * integral over the patches of cos(theta) / h(theta) dtheta
// (Couette shear -mu U / h on the lands, h = c - x cos(theta), no tilt), plus
// the groove's with h + depth. It changes sign with the eccentricity.
TEST(PistonFilm, FrictionMomentMatchesQuadrature) {
  PistonModelOptions o;
  PistonFilm film(o, MeshOptions{33, 41, 0});
  const double R = 0.5 * o.piston.diameter_m, c = o.piston.clearance_m, x = 1.2e-6;
  const double U = 2.0, mu = o.lubricant.viscosity_Pa_s, tp = o.model.patch_half_angle_rad;
  const double land = o.piston.length_m - o.groove.width_m, depth = o.groove.depth_m;
  double integral_land = 0.0, integral_groove = 0.0;
  const int n = 20000;
  for (int side = 0; side < 2; ++side) {  // thrust patch [0, tp], anti-thrust [pi - tp, pi]
    for (int k = 0; k < n; ++k) {
      const double th = (side == 0 ? 0.0 : 3.14159265358979323846 - tp) + (k + 0.5) * tp / n;
      const double hh = film.reynolds().effective_film(c - x * std::cos(th));
      integral_land += std::cos(th) / hh * tp / n;
      integral_groove += std::cos(th) / (hh + depth) * tp / n;
    }
  }
  const double expected =
      2.0 * mu * U * R * R * (land * integral_land + o.groove.width_m * integral_groove);
  const FilmLoad f = film.evaluate(Pose{x, 0.0}, Pose{}, U, 0.0, false);
  // Trapezoidal rule in theta on 41 nodes per patch: O(dtheta^2) ~ 5e-4 relative.
  EXPECT_NEAR(f.friction_moment_N_m, expected, 1e-3 * std::abs(expected));
  EXPECT_GT(expected, 0.0);
  const FilmLoad g = film.evaluate(Pose{-x, 0.0}, Pose{}, U, 0.0, false);
  EXPECT_NEAR(g.friction_moment_N_m, -f.friction_moment_N_m, 1e-9 * std::abs(expected));
  // Boundary power and the Archard integrand belong together: P_bdy = f * int p_c |U|.
  const FilmLoad contact = film.evaluate(Pose{2.2e-6, 1e-4}, Pose{}, U, 0.0, false);
  ASSERT_GT(contact.contact_work_rate_N_m_s, 0.0);
  EXPECT_NEAR(contact.power_bdy_W, o.surface.boundary_friction * contact.contact_work_rate_N_m_s,
              1e-12 * contact.power_bdy_W);
}

// Outside the bore (PistonFilm::set_uncovered_length) there is no film: the
// nodes below the edge are at p = 0, carry no contact, and the loads differ;
// back in the bore the loads are bit-identical to a film never outside it.
TEST(PistonFilm, OutsideTheBoreNoFilmAndBackInChangesNothing) {
  PistonModelOptions o;
  PistonFilm film(o, MeshOptions{17, 11, 0}), fresh(o, MeshOptions{17, 11, 0});
  const Pose q{1.9e-6, -1.2e-4}, v{2e-4, -0.03};
  const FilmLoad in_bore = fresh.evaluate(q, v, 2.5, 4e5, true);
  film.set_uncovered_length(2.5e-3);
  EXPECT_EQ(film.uncovered_length_m(), 2.5e-3);
  const FilmLoad out = film.evaluate(q, v, 2.5, 4e5, true);
  ASSERT_TRUE(out.ok);
  const PistonMesh& m = film.mesh();
  int outside = 0;
  for (int k = 0; k < m.node_count(); ++k) {
    if (m.node_xi()[static_cast<size_t>(k)] >= 2.5e-3) continue;
    ++outside;
    EXPECT_EQ(film.reynolds().pressure()[k], 0.0) << "node " << k;
    EXPECT_EQ(film.contact_pressures()[k], 0.0) << "node " << k;
    EXPECT_EQ(film.pressure_weights()(k, 0), 0.0) << "node " << k;
  }
  EXPECT_GT(outside, 0);
  EXPECT_GT(std::abs(in_bore.contact_force_N), 1.0);
  EXPECT_NE(out.contact_force_N, in_bore.contact_force_N);
  EXPECT_NE(out.friction_hyd_N, in_bore.friction_hyd_N);
  EXPECT_GE(out.min_film_xi_m, 2.5e-3 - 0.44e-3);  // at most the cut cell's node
  film.set_uncovered_length(0.0);
  const FilmLoad back = film.evaluate(q, v, 2.5, 4e5, true);
  EXPECT_EQ(back.load, in_bore.load);
  EXPECT_EQ(back.d_pose, in_bore.d_pose);
  EXPECT_EQ(back.d_rate, in_bore.d_rate);
  EXPECT_EQ(back.power_hyd_W, in_bore.power_hyd_W);
  EXPECT_EQ(back.min_film_m, in_bore.min_film_m);
}

}  // namespace
}  // namespace pistonopt
