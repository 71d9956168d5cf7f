#include "model/secondary_dynamics.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <span>
#include <sstream>
#include <utility>

namespace pistonopt {
namespace {

constexpr double kBdf2[3] = {1.5, -2.0, 0.5};
constexpr double kEuler[3] = {1.0, -1.0, 0.0};

Eigen::Vector2d seg(const DynamicsState& y, int k) { return y.segment<2>(2 * k); }

Eigen::VectorXd stacked_fractions(const PistonFilm& film) {
  const Eigen::VectorXd& prev = film.fraction_previous();
  Eigen::VectorXd both(2 * prev.size());
  both << prev, film.fraction_current();
  return both;
}

}  // namespace

DynamicsState multistep_state_at_finer_step(const DynamicsState& coarse, int ratio,
                                            double coarse_step_s) {
  const double H = coarse_step_s;
  const double u = 1.0 - 1.0 / ratio;  // between the last two coarse steps (0 .. 1)
  const double h00 = (1.0 + 2.0 * u) * (1.0 - u) * (1.0 - u), h10 = u * (1.0 - u) * (1.0 - u);
  const double h01 = u * u * (3.0 - 2.0 * u), h11 = u * u * (u - 1.0);
  const double d00 = 6.0 * u * u - 6.0 * u, d10 = 3.0 * u * u - 4.0 * u + 1.0;  // d/du
  const double d11 = 3.0 * u * u - 2.0 * u;
  DynamicsState y = coarse;
  for (int k = 0; k < 2; ++k) {
    const double q0 = coarse[k], q1 = coarse[2 + k], v0 = coarse[4 + k], v1 = coarse[6 + k];
    y[k] = h00 * q0 + h10 * H * v0 + h01 * q1 + h11 * H * v1;
    y[4 + k] = d00 * (q0 - q1) / H + d10 * v0 + d11 * v1;
  }
  return y;
}

CylinderPressure make_cylinder_pressure(const PistonModelOptions& options,
                                        const SliderCrank& crank) {
  if (options.pressure.source == PressureSource::table) {
    return CylinderPressure::from_table(options.pressure.table.crank_deg,
                                        options.pressure.table.absolute_Pa,
                                        options.pressure.interpolation);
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
  inputs_.resize(static_cast<size_t>(steps_));
  for (int k = 1; k <= steps_; ++k) {
    inputs_[static_cast<size_t>(k - 1)] = input_at(2.0 * std::numbers::pi * k / steps_);
  }
  // Force scale of the residual: never below 1 % of the largest side force of
  // the cycle, so steps where F_pin crosses zero are not held to a vanishing
  // absolute tolerance.
  for (int k = 1; k <= steps_; ++k) {
    const StepInput& in = inputs_[static_cast<size_t>(k - 1)];
    force_floor_N_ = std::max(force_floor_N_, 0.01 * std::abs(in.pin_force_N));
    // The first step of the largest |side force| (set_snapshot_extremes).
    if (std::abs(in.pin_force_N) >
        std::abs(inputs_[static_cast<size_t>(peak_pin_step_ - 1)].pin_force_N)) {
      peak_pin_step_ = k;
    }
  }
  force_floor_N_ = std::max(force_floor_N_, 1e-6);
  newton_.accept_small_update = options.numerics.accept_small_newton_update;
  margin_previous_.setConstant(film_.mesh().node_count(), std::numeric_limits<double>::max());
  margin_iterate_ = margin_previous_;
  if (options.model.inertia) {
    mass_(0, 0) = options.piston.mass_kg;
    mass_(1, 1) = options.piston.inertia_kg_m2;
  }
}

SecondaryDynamics::StepInput SecondaryDynamics::input_at(double alpha) const {
  const double R = 0.5 * options_.piston.diameter_m;
  const double area = std::numbers::pi * R * R;
  StepInput in;
  in.crank = crank_.evaluate(alpha);
  in.p_cyl_Pa = pressure_.absolute_Pa(alpha);
  in.p_head_Pa = in.p_cyl_Pa - options_.pressure.shell_Pa;
  in.pin_force_N =
      crank_.lateral_pin_force_N(in.crank, in.p_head_Pa * area, options_.piston.mass_kg);
  in.uncovered_m = uncovered_length_m(options_, crank_.z_top_m(), in.crank.z_m);
  return in;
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

double SecondaryDynamics::update_size(const Eigen::Vector2d& dq) const {
  const double c = options_.piston.clearance_m, L = options_.piston.length_m;
  return std::max(std::abs(dq[0]) / c, std::abs(dq[1]) * L / c);
}

Eigen::Vector2d SecondaryDynamics::limited_update(const Eigen::Vector2d& dq) const {
  const double size = update_size(dq);
  return size > newton_.max_step ? Eigen::Vector2d(dq * (newton_.max_step / size)) : dq;
}

std::optional<Eigen::Vector2d> SecondaryDynamics::free_flight_start(const Eigen::Vector2d& q,
                                                                    const Eigen::Vector2d& r,
                                                                    double c0, double dt) const {
  if (!options_.model.inertia) return std::nullopt;
  const Eigen::Vector2d start = q + limited_update(-(mass_ * (c0 * c0 / (dt * dt))).inverse() * r);
  if (!start.allFinite()) return std::nullopt;
  return start;
}

Eigen::Vector2d SecondaryDynamics::predictor(int k, bool from_rest, const Eigen::Vector2d& qn,
                                             const Eigen::Vector2d& qp, const Eigen::Vector2d& qpp,
                                             const Eigen::Vector2d& qppp) {
  if (from_rest) return qn;
  // Cubic extrapolation: its first Newton update is ~10x smaller than the
  // quadratic's (0.5 deg, base case, instrumented run: mostly 1e-10..1e-9 c
  // against 1e-8..1e-7 c), so it is taken unevaluated more often (film
  // evaluations per step 1.43 -> 1.25, cold 17 x 11); quartic was measured no
  // better.
  if (k >= 4) return 4.0 * qn - 6.0 * qp + 4.0 * qpp - qppp;
  if (k == 3) return 3.0 * qn - 3.0 * qp + qpp;  // quadratic extrapolation
  return 2.0 * qn - qp;
}

Eigen::Vector2d SecondaryDynamics::residual(int step, const Eigen::Vector2d& q,
                                            const DynamicsState& y, bool backward_euler,
                                            Eigen::Matrix2d* jacobian) {
  const StepFrame f{inputs_[static_cast<size_t>(step - 1)],
                    backward_euler ? kEuler : kBdf2,
                    dt_,
                    seg(y, 1),
                    seg(y, 0),
                    seg(y, 3),
                    seg(y, 2)};
  Eigen::Vector2d r;
  double norm;
  evaluate_step(f, q, r, norm);
  if (jacobian) {
    Eigen::Matrix2d Gv;
    *jacobian = newton_matrix(f, q, Gv);
  }
  return r;
}

void SecondaryDynamics::film_jacobians(const StepInput& in, const Eigen::Vector2d& q,
                                       const Eigen::Vector2d& v, Eigen::Matrix2d& Gq,
                                       Eigen::Matrix2d& Gv) {
  if (options_.numerics.jacobian == JacobianKind::analytic) {
    const FilmLoad& load = film_.add_jacobian();
    Gq = load.d_pose;
    Gv = load.d_rate;
    return;
  }
  // Central differences, steps 1e-5 of the clearance scales (x: c, phi: c / L;
  // rates: times omega); truncation ~1e-10, round-off ~1e-11 relative.
  const double cl = options_.piston.clearance_m, L = options_.piston.length_m;
  const double w = options_.crank.speed_rad_s;
  const double hq[2] = {1e-5 * cl, 1e-5 * cl / L};
  const double hv[2] = {hq[0] * w, hq[1] * w};
  film_.set_uncovered_length(in.uncovered_m);
  auto load_at = [&](const Eigen::Vector2d& qq, const Eigen::Vector2d& vv) -> Eigen::Vector2d {
    return film_
        .evaluate({qq[0], qq[1]}, {vv[0], vv[1]}, in.crank.velocity_m_s, in.p_head_Pa, false)
        .load;
  };
  for (int j = 0; j < 2; ++j) {
    Eigen::Vector2d e = Eigen::Vector2d::Zero();
    e[j] = hq[j];
    Gq.col(j) = (load_at(q + e, v) - load_at(q - e, v)) / (2.0 * hq[j]);
    e[j] = hv[j];
    Gv.col(j) = (load_at(q, v + e) - load_at(q, v - e)) / (2.0 * hv[j]);
  }
  film_.evaluate({q[0], q[1]}, {v[0], v[1]}, in.crank.velocity_m_s, in.p_head_Pa, false);
}

PressureSnapshot SecondaryDynamics::snapshot(double crank_deg) const {
  const PistonMesh& m = film_.mesh();
  PressureSnapshot snap;
  snap.crank_deg = crank_deg;
  snap.xi_m = m.xi();
  const Eigen::VectorXd& p = film_.pressure();
  const Eigen::VectorXd& h = film_.films();
  const Eigen::VectorXd& pc = film_.contact_pressures();
  const auto row_of = [&m](const Eigen::VectorXd& field, int patch, int j) {
    std::vector<double> row;
    for (int i = 0; i < m.axial_count(); ++i) row.push_back(field[m.node(patch, i, j)]);
    return row;
  };
  for (int pi = 0; pi < static_cast<int>(m.patches().size()); ++pi) {
    const auto& patch = m.patches()[static_cast<size_t>(pi)];
    for (int j = 0; j < patch.n_theta; ++j) {
      snap.theta_deg.push_back((patch.theta0_rad + j * patch.dtheta_rad) * 180.0 /
                               std::numbers::pi);
      snap.pressure_Pa.push_back(row_of(p, pi, j));
      snap.film_m.push_back(row_of(h, pi, j));
      snap.contact_pressure_Pa.push_back(row_of(pc, pi, j));
    }
  }
  return snap;
}

void SecondaryDynamics::set_field_observer(std::function<void(const StepFields&)> observer,
                                           int stride) {
  field_observer_ = std::move(observer);
  field_stride_ = std::max(1, stride);
  land_shear_.resize(film_.mesh().node_count());
  groove_shear_.resize(film_.mesh().node_count());
}

void SecondaryDynamics::observe_fields(int step, const StepInput& in, const Eigen::Vector2d& q) {
  film_.axial_shear_stresses(land_shear_, groove_shear_);
  const auto span_of = [](const Eigen::VectorXd& v) {
    return std::span<const double>(v.data(), static_cast<size_t>(v.size()));
  };
  StepFields f;
  f.step = step;
  f.steps_per_cycle = steps_;
  f.crank_deg = 360.0 * step / steps_;
  f.time_s = step * dt_;
  f.wristpin_z_m = in.crank.z_m;
  f.uncovered_m = in.uncovered_m;
  f.x_cm_m = q[0];
  f.tilt_rad = q[1];
  f.mesh = &film_.mesh();
  f.film_m = span_of(film_.films());
  f.pressure_Pa = span_of(film_.pressure());
  f.contact_pressure_Pa = span_of(film_.contact_pressures());
  f.land_shear_Pa = span_of(land_shear_);
  f.groove_shear_Pa = span_of(groove_shear_);
  field_observer_(f);
}

StepRecord SecondaryDynamics::step_record(const StepInput& in, double crank_deg,
                                          const Eigen::Vector2d& q, const Eigen::Vector2d& v,
                                          const FilmLoad& load, double norm) const {
  const double L = options_.piston.length_m;
  StepRecord s;
  s.crank_deg = crank_deg;
  s.cylinder_pressure_Pa = in.p_cyl_Pa;
  s.sliding_velocity_m_s = in.crank.velocity_m_s;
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
  s.min_film_m = load.min_film_m;
  s.min_film_xi_m = load.min_film_xi_m;
  s.min_film_theta_deg = load.min_film_theta_rad * 180.0 / std::numbers::pi;
  s.film_force_N = load.film_force_N;
  s.film_moment_N_m = load.film_moment_N_m;
  s.contact_force_N = load.contact_force_N;
  s.contact_moment_N_m = load.contact_moment_N_m;
  s.friction_force_hyd_N = load.friction_hyd_N;
  s.friction_force_bdy_N = load.friction_bdy_N;
  s.friction_moment_N_m = load.friction_moment_N_m;
  s.power_hyd_W = load.power_hyd_W;
  s.power_bdy_W = load.power_bdy_W;
  s.head_land_flow_m3_s = load.head_land_flow_m3_s;
  s.eom_residual = norm;
  return s;
}

void SecondaryDynamics::accept_jacobian(const StepFrame& f, StepSolution& s) {
  // The step sensitivity needs the Newton matrix at the accepted pose (after an
  // accepted small update: at the pose before it, |dq| < 1e-5 c away).
  // The same holds when the last update was evaluated (the line search's
  // first trial converged) but was that small: the Newton matrix of the
  // iterate before it serves (no extra Jacobian).
  if (s.jacobian_current) return;
  const double moved = update_size(s.q - s.q_jacobian);
  if (!(newton_.accept_small_update && moved < kSmallUpdate)) {
    s.J = newton_matrix(f, s.q, s.Gv);
    s.q_jacobian = s.q;
  }
}

void SecondaryDynamics::commit_contents(const double* c, double dt, OilBalance& oil) {
  // The step's content change from the committed contents and the new one.
  const FilmLoad& load = film_.last_load();
  const Eigen::VectorXd& area = film_.content_areas();
  const Eigen::VectorXd& fresh = film_.mass_conserving_solver()->content();
  oil.content_change_m3 +=
      area.dot(c[0] * fresh + c[1] * film_.content_current() + c[2] * film_.content_previous());
  oil.net_m3 += dt * (load.oil_in_m3_s - load.oil_out_m3_s);
  oil.through_m3 += dt * 0.5 * (load.oil_in_m3_s + load.oil_out_m3_s);
  film_.commit_step();
}

void SecondaryDynamics::advance_sensitivity(const StepFrame& f, const StepSolution& s,
                                            StepSensitivity& S) const {
  const double* c = f.c;
  const Eigen::Matrix2d B = mass_ * (c[0] / f.dt) - s.Gv;
  const Eigen::Matrix<double, 2, 8> rhs =
      B * (c[1] * S.q + c[2] * S.qp) / f.dt + mass_ * (c[1] * S.v + c[2] * S.vp) / f.dt;
  const Eigen::Matrix<double, 2, 8> s_qnew = -s.J.partialPivLu().solve(rhs);
  const Eigen::Matrix<double, 2, 8> s_vnew = (c[0] * s_qnew + c[1] * S.q + c[2] * S.qp) / f.dt;
  S.qp = S.q;
  S.q = s_qnew;
  S.vp = S.v;
  S.v = s_vnew;
}

bool SecondaryDynamics::cut_step(const StepFrame& f, int k, bool sensitivity, StepSolution& s,
                                 Eigen::Vector2d& v, OilBalance& oil, StepSensitivity& S,
                                 int& iterations) {
  const bool mass = film_.mass_conserving();
  const PistonFilm::CommittedHistory before = film_.committed_history();
  for (int m = 2; m <= kMaxSubsteps; m *= 2) {
    film_.restore(before);
    const double h = f.dt / m;
    Eigen::Vector2d q = f.qn, rate = f.vn;
    OilBalance sub_oil;
    StepSensitivity sub = S;
    bool ok = true;
    for (int j = 1; j <= m && ok; ++j) {
      // The substep's inputs at its end; the last one's are the step's.
      const StepInput in =
          j == m ? f.in : input_at(2.0 * std::numbers::pi * (k - 1 + double(j) / m) / steps_);
      const StepFrame g{in, kEuler, h, q, q, rate, rate};
      film_.set_time_step(kEuler, h);
      UpdateReference none;
      none.margin = &margin_previous_;
      StepSolution sj = solve_step(g, Eigen::Vector2d(q + h * rate), none);
      iterations += sj.iterations;
      ok = sj.converged;
      if (!ok) break;
      if (sensitivity) accept_jacobian(g, sj);
      if (mass) commit_contents(kEuler, h, sub_oil);
      if (sensitivity) advance_sensitivity(g, sj, sub);
      rate = step_rate(g, sj.q);
      q = sj.q;
      s = sj;
    }
    if (!ok) continue;
    // The multistep state's history is the step's: q_n and q_{n+1}, v_n and
    // v_{n+1}, the contents C_n and C_{n+1}.
    film_.forget_substeps(before);
    oil += sub_oil;
    S.qp = S.q;
    S.q = sub.q;
    S.vp = S.v;
    S.v = sub.v;
    v = rate;
    return true;
  }
  film_.restore(before);
  return false;
}

CycleResult SecondaryDynamics::integrate_cycle(const DynamicsState& start, bool first_from_rest,
                                               bool record, bool sensitivity) {
  CycleResult out;
  out.start = start;
  const double cl = options_.piston.clearance_m;
  const double sigma = options_.surface.roughness_m;
  DynamicsState y = start;
  StepSensitivity S;
  S.qp.setZero();
  S.q = S.vp = S.v = S.qp;
  S.qp.block<2, 2>(0, 0).setIdentity();
  S.q.block<2, 2>(0, 2).setIdentity();
  S.vp.block<2, 2>(0, 4).setIdentity();
  S.v.block<2, 2>(0, 6).setIdentity();
  if (record) out.steps.reserve(static_cast<size_t>(steps_));
  CycleTotals& t = out.totals;
  t.min_film_m = std::numeric_limits<double>::infinity();
  int contact_steps = 0;
  // set_snapshot_extremes: the snapshots at the least film so far and at the
  // step of the largest |pin force| (known from the inputs).
  PressureSnapshot least_film_snapshot, peak_pin_snapshot;

  // q_{n-2}, q_{n-3} for the predictor (valid from steps 3 and 4).
  Eigen::Vector2d qpp = seg(y, 0), qppp = qpp;
  // The previous step's Newton matrix, the pose it was taken at, and the pose
  // and load of its last evaluation (with its margins in margin_previous_):
  // the first update's small-update reference.
  UpdateReference previous;
  previous.margin = &margin_previous_;
  // Mass-conserving cavitation: the contents of the start state's two poses,
  // and the cycle's oil balance (volumes, both halves).
  const bool mass = film_.mass_conserving();
  if (mass) out.fractions_start = stacked_fractions(film_);
  film_.start_contents({seg(y, 0)[0], seg(y, 0)[1]}, {seg(y, 1)[0], seg(y, 1)[1]});
  const Eigen::VectorXd content_start = film_.content_current();
  OilBalance oil;
  for (int k = 1; k <= steps_; ++k) {
    if (step_observer_ && k % observe_every_ == 0) step_observer_(k, steps_);
    const StepInput& in = inputs_[static_cast<size_t>(k - 1)];
    const bool from_rest = first_from_rest && k == 1;
    const bool euler = from_rest || options_.numerics.integrator == IntegratorKind::backward_euler;
    const double* c = euler ? kEuler : kBdf2;
    const Eigen::Vector2d qn = seg(y, 1), qp = seg(y, 0), vn = seg(y, 3), vp = seg(y, 2);
    const StepFrame frame{in, c, dt_, qn, qp, vn, vp};
    film_.set_time_step(c, dt_);
    StepSolution step = solve_step(frame, predictor(k, from_rest, qn, qp, qpp, qppp), previous);
    out.newton_iterations += step.iterations;
    Eigen::Vector2d v;
    const bool cut = !step.converged || k == forced_cut_step_;
    if (cut) {
      // Where the step's Newton fails from every start, the step is taken in
      // substeps (cut_step); their Newton matrices are not this step size's,
      // so the next step's small-update test has no reference.
      const double norm = step.norm;
      if (!cut_step(frame, k, sensitivity, step, v, oil, S, out.newton_iterations)) {
        std::ostringstream msg;
        msg << "Newton did not converge at crank angle " << 360.0 * k / steps_
            << " deg (scaled residual " << norm << "), nor in " << kMaxSubsteps << " substeps";
        out.message = msg.str();
        return out;
      }
      ++out.cut_steps;
    } else {
      if (sensitivity) accept_jacobian(frame, step);
      if (mass) commit_contents(c, dt_, oil);
      if (sensitivity) advance_sensitivity(frame, step, S);
      v = step_rate(frame, step.q);
    }
    const Eigen::Vector2d q = step.q;
    const double norm = step.norm;
    const FilmLoad* load = &film_.last_load();
    margin_previous_ = film_.complementarity_margin();
    previous = {step.J, step.q_jacobian, q_evaluated_, film_.last_load().load, &margin_previous_,
                !cut};
    qppp = qpp;
    qpp = qp;
    y.segment<2>(0) = qn;
    y.segment<2>(2) = q;
    y.segment<2>(4) = vn;
    y.segment<2>(6) = v;

    const double crank_deg = 360.0 * k / steps_;
    t.power_hyd_W += load->power_hyd_W;
    t.power_bdy_W += load->power_bdy_W;
    t.contact_work_rate_W += load->contact_work_rate_N_m_s;
    t.head_land_flow_m3_s += load->head_land_flow_m3_s;
    t.max_eom_residual = std::max(t.max_eom_residual, norm);
    const bool least_film = load->min_film_m < t.min_film_m;
    if (least_film) {
      t.min_film_m = load->min_film_m;
      t.min_film_crank_deg = crank_deg;
      t.min_film_xi_m = load->min_film_xi_m;
      t.min_film_theta_deg = load->min_film_theta_rad * 180.0 / std::numbers::pi;
    }
    if (load->min_film_m < 3.0 * sigma) ++contact_steps;
    if (record) {
      out.steps.push_back(step_record(in, crank_deg, q, v, *load, norm));
      if (std::find(snapshot_steps_.begin(), snapshot_steps_.end(), k) != snapshot_steps_.end()) {
        out.snapshots.push_back(snapshot(crank_deg));
      }
      if (snapshot_extremes_ && least_film) least_film_snapshot = snapshot(crank_deg);
      if (snapshot_extremes_ && k == peak_pin_step_) peak_pin_snapshot = snapshot(crank_deg);
    }
    if (field_observer_ && k % field_stride_ == 0) observe_fields(k, in, q);
  }
  if (record && snapshot_extremes_) {
    out.snapshots.push_back(std::move(least_film_snapshot));
    out.snapshots.push_back(std::move(peak_pin_snapshot));
  }
  const double n = static_cast<double>(steps_);
  t.power_hyd_W /= n;
  t.power_bdy_W /= n;
  t.contact_work_rate_W /= n;
  t.head_land_flow_m3_s /= n;
  t.contact_fraction = contact_steps / n;
  if (mass) {
    t.mass_balance_error = (oil.net_m3 - oil.content_change_m3) / oil.through_m3;
    t.content_periodic_residual =
        (film_.content_current() - content_start).cwiseAbs().maxCoeff() / cl;
    out.fractions_end = stacked_fractions(film_);
  }
  out.end = y;
  if (sensitivity) {
    out.monodromy.block<2, 8>(0, 0) = S.qp;
    out.monodromy.block<2, 8>(2, 0) = S.q;
    out.monodromy.block<2, 8>(4, 0) = S.vp;
    out.monodromy.block<2, 8>(6, 0) = S.v;
  }
  if (!out.end.allFinite()) {
    out.message = "non-finite state at the end of the cycle";
    return out;
  }
  out.ok = true;
  return out;
}

}  // namespace pistonopt
