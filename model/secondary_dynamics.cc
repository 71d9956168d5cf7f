#include "model/secondary_dynamics.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace pistonopt {
namespace {

constexpr double kBdf2[3] = {1.5, -2.0, 0.5};
constexpr double kEuler[3] = {1.0, -1.0, 0.0};

Eigen::Vector2d seg(const DynamicsState& y, int k) { return y.segment<2>(2 * k); }

}  // namespace

CylinderPressure make_cylinder_pressure(const PistonModelOptions& options,
                                        const SliderCrank& crank) {
  if (options.pressure.source == PressureSource::table) {
    return CylinderPressure::from_csv(options.pressure.table_path, options.pressure.interpolation);
  }
  const double R = 0.5 * options.piston.diameter_m;
  return CylinderPressure::ideal_cycle(options.pressure.ideal, crank, std::numbers::pi * R * R);
}

SecondaryDynamics::SecondaryDynamics(const PistonModelOptions& options, const MeshOptions& mesh)
    : options_(options),
      crank_(options.crank),
      pressure_(make_cylinder_pressure(options, crank_)),
      film_(options, mesh) {
  steps_ = static_cast<int>(std::lround(2.0 * std::numbers::pi / options.numerics.step_rad));
  dt_ = 2.0 * std::numbers::pi / steps_ / options.crank.speed_rad_s;
  const double R = 0.5 * options.piston.diameter_m;
  const double area = std::numbers::pi * R * R;
  inputs_.resize(static_cast<size_t>(steps_));
  for (int k = 1; k <= steps_; ++k) {
    StepInput& in = inputs_[static_cast<size_t>(k - 1)];
    const double alpha = 2.0 * std::numbers::pi * k / steps_;
    in.crank = crank_.evaluate(alpha);
    in.p_cyl_Pa = pressure_.absolute_Pa(alpha);
    in.p_head_Pa = in.p_cyl_Pa - options.pressure.shell_Pa;
    in.pin_force_N =
        crank_.lateral_pin_force_N(in.crank, in.p_head_Pa * area, options.piston.mass_kg);
  }
  // Force scale of the residual: never below 1 % of the largest side force of
  // the cycle, so steps where F_pin crosses zero are not held to a vanishing
  // absolute tolerance.
  for (const StepInput& in : inputs_) {
    force_floor_N_ = std::max(force_floor_N_, 0.01 * std::abs(in.pin_force_N));
  }
  force_floor_N_ = std::max(force_floor_N_, 1e-6);
  if (options.model.inertia) {
    mass_(0, 0) = options.piston.mass_kg;
    mass_(1, 1) = options.piston.inertia_kg_m2;
  }
}

Eigen::Vector2d SecondaryDynamics::raw_residual(const StepInput& in, const Eigen::Vector2d& a,
                                                const FilmLoad& load) const {
  const double arm = options_.piston.wristpin_from_skirt_m - options_.piston.cm_from_skirt_m;
  const Eigen::Vector2d pin(in.pin_force_N, arm * in.pin_force_N);
  return mass_ * a - pin - load.load;
}

double SecondaryDynamics::scaled_norm(const StepInput& in, const Eigen::Vector2d& r,
                                      const FilmLoad& load) const {
  const double L = options_.piston.length_m;
  const double scale = std::max({std::abs(in.pin_force_N), std::abs(load.film_force_N),
                                 std::abs(load.contact_force_N), force_floor_N_});
  return std::max(std::abs(r[0]) / scale, std::abs(r[1]) / (scale * L));
}

Eigen::Vector2d SecondaryDynamics::residual(int step, const Eigen::Vector2d& q,
                                            const DynamicsState& y, bool backward_euler,
                                            Eigen::Matrix2d* jacobian) {
  const double* c = backward_euler ? kEuler : kBdf2;
  const StepInput& in = inputs_[static_cast<size_t>(step - 1)];
  const Eigen::Vector2d v = (c[0] * q + c[1] * seg(y, 1) + c[2] * seg(y, 0)) / dt_;
  const Eigen::Vector2d a = (c[0] * v + c[1] * seg(y, 3) + c[2] * seg(y, 2)) / dt_;
  const FilmLoad& load = film_.evaluate({q[0], q[1]}, {v[0], v[1]}, in.crank.velocity_m_s,
                                        in.p_head_Pa, jacobian != nullptr);
  if (jacobian) {
    *jacobian = mass_ * (c[0] * c[0] / (dt_ * dt_)) - load.d_pose - load.d_rate * (c[0] / dt_);
  }
  return raw_residual(in, a, load);
}

