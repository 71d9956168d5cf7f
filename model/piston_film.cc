#include "model/piston_film.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include "model/lane_pairs.h"

namespace pistonopt {
namespace {

// The land integrals of evaluate() node by node: two nodes per step in the
// lanes of an SSE2 register (model/lane_pairs.h), the odd node last in scalar
// form. Lane sums reassociate the integrals (round-off only).
using lanes::load;
using lanes::Pair;
double abs_of(double x) { return std::abs(x); }
Pair abs_of(const Pair& x) { return x.abs(); }

struct LandInputs {
  const double *area2, *arm, *d0, *d1, *p, *pc, *dpc, *he, *hed;
  const double *phif, *phifd;   // average model
  const double *tau_p, *dmf_p;  // Poiseuille shear
  double minus_mu_U, minus_f_sgnU;
};

// Sums over the land nodes, a = both halves' area: the film and contact loads
// (F, M), dG_c/d(x_cm, phi) (symmetric), int p_c dA, the friction moment and its
// derivative, the hydrodynamic friction force and int |tau_h| dA.
template <class T>
struct LandSums {
  T gh0, gh1, gc0, gc1, dgc00, dgc01, dgc11, pc, mf, dmf0, dmf1, fh, tau_abs;
  // Every sum once, for the start and the lane reduction.
  static constexpr std::array<T LandSums::*, 13> kFields = {
      &LandSums::gh0,   &LandSums::gh1,   &LandSums::gc0,    &LandSums::gc1, &LandSums::dgc00,
      &LandSums::dgc01, &LandSums::dgc11, &LandSums::pc,     &LandSums::mf,  &LandSums::dmf0,
      &LandSums::dmf1,  &LandSums::fh,    &LandSums::tau_abs};
  explicit LandSums(const T& zero) {
    for (T LandSums::*f : kFields) this->*f = zero;
  }
};

template <class T, bool kStandard, bool kPoiseuille>
void add_land_node(const LandInputs& in, int k, LandSums<T>& s) {
  const T a = load<T>(in.area2, k), d0 = load<T>(in.d0, k), d1 = load<T>(in.d1, k);
  const T pa = a * load<T>(in.p, k), pca = a * load<T>(in.pc, k), dpca = a * load<T>(in.dpc, k);
  s.gh0 += pa * d0;
  s.gh1 += pa * d1;
  s.gc0 += pca * d0;
  s.gc1 += pca * d1;
  s.dgc00 += dpca * d0 * d0;
  s.dgc01 += dpca * d0 * d1;
  s.dgc11 += dpca * d1 * d1;
  s.pc += pca;
  const T he = load<T>(in.he, k), hed = load<T>(in.hed, k);
  T tau_h, dtau_h;
  if constexpr (kStandard) {
    // phi_f = 1, dphi_f/dh = 0: the general expressions without the zero term.
    tau_h = in.minus_mu_U / he;
    dtau_h = in.minus_mu_U * (0.0 - hed / (he * he));
  } else {
    const T phif = load<T>(in.phif, k), phifd = load<T>(in.phifd, k);
    tau_h = in.minus_mu_U * phif / he;
    dtau_h = in.minus_mu_U * (phifd * hed / he - phif * hed / (he * he));
  }
  // Boundary friction tau_b = -f p_c sign(U), in the moment only (its force and
  // power follow from int p_c dA).
  const T arm_a = load<T>(in.arm, k) * a;
  s.mf += arm_a * (tau_h + in.minus_f_sgnU * load<T>(in.pc, k));
  const T dmf = arm_a * (dtau_h + in.minus_f_sgnU * load<T>(in.dpc, k));
  s.dmf0 += dmf * d0;
  s.dmf1 += dmf * d1;
  if constexpr (kPoiseuille) {
    const T tau_p = load<T>(in.tau_p, k), dmf_p = load<T>(in.dmf_p, k);
    s.mf += arm_a * tau_p;
    s.dmf0 += dmf_p * d0;
    s.dmf1 += dmf_p * d1;
    tau_h += tau_p;
  }
  s.fh += tau_h * a;
  s.tau_abs += abs_of(tau_h) * a;
}

template <bool kStandard, bool kPoiseuille>
LandSums<double> land_sums(const LandInputs& in, int n) {
  LandSums<Pair> pairs(Pair::Zero());
  int k = 0;
  for (; k + 2 <= n; k += 2) add_land_node<Pair, kStandard, kPoiseuille>(in, k, pairs);
  LandSums<double> s(0.0);
  for (std::size_t i = 0; i < LandSums<double>::kFields.size(); ++i) {
    s.*LandSums<double>::kFields[i] = (pairs.*LandSums<Pair>::kFields[i]).sum();
  }
  for (; k < n; ++k) add_land_node<double, kStandard, kPoiseuille>(in, k, s);
  return s;
}

}  // namespace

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
  ro.film_floor_m = options.numerics.film_floor_fraction * running_clearance_m(options);
  ro.linear_solver = options.numerics.linear_solver;
  reynolds_ = std::make_unique<ReynoldsSolver>(*mesh_, factors_, ro);
  const int n = mesh_->node_count();
  if (options.model.cavitation == CavitationModel::mass_conserving) {
    jfo_ = std::make_unique<MassConservingReynolds>(*mesh_, factors_, ro);
    fraction_now_.setOnes(n);
    fraction_prev_.setOnes(n);
    content_now_.setZero(n);
    content_prev_.setZero(n);
    history_.setZero(n);
    content_area2_.setZero(n);
    for (int k = 0; k < n; ++k) {
      const auto ks = static_cast<size_t>(k);
      if (!mesh_->is_dirichlet()[ks]) content_area2_[k] = 2.0 * mesh_->land_area()[ks];
    }
  }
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
  land_area2_.resize(n);
  arm_.resize(n);
  for (int k = 0; k < n; ++k) {
    const auto ks = static_cast<size_t>(k);
    land_area2_[k] = 2.0 * mesh_->land_area()[ks];
    arm_[k] = -mesh_->radius_m() * mesh_->cos_theta()[ks];
    if (mesh_->groove_area()[ks] > 0.0) groove_nodes_.push_back(k);
  }
  shear_factor_.setOnes(n);
  shear_factor_d_.setZero(n);
  tau_p_.setZero(n);
  dmf_p_.setZero(n);
  poiseuille_coef_.setZero(n);
  refresh_pressure_weights();
  full_land_area2_ = land_area2_;
  full_groove_area2_.resize(n);
  for (int k = 0; k < n; ++k)
    full_groove_area2_[k] = 2.0 * mesh_->groove_area()[static_cast<size_t>(k)];
  groove_area2_ = full_groove_area2_;
  vented_.assign(static_cast<size_t>(n), 0);
  functional_.setZero(2, 4);
  centred_film_.resize(n);
  for (int k = 0; k < n; ++k) {
    const auto ks = static_cast<size_t>(k);
    // theta from cos(theta): the relief depends on sin^2 only.
    const double cos_theta = mesh_->cos_theta()[ks];
    centred_film_[k] =
        centred_film_m(options_, mesh_->node_xi()[ks], std::acos(std::clamp(cos_theta, -1.0, 1.0)));
  }
  h_.setZero(n);
  hdot_.setZero(n);
  pc_.setZero(n);
  dpc_.setZero(n);
}

