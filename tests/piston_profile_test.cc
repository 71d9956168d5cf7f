// The piston profile (ProfileOptions, docs/model.md "Piston profile"): a taper
// on a centred piston is the inclined slider pad (analytic pressure, second
// order in the mesh); the films at the corners and at every node are the
// geometry worked by hand; the keys reach the options and change the cycle.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "app/config.h"
#include "model/piston_film.h"
#include "model/piston_simulation.h"

namespace pistonopt {
namespace {

constexpr double kPi = std::numbers::pi;

// A centred piston without groove, one patch round the whole circumference:
// with a taper only, the film h = c + taper xi / L is the same at every angle,
// so the pressure is that of the infinitely wide inclined pad (inlet the head
// end, the thicker one, for U > 0), 0 at both ends.
double taper_pad_error(int axial_nodes) {
  const double c = 5.02e-6, taper = 4.98e-6, mu = 1e-3, U = 10.0;
  PistonModelOptions o;
  o.piston.clearance_m = c;
  o.profile.taper_m = taper;
  o.groove.enabled = false;
  o.model.patches = PatchLayout::single_patch;
  o.model.cavitation = CavitationModel::half_sommerfeld;
  o.lubricant.viscosity_Pa_s = mu;
  o.numerics.film_floor_fraction = 1e-9;  // h_eff = h to 1e-18 relative
  PistonFilm film(o, MeshOptions{axial_nodes, 5, 0});
  const FilmLoad& load = film.evaluate(Pose{}, Pose{}, U, 0.0, false);
  EXPECT_TRUE(load.ok);
  const PistonMesh& m = film.mesh();
  const double B = o.piston.length_m, h0 = c, H1 = (c + taper) / c;
  double err = 0.0, peak = 0.0;
  for (int k = 0; k < m.node_count(); ++k) {
    const double xi = m.node_xi()[static_cast<size_t>(k)];
    EXPECT_NEAR(film.films()[k], c + taper * xi / B, 1e-18) << "node " << k;
    const double X = (B - xi) / B;  // from the inlet
    const double H = H1 - (H1 - 1.0) * X;
    const double exact =
        6.0 * mu * U * B / (h0 * h0) * (H1 - 1.0) * X * (1.0 - X) / ((H1 + 1.0) * H * H);
    err = std::max(err, std::abs(film.reynolds().pressure()[k] - exact));
    peak = std::max(peak, exact);
  }
  return err / peak;
}

TEST(PistonProfile, ATaperOnACentredPistonIsTheInclinedPad) {
  EXPECT_LT(taper_pad_error(33), 0.005) << "error relative to the peak pressure, 33 axial nodes";
}

TEST(PistonProfile, TheTaperedPadConvergesAtSecondOrder) {
  double previous = taper_pad_error(17);
  for (int n : {33, 65}) {
    const double error = taper_pad_error(n);
    const double order = std::log2(previous / error);
    EXPECT_GT(order, 1.9) << n << " nodes";
    EXPECT_LT(order, 2.2) << n << " nodes";
    previous = error;
  }
}

// Taper 1.5 um, a barrel of 2 um crowned 6 mm from the skirt end, ovality 1 um.
PistonModelOptions profiled() {
  PistonModelOptions o;
  o.profile.taper_m = 1.5e-6;
  o.profile.barrel_m = 2e-6;
  o.profile.barrel_from_skirt_m = 6e-3;
  o.profile.ovality_m = 1e-6;
  return o;
}

TEST(PistonProfile, TheFilmsAtTheCornersAreTheGeometryByHand) {
  const PistonModelOptions o = profiled();
  PistonFilm film(o, MeshOptions{17, 11, 0});
  const double c = o.piston.clearance_m, L = o.piston.length_m, xi_cm = o.piston.cm_from_skirt_m;
  const Pose q{0.8e-6, -1.2e-4};
  const double x_skirt = q.x_cm_m - xi_cm * q.tilt_rad;       // lateral position of the skirt end
  const double x_head = q.x_cm_m + (L - xi_cm) * q.tilt_rad;  // and of the head end
  // Skirt end: no taper, the whole barrel ((0 - 6) / 6)^2 = 1; head end: the
  // whole taper and barrel ((L - 6) / (L - 6))^2 = 1. Thrust and anti-thrust
  // sides: no ovality (sin 0 = sin pi = 0).
  EXPECT_NEAR(film.film(q, 0.0, 0.0), c + 2e-6 - x_skirt, 1e-15);
  EXPECT_NEAR(film.film(q, 0.0, kPi), c + 2e-6 + x_skirt, 1e-15);
  EXPECT_NEAR(film.film(q, L, 0.0), c + 1.5e-6 + 2e-6 - x_head, 1e-15);
  EXPECT_NEAR(film.film(q, L, kPi), c + 1.5e-6 + 2e-6 + x_head, 1e-15);
  // On the crown at 90 deg: only the ovality, and no lateral term.
  EXPECT_NEAR(film.film(q, 6e-3, 0.5 * kPi), c + 1.5e-6 * 6e-3 / L + 1e-6, 1e-15);
  // Half way from the crown to the head end at 45 deg: a quarter of the barrel,
  // half of the ovality.
  const double xi = 0.5 * (6e-3 + L), x = q.x_cm_m + (xi - xi_cm) * q.tilt_rad;
  EXPECT_NEAR(film.film(q, xi, 0.25 * kPi),
              c + 1.5e-6 * xi / L + 0.25 * 2e-6 + 0.5 * 1e-6 - x * std::cos(0.25 * kPi), 1e-15);
}

TEST(PistonProfile, EveryNodeCarriesTheProfiledFilm) {
  const PistonModelOptions o = profiled();
  PistonFilm film(o, MeshOptions{17, 11, 0});
  const Pose q{-0.5e-6, 0.9e-4};
  film.evaluate(q, Pose{}, 2.0, 1e5, false);
  const PistonMesh& m = film.mesh();
  for (int k = 0; k < m.node_count(); ++k) {
    const auto ks = static_cast<size_t>(k);
    const double theta = std::acos(m.cos_theta()[ks]);
    EXPECT_NEAR(film.films()[k], film.film(q, m.node_xi()[ks], theta), 1e-18) << "node " << k;
  }
}

TEST(PistonProfile, TheKeysReachTheOptionsAndATaperChangesTheCycle) {
  const std::string base = PISTONOPT_SOURCE_DIR "/configs/base.toml";
  const std::vector<std::string> coarse = {
      "numerics.axial_nodes = 9", "numerics.circumferential_nodes = 5", "numerics.step_deg = 2"};
  std::vector<std::string> sets = coarse;
  for (const char* s : {"profile.taper_um = 1.5", "profile.barrel_um = 2",
                        "profile.barrel_from_skirt_mm = 6", "profile.ovality_um = 1"}) {
    sets.emplace_back(s);
  }
  const PistonModelOptions o = load_config(base, sets);
  EXPECT_DOUBLE_EQ(o.profile.taper_m, 1.5e-6);
  EXPECT_DOUBLE_EQ(o.profile.barrel_m, 2e-6);
  EXPECT_DOUBLE_EQ(o.profile.barrel_from_skirt_m, 6e-3);
  EXPECT_DOUBLE_EQ(o.profile.ovality_m, 1e-6);

  std::vector<std::string> tapered = coarse;
  tapered.emplace_back("profile.taper_um = 1.5");
  const SimulationResult plain = simulate(load_config(base, coarse));
  const SimulationResult taper = simulate(load_config(base, tapered));
  ASSERT_TRUE(plain.summary.converged() && taper.summary.converged());
  // A head end opened by 1.5 um (half the clearance) carries less shear.
  EXPECT_LT(taper.summary.power_total_W, 0.95 * plain.summary.power_total_W);
  EXPECT_GT(taper.summary.head_land_flow_m3_per_s, plain.summary.head_land_flow_m3_per_s);
}

}  // namespace
}  // namespace pistonopt
