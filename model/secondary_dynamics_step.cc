// The Newton iteration of one crank step of SecondaryDynamics
// (model/secondary_dynamics.h): starts, the small-update test, the line search.
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

#include "model/secondary_dynamics.h"

namespace pistonopt {

Eigen::Vector2d SecondaryDynamics::step_rate(const StepFrame& f, const Eigen::Vector2d& q) const {
  const double* c = f.c;
  return (c[0] * q + c[1] * f.qn + c[2] * f.qp) / f.dt;
}

const FilmLoad& SecondaryDynamics::evaluate_step(const StepFrame& f, const Eigen::Vector2d& q,
                                                 Eigen::Vector2d& r, double& norm) {
  const double* c = f.c;
  const Eigen::Vector2d v = step_rate(f, q);
  const Eigen::Vector2d a = (c[0] * v + c[1] * f.vn + c[2] * f.vp) / f.dt;
  film_.set_uncovered_length(f.in.uncovered_m);
  const FilmLoad& load =
      film_.evaluate({q[0], q[1]}, {v[0], v[1]}, f.in.crank.velocity_m_s, f.in.p_head_Pa, false);
  q_evaluated_ = q;
  r = raw_residual(f.in, a, load);
  norm = scaled_norm(f.in, r, load);
  if (!load.ok || !std::isfinite(norm)) norm = std::numeric_limits<double>::infinity();
  return load;
}

Eigen::Matrix2d SecondaryDynamics::newton_matrix(const StepFrame& f, const Eigen::Vector2d& q,
                                                 Eigen::Matrix2d& Gv) {
  const double* c = f.c;
  const Eigen::Vector2d v = step_rate(f, q);
  Eigen::Matrix2d Gq;
  film_jacobians(f.in, q, v, Gq, Gv);
  return mass_ * (c[0] * c[0] / (f.dt * f.dt)) - Gq - Gv * (c[0] / f.dt);
}

std::optional<double> SecondaryDynamics::small_update_residual(
    const StepFrame& f, const Eigen::Vector2d& q, const Eigen::Vector2d& r, double norm,
    const Eigen::Matrix2d& J, const Eigen::Vector2d& dq, const UpdateReference& ref) {
  const double cl = options_.piston.clearance_m;
  const double L = options_.piston.length_m;
  const double* c = f.c;
  // Residual left by the full Newton update, <= (1/2) |dJ/dq| |dq|^2 in the
  // scaled norms (Kantorovich), with the change of the Newton matrix since the
  // reference iterate's as a bound of its derivative (from the previous step,
  // that change also holds the time variation of U and p_head: conservative).
  const Eigen::Vector2d dqs(dq[0] / cl, dq[1] * L / cl);
  const Eigen::Vector2d moved((q[0] - ref.q[0]) / cl, (q[1] - ref.q[1]) * L / cl);
  const double scale = norm > 0.0 ? std::max(std::abs(r[0]), std::abs(r[1]) / L) / norm : 0.0;
  Eigen::Matrix2d dJ = J - ref.J;
  dJ.col(0) *= cl;
  dJ.col(1) *= cl / L;
  dJ.row(1) /= L;
  const double curvature =
      dJ.cwiseAbs().rowwise().sum().maxCoeff() / (scale * moved.cwiseAbs().maxCoeff());
  // (Without the 1/2: a safety factor of 2 on the curvature bound.)
  const double estimate = curvature * dqs.cwiseAbs().maxCoeff() * dqs.cwiseAbs().maxCoeff();
  // The estimate assumes smooth loads: no cavitation-set change between the
  // pose and the update, which a node's margin, extrapolated linearly from the
  // reference (with a safety factor 2), would show.
  const Eigen::VectorXd& margin = film_.complementarity_margin();
  // The update changes the film load by -r (it cancels the residual); the
  // margins move with the load (squeeze rates change with the pose by c0/dt):
  // the larger of the two ratios, update over the reference's change, in pose
  // and in load.
  const double pose_ratio =
      dqs.cwiseAbs().maxCoeff() /
      Eigen::Vector2d((q[0] - ref.q_margin[0]) / cl, (q[1] - ref.q_margin[1]) * L / cl)
          .cwiseAbs()
          .maxCoeff();
  const Eigen::Vector2d& G = film_.last_load().load;
  const double load_ratio = std::max(std::abs(r[0]) / std::abs(G[0] - ref.load[0]),
                                     std::abs(r[1]) / std::abs(G[1] - ref.load[1]));
  const double ratio = std::max(pose_ratio, load_ratio);
  bool smooth = std::isfinite(ratio);
  for (Eigen::Index m = 0; smooth && m < margin.size(); ++m) {
    smooth = std::abs(margin[m]) > 2.0 * ratio * std::abs(margin[m] - (*ref.margin)[m]);
  }
  double bound = estimate;
  const bool clipped_loads = options_.model.cavitation == CavitationModel::half_sommerfeld &&
                             !options_.model.poiseuille_shear;
  if (!smooth && clipped_loads && std::isfinite(estimate) &&
      estimate < newton_.residual_tolerance) {
    // Half-Sommerfeld: the margins are the system pressure, clipped at 0 in the
    // loads only. Its change along the update, to first order (one
    // back-substitution with this pose's factorisation), shows the nodes that
    // cross 0; each moves the loads off the Jacobian's prediction by its
    // weights times its pressure after the update (p1: crossing down the
    // Jacobian counted dp, the loads lose p0; crossing up it counted nothing,
    // the loads gain p1).
    const Eigen::VectorXd& dp =
        film_.system_pressure_change({dq[0], dq[1]}, {c[0] / f.dt * dq[0], c[0] / f.dt * dq[1]});
    const Eigen::MatrixXd& weights = film_.pressure_weights();
    double kink_F = 0.0, kink_M = 0.0;
    for (Eigen::Index m = 0; m < margin.size(); ++m) {
      const double p0 = margin[m], p1 = p0 + dp[m];
      if ((p0 > 0.0) == (p1 > 0.0)) continue;
      kink_F += std::abs(weights(m, 0) * p1);
      kink_M += std::abs(weights(m, 1) * p1);
    }
    // (A safety factor of 2 on the first-order pressure change.)
    bound = estimate + 2.0 * std::max(kink_F, kink_M / L) / scale;
    smooth = std::isfinite(bound);
  }
  if (smooth && std::isfinite(bound) && bound < newton_.residual_tolerance) return bound;
  return std::nullopt;
}

bool SecondaryDynamics::line_search(const StepFrame& f, Eigen::Vector2d& q, Eigen::Vector2d& r,
                                    double& norm, const Eigen::Vector2d& dq) {
  double lambda = 1.0;
  for (int ls = 0; ls < 12; ++ls, lambda *= 0.5) {
    Eigen::Vector2d rt;
    double nt;
    const Eigen::Vector2d qt = q + lambda * dq;
    evaluate_step(f, qt, rt, nt);
    if (nt < norm) {
      q = qt;
      r = rt;
      norm = nt;
      return true;
    }
  }
  return false;
}

void SecondaryDynamics::newton_from(const StepFrame& f, const Eigen::Vector2d& start,
                                    const UpdateReference& previous, StepSolution& s) {
  s.q = start;
  evaluate_step(f, s.q, s.r, s.norm);
  if (std::isfinite(s.norm)) {  // a failed evaluation has no Newton matrix
    s.J = newton_matrix(f, s.q, s.Gv);
    s.q_jacobian = s.q;
    s.jacobian_current = true;
  }
  s.converged = s.norm < newton_.residual_tolerance;
  // Reference of the small-update test: for the first update the previous
  // step's last iterate, for later ones this step's previous iterate.
  UpdateReference ref = previous;
  int it = 0;
  for (; !s.converged && it < newton_.max_iterations && std::isfinite(s.norm); ++it) {
    Eigen::Vector2d dq = -s.J.partialPivLu().solve(s.r);
    const double size = update_size(dq);
    if (!std::isfinite(size)) break;
    if (newton_.accept_small_update && ref.valid && size < kSmallUpdate) {
      if (const std::optional<double> bound =
              small_update_residual(f, s.q, s.r, s.norm, s.J, dq, ref)) {
        s.q += dq;
        s.norm = *bound;
        s.converged = true;
        ++it;
        break;
      }
    }
    dq = limited_update(dq);
    // This iterate (the film was last evaluated at q), the reference of the
    // next update's small-update test.
    const Eigen::Matrix2d J_iterate = s.J;
    const Eigen::Vector2d q_iterate = s.q, load_iterate = film_.last_load().load;
    margin_iterate_ = film_.complementarity_margin();
    if (!line_search(f, s.q, s.r, s.norm, dq)) {
      // Restore the film state of the current iterate.
      evaluate_step(f, s.q, s.r, s.norm);
      s.J = newton_matrix(f, s.q, s.Gv);
      s.q_jacobian = s.q;
      s.jacobian_current = true;
      // Converged if the residual cannot be reduced and is within 100 x the
      // tolerance (the half-Sommerfeld clipping and the active set make the
      // residual piecewise smooth, which can stall the last digits).
      s.converged = s.norm < 100.0 * newton_.residual_tolerance;
      break;
    }
    s.jacobian_current = false;
    s.converged = s.norm < newton_.residual_tolerance;
    if (!s.converged) {
      s.J = newton_matrix(f, s.q, s.Gv);
      s.q_jacobian = s.q;
      s.jacobian_current = true;
      ref = {J_iterate, q_iterate, q_iterate, load_iterate, &margin_iterate_, true};
    }
  }
  s.iterations += it + 1;
}

SecondaryDynamics::StepSolution SecondaryDynamics::solve_step(const StepFrame& f,
                                                              const Eigen::Vector2d& predictor,
                                                              const UpdateReference& previous) {
  StepSolution s;
  s.q = f.qn;
  Eigen::Vector2d q_best = f.qn, r_best = Eigen::Vector2d::Zero();
  double norm_best = std::numeric_limits<double>::infinity();
  for (int attempt = 0; attempt < 3 && !s.converged; ++attempt) {
    Eigen::Vector2d start = attempt == 0 ? predictor : f.qn;
    if (attempt == 2) {
      const std::optional<Eigen::Vector2d> free_flight =
          std::isfinite(norm_best) ? free_flight_start(q_best, r_best, f.c[0], f.dt) : std::nullopt;
      if (!free_flight) break;
      start = *free_flight;
    }
    newton_from(f, start, previous, s);
    if (s.norm < norm_best) {
      norm_best = s.norm;
      q_best = s.q;
      r_best = s.r;
    }
  }
  return s;
}

}  // namespace pistonopt