void PistonFilm::set_uncovered_length(double uncovered_m) {
  const PistonMesh& m = *mesh_;
  const double edge = std::clamp(uncovered_m, 0.0, m.length_m());
  if (edge == uncovered_m_) return;
  uncovered_m_ = edge;
  const int nx = m.axial_count();
  const auto& xi = m.xi();
  // The covered share of [lo, hi]: the part above the edge.
  const auto covered = [edge](double lo, double hi) {
    if (!(hi > lo)) return 1.0;
    return std::clamp((hi - edge) / (hi - lo), 0.0, 1.0);
  };
  for (int p = 0; p < static_cast<int>(m.patches().size()); ++p) {
    for (int i = 0; i < nx; ++i) {
      const auto is = static_cast<size_t>(i);
      const double lo = i > 0 ? 0.5 * (xi[is - 1] + xi[is]) : 0.0;
      const double hi = i + 1 < nx ? 0.5 * (xi[is] + xi[is + 1]) : m.length_m();
      // The control volume's land and groove parts (a groove edge node has both).
      double land_lo = lo, land_hi = hi, groove_lo = xi[is], groove_hi = xi[is];
      if (m.has_groove() && i == m.groove_low_index()) {
        land_hi = xi[is];
        groove_hi = hi;
      } else if (m.has_groove() && i == m.groove_high_index()) {
        land_lo = xi[is];
        groove_lo = lo;
      }
      const double land_share = covered(land_lo, land_hi);
      const double groove_share = covered(groove_lo, groove_hi);
      const bool outside = xi[is] < edge;
      for (int j = 0; j < m.patches()[static_cast<size_t>(p)].n_theta; ++j) {
        const int k = m.node(p, i, j);
        land_area2_[k] = land_share * full_land_area2_[k];  // 1 x area is the area exactly
        groove_area2_[k] = groove_share * full_groove_area2_[k];
        vented_[static_cast<size_t>(k)] = outside ? 1 : 0;
      }
    }
  }
  refresh_pressure_weights();
  reynolds_->set_vented(vented_);
  if (jfo_) jfo_->set_vented(vented_);
  jacobian_ready_ = false;
}