PressureSnapshot SecondaryDynamics::snapshot(double crank_deg) const {
  const PistonMesh& m = film_.mesh();
  PressureSnapshot snap;
  snap.crank_deg = crank_deg;
  snap.xi_m = m.xi();
  const Eigen::VectorXd& p = film_.reynolds().pressure();
  for (int pi = 0; pi < static_cast<int>(m.patches().size()); ++pi) {
    const auto& patch = m.patches()[static_cast<size_t>(pi)];
    for (int j = 0; j < patch.n_theta; ++j) {
      snap.theta_deg.push_back((patch.theta0_rad + j * patch.dtheta_rad) * 180.0 /
                               std::numbers::pi);
      std::vector<double> row;
      for (int i = 0; i < m.axial_count(); ++i) row.push_back(p[m.node(pi, i, j)]);
      snap.pressure_Pa.push_back(std::move(row));
    }
  }
  return snap;
}

CycleResult SecondaryDynamics::integrate_cycle(const DynamicsState& start, bool first_from_rest,
                                               bool record, bool sensitivity) {
  CycleResult out;
  const double cl = options_.piston.clearance_m;
  const double L = options_.piston.length_m;
  const double sigma = options_.surface.roughness_m;
  DynamicsState y = start;
  Eigen::Matrix<double, 2, 8> s_qp = Eigen::Matrix<double, 2, 8>::Zero(), s_q = s_qp, s_vp = s_qp,
                              s_v = s_qp;
  s_qp.block<2, 2>(0, 0).setIdentity();
  s_q.block<2, 2>(0, 2).setIdentity();
  s_vp.block<2, 2>(0, 4).setIdentity();
  s_v.block<2, 2>(0, 6).setIdentity();
  if (record) out.steps.reserve(static_cast<size_t>(steps_));
  CycleTotals& t = out.totals;
  t.min_film_m = std::numeric_limits<double>::infinity();
  int contact_steps = 0;

  Eigen::Vector2d qpp = seg(y, 0);  // q_{n-2} for the predictor
  for (int k = 1; k <= steps_; ++k) {
    const StepInput& in = inputs_[static_cast<size_t>(k - 1)];
    const bool euler = first_from_rest && k == 1;
    const double* c = euler ? kEuler : kBdf2;
    const Eigen::Vector2d qn = seg(y, 1), qp = seg(y, 0), vn = seg(y, 3), vp = seg(y, 2);
    auto eval = [&](const Eigen::Vector2d& q, Eigen::Vector2d& r, Eigen::Matrix2d& J,
                    double& norm) -> const FilmLoad& {
      const Eigen::Vector2d v = (c[0] * q + c[1] * qn + c[2] * qp) / dt_;
      const Eigen::Vector2d a = (c[0] * v + c[1] * vn + c[2] * vp) / dt_;
      const FilmLoad& load =
          film_.evaluate({q[0], q[1]}, {v[0], v[1]}, in.crank.velocity_m_s, in.p_head_Pa, true);
      r = raw_residual(in, a, load);
      J = mass_ * (c[0] * c[0] / (dt_ * dt_)) - load.d_pose - load.d_rate * (c[0] / dt_);
      norm = scaled_norm(in, r, load);
      if (!load.ok || !std::isfinite(norm)) norm = std::numeric_limits<double>::infinity();
      return load;
    };
    // Newton from the predictor (linear extrapolation of the pose); if that
    // fails, once more from the previous pose.
    Eigen::Vector2d q, r;
    Eigen::Matrix2d J;
    double norm = std::numeric_limits<double>::infinity();
    const FilmLoad* load = nullptr;
    bool converged = false;
    for (int attempt = 0; attempt < 2 && !converged; ++attempt) {
      if (attempt == 1 || euler) {
        q = qn;
      } else if (k >= 3) {
        q = 3.0 * qn - 3.0 * qp + qpp;  // quadratic extrapolation
      } else {
        q = 2.0 * qn - qp;
      }
      load = &eval(q, r, J, norm);
      converged = norm < newton_.residual_tolerance;
      int it = 0;
      for (; !converged && it < newton_.max_iterations && std::isfinite(norm); ++it) {
        Eigen::Vector2d dq = -J.partialPivLu().solve(r);
        const double size = std::max(std::abs(dq[0]) / cl, std::abs(dq[1]) * L / cl);
        if (!std::isfinite(size)) break;
        if (size > newton_.max_step) dq *= newton_.max_step / size;
        double lambda = 1.0;
        bool accepted = false;
        for (int ls = 0; ls < 12; ++ls, lambda *= 0.5) {
          Eigen::Vector2d rt;
          Eigen::Matrix2d Jt;
          double nt;
          const Eigen::Vector2d qt = q + lambda * dq;
          eval(qt, rt, Jt, nt);
          if (nt < norm) {
            q = qt;
            r = rt;
            J = Jt;
            norm = nt;
            accepted = true;
            break;
          }
        }
        if (!accepted) {
          load = &eval(q, r, J, norm);  // restore the film state of the current iterate
          // Converged if the residual cannot be reduced and is within 100 x the
          // tolerance (the half-Sommerfeld clipping and the active set make the
          // residual piecewise smooth, which can stall the last digits).
          converged = norm < 100.0 * newton_.residual_tolerance;
          break;
        }
        converged = norm < newton_.residual_tolerance;
      }
      out.newton_iterations += it + 1;
    }
    if (converged) load = &film_.last_load();
    if (!converged) {
      std::ostringstream msg;
      msg << "Newton did not converge at crank angle " << 360.0 * k / steps_
          << " deg (scaled residual " << norm << ")";
      out.message = msg.str();
      return out;
    }
    const Eigen::Vector2d v = (c[0] * q + c[1] * qn + c[2] * qp) / dt_;
    if (sensitivity) {
      const Eigen::Matrix2d B = mass_ * (c[0] / dt_) - load->d_rate;
      const Eigen::Matrix<double, 2, 8> rhs =
          B * (c[1] * s_q + c[2] * s_qp) / dt_ + mass_ * (c[1] * s_v + c[2] * s_vp) / dt_;
      const Eigen::Matrix<double, 2, 8> s_qnew = -J.partialPivLu().solve(rhs);
      const Eigen::Matrix<double, 2, 8> s_vnew = (c[0] * s_qnew + c[1] * s_q + c[2] * s_qp) / dt_;
      s_qp = s_q;
      s_q = s_qnew;
      s_vp = s_v;
      s_v = s_vnew;
    }
    qpp = qp;
    y.segment<2>(0) = qn;
    y.segment<2>(2) = q;
    y.segment<2>(4) = vn;
    y.segment<2>(6) = v;

    const double crank_deg = 360.0 * k / steps_;
    const double U = in.crank.velocity_m_s;
    t.power_hyd_W += load->power_hyd_W;
    t.power_bdy_W += load->power_bdy_W;
    t.contact_work_rate_W += load->contact_work_rate_N_m_s;
    t.head_land_flow_m3_s += load->head_land_flow_m3_s;
    t.max_eom_residual = std::max(t.max_eom_residual, norm);
    if (load->min_film_m < t.min_film_m) {
      t.min_film_m = load->min_film_m;
      t.min_film_crank_deg = crank_deg;
      t.min_film_xi_m = load->min_film_xi_m;
      t.min_film_theta_deg = load->min_film_theta_rad * 180.0 / std::numbers::pi;
    }
    if (load->min_film_m < 3.0 * sigma) ++contact_steps;
    if (record) {
      StepRecord s;
      s.crank_deg = crank_deg;
      s.cylinder_pressure_Pa = in.p_cyl_Pa;
      s.sliding_velocity_m_s = U;
      s.pin_force_N = in.pin_force_N;
      s.x_cm_m = q[0];
      s.tilt_rad = q[1];
      s.x_cm_rate_m_s = v[0];
      s.tilt_rate_rad_s = v[1];
      const Pose pose{q[0], q[1]};
      s.film_skirt_thrust_m = film_.film(pose, 0.0, 0.0);
      s.film_skirt_anti_m = film_.film(pose, 0.0, std::numbers::pi);
      s.film_head_thrust_m = film_.film(pose, L, 0.0);
      s.film_head_anti_m = film_.film(pose, L, std::numbers::pi);
      s.min_film_m = load->min_film_m;
      s.min_film_xi_m = load->min_film_xi_m;
      s.min_film_theta_deg = load->min_film_theta_rad * 180.0 / std::numbers::pi;
      s.film_force_N = load->film_force_N;
      s.film_moment_N_m = load->film_moment_N_m;
      s.contact_force_N = load->contact_force_N;
      s.contact_moment_N_m = load->contact_moment_N_m;
      s.friction_force_hyd_N = load->friction_hyd_N;
      s.friction_force_bdy_N = load->friction_bdy_N;
      s.friction_moment_N_m = load->friction_moment_N_m;
      s.power_hyd_W = load->power_hyd_W;
      s.power_bdy_W = load->power_bdy_W;
      s.head_land_flow_m3_s = load->head_land_flow_m3_s;
      s.eom_residual = norm;
      out.steps.push_back(s);
      if (std::find(snapshot_steps_.begin(), snapshot_steps_.end(), k) != snapshot_steps_.end()) {
        out.snapshots.push_back(snapshot(crank_deg));
      }
    }
  }
  const double n = static_cast<double>(steps_);
  t.power_hyd_W /= n;
  t.power_bdy_W /= n;
  t.contact_work_rate_W /= n;
  t.head_land_flow_m3_s /= n;
  t.contact_fraction = contact_steps / n;
  out.end = y;
  if (sensitivity) {
    out.monodromy.block<2, 8>(0, 0) = s_qp;
    out.monodromy.block<2, 8>(2, 0) = s_q;
    out.monodromy.block<2, 8>(4, 0) = s_vp;
    out.monodromy.block<2, 8>(6, 0) = s_v;
  }
  if (!out.end.allFinite()) {
    out.message = "non-finite state at the end of the cycle";
    return out;
  }
  out.ok = true;
  return out;
}

}  // namespace pistonopt
