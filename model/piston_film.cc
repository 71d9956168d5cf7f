#include "model/piston_film.h"

#include <cmath>
#include <limits>

namespace pistonopt {

PistonFilm::PistonFilm(const PistonModelOptions& options, const MeshOptions& mesh_options)
    : options_(options),
      mesh_(std::make_unique<PistonMesh>(options.piston, options.groove, options.model,
                                         mesh_options)),
      factors_(options.model.reynolds, options.surface),
      contact_(AsperityOptions{options.surface.roughness_m, options.surface.sigma_eta_beta,
                               options.surface.sigma_over_beta,
                               options.surface.composite_modulus_Pa}) {
  ReynoldsOptions ro;
  ro.cavitation = options.model.cavitation;
  ro.viscosity_Pa_s = options.lubricant.viscosity_Pa_s;
  ro.film_floor_m = options.numerics.film_floor_fraction * options.piston.clearance_m;
  ro.linear_solver = options.numerics.linear_solver;
  reynolds_ = std::make_unique<ReynoldsSolver>(*mesh_, factors_, ro);
  const int n = mesh_->node_count();
  direction_.resize(n, 2);
  const double xi_cm = options.piston.cm_from_skirt_m;
  for (int k = 0; k < n; ++k) {
    const double c = mesh_->cos_theta()[static_cast<size_t>(k)];
    direction_(k, 0) = -c;
    direction_(k, 1) = -(mesh_->node_xi()[static_cast<size_t>(k)] - xi_cm) * c;
  }
  // Axial pressure gradient at each node from the land faces next to it:
  // second-order central on the non-uniform grid where both faces are on the
  // land, one-sided at the ends and at the groove edges.
  gradient_.assign(static_cast<size_t>(n), {});
  const int nx = mesh_->axial_count();
  const auto& xi = mesh_->xi();
  auto land_face = [&](int i) {  // face (i, i+1) lies on a land
    return !(mesh_->has_groove() && i == mesh_->groove_low_index());
  };
  for (int p = 0; p < static_cast<int>(mesh_->patches().size()); ++p) {
    for (int i = 0; i < nx; ++i) {
      const bool lo = i > 0 && land_face(i - 1), hi = i + 1 < nx && land_face(i);
      const double dm = lo ? xi[static_cast<size_t>(i)] - xi[static_cast<size_t>(i - 1)] : 0.0;
      const double dp = hi ? xi[static_cast<size_t>(i + 1)] - xi[static_cast<size_t>(i)] : 0.0;
      for (int j = 0; j < mesh_->patches()[static_cast<size_t>(p)].n_theta; ++j) {
        Gradient& g = gradient_[static_cast<size_t>(mesh_->node(p, i, j))];
        g.lo = lo ? mesh_->node(p, i - 1, j) : -1;
        g.hi = hi ? mesh_->node(p, i + 1, j) : -1;
        if (lo && hi) {
          // (dm g+ + dp g-) / (dm + dp), g+ = (p_hi - p) / dp, g- = (p - p_lo) / dm.
          g.w_hi = dm / (dp * (dm + dp));
          g.w_lo = -dp / (dm * (dm + dp));
          g.w_self = -(g.w_hi + g.w_lo);
        } else if (hi) {
          g.w_hi = 1.0 / dp;
          g.w_self = -1.0 / dp;
        } else if (lo) {
          g.w_lo = -1.0 / dm;
          g.w_self = 1.0 / dm;
        }
      }
    }
  }
  poiseuille_coef_.setZero(n);
  weights_.setZero(n, 2);
  functional_.setZero(2, 4);
  h_.setZero(n);
  hdot_.setZero(n);
  pc_.setZero(n);
  dpc_.setZero(n);
}

double PistonFilm::film(const Pose& q, double xi, double theta) const {
  const double x = q.x_cm_m + (xi - options_.piston.cm_from_skirt_m) * q.tilt_rad;
  return options_.piston.clearance_m - x * std::cos(theta);
}

const FilmLoad& PistonFilm::evaluate(const Pose& q, const Pose& rate, double U, double p_head,
                                     bool jacobian) {
  const PistonMesh& m = *mesh_;
  const int n = m.node_count();
  const double c = options_.piston.clearance_m;
  const double mu = options_.lubricant.viscosity_Pa_s;
  const double f = options_.surface.boundary_friction;
  const double R = m.radius_m();
  const double depth = m.groove_depth_m();
  const double sgnU = U > 0.0 ? 1.0 : (U < 0.0 ? -1.0 : 0.0);
  for (int k = 0; k < n; ++k) {
    h_[k] = c + direction_(k, 0) * q.x_cm_m + direction_(k, 1) * q.tilt_rad;
    hdot_[k] = direction_(k, 0) * rate.x_cm_m + direction_(k, 1) * rate.tilt_rad;
  }
  FilmLoad& out = load_;
  out = FilmLoad{};
  out.ok = reynolds_->solve(h_, hdot_, U, p_head);
  ++evaluations_;
  const Eigen::VectorXd& p = reynolds_->pressure();
  const Eigen::VectorXd& h_eff = reynolds_->effective_films();
  const Eigen::VectorXd& h_eff_d = reynolds_->effective_film_derivatives();

  const auto& area = m.land_area();
  const auto& garea = m.groove_area();
  const auto& cs = m.cos_theta();
  // Contact pressure first, in a pass of its own: its table lookups are calls,
  // which would otherwise spill the accumulators below at every node.
  double min_h = std::numeric_limits<double>::infinity();
  int min_k = 0;
  for (int k = 0; k < n; ++k) {
    if (!(area[static_cast<size_t>(k)] > 0.0)) continue;
    if (h_[k] < min_h) {
      min_h = h_[k];
      min_k = k;
    }
    const auto pcv = contact_.evaluate(h_[k]);
    pc_[k] = pcv.pressure_Pa;
    dpc_[k] = pcv.derivative_Pa_per_m;
  }
  double gh0 = 0.0, gh1 = 0.0, gc0 = 0.0, gc1 = 0.0;          // (F, M) of the film and of contact
  double dgc00 = 0.0, dgc01 = 0.0, dgc10 = 0.0, dgc11 = 0.0;  // dG_c/d(x_cm, phi)
  double dmf0 = 0.0, dmf1 = 0.0;                              // dM_f/d(x_cm, phi)
  double mf = 0.0, fh = 0.0, fb = 0.0, ph = 0.0, pb = 0.0, wc = 0.0;
  const bool poiseuille = options_.model.poiseuille_shear;
  const bool standard = factors_.model() == ReynoldsModel::standard;
  const double minus_mu_U = -mu * U;
  for (int k = 0; k < n; ++k) {
    const auto ks = static_cast<size_t>(k);
    const double a = 2.0 * area[ks];  // both halves
    const double ag = 2.0 * garea[ks];
    const double d0 = direction_(k, 0), d1 = direction_(k, 1);
    const double arm = -R * cs[ks];  // lateral arm of an axial traction, sign of M_f
    if (a > 0.0) {
      const double pa = a * p[k], pca = a * pc_[k], dpca = a * dpc_[k];
      gh0 += pa * d0;
      gh1 += pa * d1;
      gc0 += pca * d0;
      gc1 += pca * d1;
      dgc00 += dpca * d0 * d0;
      dgc01 += dpca * d0 * d1;
      dgc10 += dpca * d1 * d0;
      dgc11 += dpca * d1 * d1;
      const double he = h_eff[k];
      const double hed = h_eff_d[k];
      double tau_h, dtau_h;
      if (standard) {
        // phi_f = 1, dphi_f/dh = 0: the general expressions below without the
        // zero term (same values).
        tau_h = minus_mu_U / he;
        dtau_h = minus_mu_U * (0.0 - hed / (he * he));
      } else {
        const FactorValue phif = factors_.shear_sliding(he);
        tau_h = minus_mu_U * phif.value / he;
        dtau_h = minus_mu_U * (phif.derivative * hed / he - phif.value * hed / (he * he));
      }
      const double tau_b = -f * pc_[k] * sgnU;
      const double dtau_b = -f * dpc_[k] * sgnU;
      mf += arm * (tau_h + tau_b) * a;
      const double dmf = arm * (dtau_h + dtau_b) * a;
      dmf0 += dmf * d0;
      dmf1 += dmf * d1;
      double tau_p = 0.0;
      if (poiseuille) {
        // Poiseuille part -phi_fp (h/2) dp/dxi of the shear on the piston.
        const Gradient& gr = gradient_[ks];
        double grad = gr.w_self * p[k];
        if (gr.lo >= 0) grad += gr.w_lo * p[gr.lo];
        if (gr.hi >= 0) grad += gr.w_hi * p[gr.hi];
        const FactorValue fp = factors_.shear_pressure(he);
        tau_p = -fp.value * 0.5 * he * grad;
        mf += arm * tau_p * a;
        const double dtau = -(fp.derivative * 0.5 * he + 0.5 * fp.value) * hed * grad;
        const double dmfp = arm * dtau * a;
        dmf0 += dmfp * d0;
        dmf1 += dmfp * d1;
        poiseuille_coef_[k] = arm * a * (-fp.value * 0.5 * he);
      }
      fh += (tau_h + tau_p) * a;
      fb += tau_b * a;
      ph += std::abs((tau_h + tau_p) * U) * a;
      pb += f * pc_[k] * std::abs(U) * a;
      wc += pc_[k] * std::abs(U) * a;
    }
    if (ag > 0.0) {
      const double he = h_eff[k] + depth;
      const double hed = h_eff_d[k];
      const double tau = minus_mu_U / he;
      mf += arm * tau * ag;
      const double dmf = arm * (mu * U * hed / (he * he)) * ag;
      dmf0 += dmf * d0;
      dmf1 += dmf * d1;
      fh += tau * ag;
      ph += std::abs(tau * U) * ag;
    }
  }
  const Eigen::Vector2d g_h(gh0, gh1), g_c(gc0, gc1);
  Eigen::Matrix2d dgc;
  dgc << dgc00, dgc01, dgc10, dgc11;
  const Eigen::Vector2d dmf_dq(dmf0, dmf1);
  out.film_force_N = g_h[0];
  out.film_moment_N_m = g_h[1];
  out.contact_force_N = g_c[0];
  out.contact_moment_N_m = g_c[1];
  out.friction_moment_N_m = mf;
  out.friction_hyd_N = fh;
  out.friction_bdy_N = fb;
  out.power_hyd_W = ph;
  out.power_bdy_W = pb;
  out.contact_work_rate_N_m_s = wc;
  out.load = g_h + g_c + Eigen::Vector2d(0.0, mf);
  out.min_film_m = min_h;
  out.min_film_xi_m = m.node_xi()[static_cast<size_t>(min_k)];
  out.min_film_theta_rad = m.theta()[static_cast<size_t>(min_k)];

  // Head-land flow across the section between axial nodes s and s+1.
  {
    const int s = m.flow_section_index();
    const double dxi = m.xi()[static_cast<size_t>(s + 1)] - m.xi()[static_cast<size_t>(s)];
    double q_xi = 0.0;
    for (int pi = 0; pi < static_cast<int>(m.patches().size()); ++pi) {
      const auto& patch = m.patches()[static_cast<size_t>(pi)];
      for (int j = 0; j < patch.n_theta; ++j) {
        const int a = m.node(pi, s, j), b = m.node(pi, s + 1, j);
        const double hf = 0.5 * (h_eff[a] + h_eff[b]);
        const double phi_xi = factors_.pressure_flow_xi(hf).value;
        const double hT = factors_.mean_gap(hf).value;
        const double shear = factors_.shear_flow(hf).value;  // sigma phi_s
        q_xi += (-phi_xi * hf * hf * hf / (12.0 * mu) * (p[b] - p[a]) / dxi - 0.5 * U * hT +
                 0.5 * U * shear) *
                R * m.theta_extent(pi, j);
      }
    }
    out.head_land_flow_m3_s = -2.0 * q_xi;
  }

  dgc_ = dgc;
  dmf_dq_ = dmf_dq;
  jacobian_ready_ = false;
  if (jacobian) add_jacobian();
  return out;
}

const FilmLoad& PistonFilm::add_jacobian() {
  if (jacobian_ready_) return load_;
  const PistonMesh& m = *mesh_;
  const int n = m.node_count();
  const auto& area = m.land_area();
  // Functionals of dp: the film force and moment, plus the Poiseuille friction
  // moment through dp/dxi (its nodal weights spread over the gradient stencil).
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * area[static_cast<size_t>(k)];
    weights_(k, 0) = a > 0.0 ? a * direction_(k, 0) : 0.0;
    weights_(k, 1) = a > 0.0 ? a * direction_(k, 1) : 0.0;
  }
  if (options_.model.poiseuille_shear) {
    for (int k = 0; k < n; ++k) {
      const double weight = poiseuille_coef_[k];
      if (weight == 0.0 || !(area[static_cast<size_t>(k)] > 0.0)) continue;
      const Gradient& gr = gradient_[static_cast<size_t>(k)];
      weights_(k, 1) += weight * gr.w_self;
      if (gr.lo >= 0) weights_(gr.lo, 1) += weight * gr.w_lo;
      if (gr.hi >= 0) weights_(gr.hi, 1) += weight * gr.w_hi;
    }
  }
  reynolds_->derivative_functionals(weights_, direction_, direction_, functional_);
  Eigen::Matrix2d gq = functional_.leftCols<2>(), gv = functional_.rightCols<2>();
  gq += dgc_;
  gq.row(1) += dmf_dq_.transpose();
  load_.d_pose = gq;
  load_.d_rate = gv;
  jacobian_ready_ = true;
  ++jacobians_;
  return load_;
}

}  // namespace pistonopt