void PistonFilm::refresh_pressure_weights() {
  pressure_weights_.resize(land_area2_.size(), 2);
  pressure_weights_.col(0) = land_area2_.cwiseProduct(direction_.col(0));
  pressure_weights_.col(1) = land_area2_.cwiseProduct(direction_.col(1));
  weights_ = pressure_weights_;
}

const Eigen::VectorXd& PistonFilm::effective_films() const {
  return jfo_ ? jfo_->effective_films() : reynolds_->effective_films();
}

double PistonFilm::film(const Pose& q, double xi, double theta) const {
  const double x = q.x_cm_m + (xi - options_.piston.cm_from_skirt_m) * q.tilt_rad;
  return centred_film_m(options_, xi, theta) - x * std::cos(theta);
}

const FilmLoad& PistonFilm::evaluate(const Pose& q, const Pose& rate, double U, double p_head,
                                     bool jacobian) {
  const PistonMesh& m = *mesh_;
  const int n = m.node_count();
  const double mu = options_.lubricant.viscosity_Pa_s;
  const double f = options_.surface.boundary_friction;
  const double R = m.radius_m();
  const double depth = m.groove_depth_m();
  const double sgnU = U > 0.0 ? 1.0 : (U < 0.0 ? -1.0 : 0.0);
  const auto d0 = direction_.col(0).array(), d1 = direction_.col(1).array();
  h_.array() = centred_film_.array() + d0 * q.x_cm_m + d1 * q.tilt_rad;
  hdot_.array() = d0 * rate.x_cm_m + d1 * rate.tilt_rad;
  FilmLoad& out = load_;
  out = FilmLoad{};
  sliding_velocity_m_s_ = U;
  if (jfo_) {
    out.ok = jfo_->solve(h_, U, p_head, kappa_, history_);
    const BoundaryFlows flows = jfo_->boundary_flows();
    out.oil_in_m3_s = 2.0 * flows.in_m3_s;
    out.oil_out_m3_s = 2.0 * flows.out_m3_s;
  } else {
    out.ok = reynolds_->solve(h_, hdot_, U, p_head);
  }
  ++evaluations_;
  const Eigen::VectorXd& p = pressure();
  const Eigen::VectorXd& h_eff = effective_films();
  const Eigen::VectorXd& h_eff_d =
      jfo_ ? jfo_->effective_film_derivatives() : reynolds_->effective_film_derivatives();

  const auto& area = m.land_area();
  // Contact pressure first, in a pass of its own: its table lookups are calls
  // in the deep-overlap range. The passes with factor calls follow (average
  // model, Poiseuille shear), then the land integrals without branches or calls
  // (a node without land area has p_c = 0 and the factors' neutral values, so
  // it adds exact zeros).
  double min_h = std::numeric_limits<double>::infinity();
  int min_k = 0;
  for (int k = 0; k < n; ++k) {
    if (!(area[static_cast<size_t>(k)] > 0.0)) continue;
    if (!(land_area2_[k] > 0.0)) {  // outside the bore: no film, no contact
      pc_[k] = 0.0;
      dpc_[k] = 0.0;
      continue;
    }
    if (h_[k] < min_h) {
      min_h = h_[k];
      min_k = k;
    }
    const auto pcv = contact_.evaluate(h_[k]);
    pc_[k] = pcv.pressure_Pa;
    dpc_[k] = pcv.derivative_Pa_per_m;
  }
  const bool poiseuille = options_.model.poiseuille_shear;
  const bool standard = factors_.model() == ReynoldsModel::standard;
  if (!standard) {
    for (int k = 0; k < n; ++k) {
      if (!(area[static_cast<size_t>(k)] > 0.0)) continue;
      const FactorValue phif = factors_.shear_sliding(h_eff[k]);
      shear_factor_[k] = phif.value;
      shear_factor_d_[k] = phif.derivative;
    }
  }
  if (poiseuille) {
    for (int k = 0; k < n; ++k) {
      if (!(area[static_cast<size_t>(k)] > 0.0)) continue;
      // Poiseuille part -phi_fp (h/2) dp/dxi of the shear on the piston.
      const Gradient& gr = gradient_[static_cast<size_t>(k)];
      double grad = gr.w_self * p[k];
      if (gr.lo >= 0) grad += gr.w_lo * p[gr.lo];
      if (gr.hi >= 0) grad += gr.w_hi * p[gr.hi];
      const double he = h_eff[k];
      const FactorValue fp = factors_.shear_pressure(he);
      tau_p_[k] = -fp.value * 0.5 * he * grad;
      const double dtau = -(fp.derivative * 0.5 * he + 0.5 * fp.value) * h_eff_d[k] * grad;
      const double arm_a = arm_[k] * land_area2_[k];
      dmf_p_[k] = arm_a * dtau;
      poiseuille_coef_[k] = arm_a * (-fp.value * 0.5 * he);
    }
  }
  const LandInputs in{land_area2_.data(),
                      arm_.data(),
                      direction_.col(0).data(),
                      direction_.col(1).data(),
                      p.data(),
                      pc_.data(),
                      dpc_.data(),
                      h_eff.data(),
                      h_eff_d.data(),
                      shear_factor_.data(),
                      shear_factor_d_.data(),
                      tau_p_.data(),
                      dmf_p_.data(),
                      -mu * U,
                      -f * sgnU};
  LandSums<double> sums =
      standard ? (poiseuille ? land_sums<true, true>(in, n) : land_sums<true, false>(in, n))
               : (poiseuille ? land_sums<false, true>(in, n) : land_sums<false, false>(in, n));
  // The groove: Couette shear over film plus depth.
  for (int k : groove_nodes_) {
    const double ag = groove_area2_[k];
    const double he = h_eff[k] + depth;
    const double tau = -mu * U / he;
    sums.mf += arm_[k] * tau * ag;
    const double dmf = arm_[k] * (mu * U * h_eff_d[k] / (he * he)) * ag;
    sums.dmf0 += dmf * direction_(k, 0);
    sums.dmf1 += dmf * direction_(k, 1);
    sums.fh += tau * ag;
    sums.tau_abs += std::abs(tau) * ag;
  }
  const Eigen::Vector2d g_h(sums.gh0, sums.gh1), g_c(sums.gc0, sums.gc1);
  out.film_force_N = g_h[0];
  out.film_moment_N_m = g_h[1];
  out.contact_force_N = g_c[0];
  out.contact_moment_N_m = g_c[1];
  out.friction_moment_N_m = sums.mf;
  out.friction_hyd_N = sums.fh;
  out.friction_bdy_N = -f * sgnU * sums.pc;
  out.power_hyd_W = std::abs(U) * sums.tau_abs;
  out.power_bdy_W = f * std::abs(U) * sums.pc;
  out.contact_work_rate_N_m_s = std::abs(U) * sums.pc;
  out.load = g_h + g_c + Eigen::Vector2d(0.0, sums.mf);
  out.min_film_m = min_h;
  out.min_film_xi_m = m.node_xi()[static_cast<size_t>(min_k)];
  out.min_film_theta_rad = m.theta()[static_cast<size_t>(min_k)];

  // Head-land flow across the section between axial nodes s and s+1.
  if (jfo_) {
    out.head_land_flow_m3_s = -2.0 * jfo_->axial_flow(m.flow_section_index());
  } else {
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

  dgc_ << sums.dgc00, sums.dgc01, sums.dgc01, sums.dgc11;
  dmf_dq_ = Eigen::Vector2d(sums.dmf0, sums.dmf1);
  jacobian_ready_ = false;
  if (jacobian) add_jacobian();
  return out;
}

void PistonFilm::axial_shear_stresses(Eigen::VectorXd& land_Pa, Eigen::VectorXd& groove_Pa) const {
  const int n = mesh_->node_count();
  const double minus_mu_U = -options_.lubricant.viscosity_Pa_s * sliding_velocity_m_s_;
  const bool poiseuille = options_.model.poiseuille_shear;
  const Eigen::VectorXd& h_eff = effective_films();
  land_Pa.resize(n);
  groove_Pa.resize(n);
  for (int k = 0; k < n; ++k) {
    land_Pa[k] = 0.0;
    if (land_area2_[k] > 0.0) {
      land_Pa[k] = minus_mu_U * shear_factor_[k] / h_eff[k] + (poiseuille ? tau_p_[k] : 0.0);
    }
    groove_Pa[k] = groove_area2_[k] > 0.0 ? minus_mu_U / (h_eff[k] + mesh_->groove_depth_m()) : 0.0;
  }
}

const Eigen::VectorXd& PistonFilm::system_pressure_change(const Pose& dq, const Pose& drate) {
  change_dh_ = direction_.col(0) * dq.x_cm_m + direction_.col(1) * dq.tilt_rad;
  change_dhdot_ = direction_.col(0) * drate.x_cm_m + direction_.col(1) * drate.tilt_rad;
  reynolds_->system_change(change_dh_, change_dhdot_, change_dp_);
  return change_dp_;
}

const FilmLoad& PistonFilm::add_jacobian() {
  if (jacobian_ready_) return load_;
  // Functionals of dp: the film force and moment, plus the Poiseuille friction
  // moment through dp/dxi (its nodal weights spread over the gradient stencil).
  if (options_.model.poiseuille_shear) {
    const PistonMesh& m = *mesh_;
    const int n = m.node_count();
    const auto& area = m.land_area();
    weights_ = pressure_weights_;
    for (int k = 0; k < n; ++k) {
      const double weight = poiseuille_coef_[k];
      if (weight == 0.0 || !(area[static_cast<size_t>(k)] > 0.0)) continue;
      const Gradient& gr = gradient_[static_cast<size_t>(k)];
      weights_(k, 1) += weight * gr.w_self;
      if (gr.lo >= 0) weights_(gr.lo, 1) += weight * gr.w_lo;
      if (gr.hi >= 0) weights_(gr.hi, 1) += weight * gr.w_hi;
    }
  }
  if (jfo_) {
    jfo_->derivative_functionals(weights_, direction_, direction_, functional_);
  } else {
    reynolds_->derivative_functionals(weights_, direction_, direction_, functional_);
  }
  Eigen::Matrix2d gq = functional_.leftCols<2>(), gv = functional_.rightCols<2>();
  gq += dgc_;
  gq.row(1) += dmf_dq_.transpose();
  load_.d_pose = gq;
  load_.d_rate = gv;
  jacobian_ready_ = true;
  ++jacobians_;
  return load_;
}

const Eigen::VectorXd& PistonFilm::pressure() const {
  return jfo_ ? jfo_->pressure() : reynolds_->pressure();
}

const Eigen::VectorXd& PistonFilm::complementarity_margin() const {
  return jfo_ ? jfo_->complementarity_margin() : reynolds_->complementarity_margin();
}

void PistonFilm::set_time_step(const double* c, double dt_s) {
  if (!jfo_) return;
  kappa_ = c[0] / dt_s;
  history_ = (c[1] * content_now_ + c[2] * content_prev_) / dt_s;
}

void PistonFilm::commit_step() {
  if (!jfo_) return;
  content_prev_.swap(content_now_);
  fraction_prev_.swap(fraction_now_);
  content_now_ = jfo_->content();
  fraction_now_ = jfo_->film_fraction();
}

void PistonFilm::set_fractions(const Eigen::VectorXd& previous, const Eigen::VectorXd& current) {
  if (!jfo_) return;
  fraction_prev_ = previous;
  fraction_now_ = current;
}

PistonFilm::CommittedHistory PistonFilm::committed_history() const {
  return {content_prev_, content_now_, fraction_prev_, fraction_now_};
}

void PistonFilm::restore(const CommittedHistory& history) {
  if (!jfo_) return;
  content_prev_ = history.content_prev;
  content_now_ = history.content_now;
  fraction_prev_ = history.fraction_prev;
  fraction_now_ = history.fraction_now;
}

void PistonFilm::forget_substeps(const CommittedHistory& before) {
  if (!jfo_) return;
  content_prev_ = before.content_now;
  fraction_prev_ = before.fraction_now;
}

void PistonFilm::start_contents(const Pose& q_prev, const Pose& q) {
  if (!jfo_) return;
  const auto d0 = direction_.col(0).array(), d1 = direction_.col(1).array();
  const Eigen::VectorXd h_prev = centred_film_.array() + d0 * q_prev.x_cm_m + d1 * q_prev.tilt_rad;
  const Eigen::VectorXd h_now = centred_film_.array() + d0 * q.x_cm_m + d1 * q.tilt_rad;
  content_prev_ = fraction_prev_.cwiseProduct(jfo_->content_films(h_prev));
  content_now_ = fraction_now_.cwiseProduct(jfo_->content_films(h_now));
}

}  // namespace pistonopt
