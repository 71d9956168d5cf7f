// Secondary motion of the piston over one crank revolution (docs/model.md section 5):
//
//   m_p x_cm''  = F_pin + F_h + F_c
//   I_p phi''   = (xi_pin - xi_cm) F_pin + M_h + M_c + M_f
//
// (with `inertia = false` the left-hand sides are dropped: quasi-static force
// balance, Prata et al. 2000). The film loads are stiff and strongly damped, so
// the equations are integrated in time t = alpha / omega by BDF2 (L-stable;
// backward Euler for the very first step from rest) with Newton iterations on
// the two unknowns x_cm, phi of each step:
//   v_{n+1} = (c0 q_{n+1} + c1 q_n + c2 q_{n-1}) / dt,  a_{n+1} likewise from v,
//   R(q_{n+1}) = M a_{n+1} - F_pin - G(q_{n+1}, v_{n+1}) = 0,
//   J = M c0^2/dt^2 - G_q - G_v c0/dt   (G_q, G_v from PistonFilm).
// Newton is globalised by a step limit (a quarter of the clearance) and
// backtracking on the scaled residual.
//
// The multistep state y = (q_{n-1}, q_n, v_{n-1}, v_n) (8 numbers) is carried
// across cycles, so a periodic orbit is an exact BDF2 orbit. The sensitivity
// dy_N/dy_0 (monodromy matrix) is propagated along the cycle from the converged
// step Jacobians at no extra Reynolds solves.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "model/cylinder_pressure.h"
#include "model/kinematics.h"
#include "model/piston_film.h"
#include "model/piston_simulation.h"

namespace pistonopt {

using DynamicsState = Eigen::Matrix<double, 8, 1>;  // (q_prev, q, v_prev, v), SI
using Monodromy = Eigen::Matrix<double, 8, 8>;

struct CycleTotals {
  double power_hyd_W = 0.0;  // cycle means
  double power_bdy_W = 0.0;
  double contact_work_rate_W = 0.0;
  double head_land_flow_m3_s = 0.0;
  double min_film_m = 0.0;
  double min_film_crank_deg = 0.0;
  double min_film_xi_m = 0.0;
  double min_film_theta_deg = 0.0;
  double contact_fraction = 0.0;
  double max_eom_residual = 0.0;
  // Mass-conserving cavitation (NaN otherwise): (oil in - oil out - change of
  // content) / oil through over the cycle, and max |C_N - C_0| / c of the node
  // contents between the cycle's end and its start.
  double mass_balance_error = std::numeric_limits<double>::quiet_NaN();
  double content_periodic_residual = std::numeric_limits<double>::quiet_NaN();
};

struct CycleResult {
  bool ok = false;
  std::string message;                          // reason when !ok
  DynamicsState start = DynamicsState::Zero();  // the state the cycle was integrated from
  DynamicsState end = DynamicsState::Zero();
  Monodromy monodromy = Monodromy::Zero();
  CycleTotals totals;
  std::vector<StepRecord> steps;            // when recording
  std::vector<PressureSnapshot> snapshots;  // at the steps set by set_snapshot_steps
  int newton_iterations = 0;
  int cut_steps = 0;  // steps taken in substeps (SecondaryDynamics::cut_step)
  // Mass-conserving cavitation: the film fractions (PistonFilm::fraction_previous
  // then fraction_current, 2 x nodes) the cycle started from and ended with;
  // empty with the other models.
  Eigen::VectorXd fractions_start, fractions_end;
};

struct StepNewtonOptions {
  double residual_tolerance = 1e-9;  // scaled EOM residual [-]
  int max_iterations = 40;
  double max_step = 0.25;  // in clearances (x) and clearances over L (phi)
  // Accept a Newton update without evaluating the film at the updated pose
  // when the residual it leaves, bounded by L |dq|^2 (L: the change of the
  // Newton matrix per pose change since the reference iterate — the previous
  // step's last for the first update, this step's previous iterate for later
  // ones; the Kantorovich bound (1/2) L |dq|^2 with a safety factor 2), is
  // below residual_tolerance, |dq| < 1e-5 c, and no node's cavitation margin
  // could change sign on the way (ReynoldsSolver::complementarity_margin
  // extrapolated from the reference, safety factor 2). With half-Sommerfeld
  // cavitation (and no Poiseuille shear) a node that fails the margin test is
  // looked at closer: the system pressure's first-order change along the
  // update (PistonFilm::system_pressure_change, one back-substitution) shows
  // the nodes that cross 0, and their load error (weights times the pressure
  // after the update, safety factor 2) is added to the bound. The step's
  // loads are then those at the pose before the update (|dq| < 1e-5 c away).
  // false: every update is evaluated.
  bool accept_small_update = true;
};

class SecondaryDynamics {
 public:
  SecondaryDynamics(const PistonModelOptions& options, const MeshOptions& mesh);

  int steps_per_cycle() const { return steps_; }
  double step_s() const { return dt_; }

  // Integrates one revolution from `start` (crank angle 0). first_from_rest: the
  // first step is backward Euler (start-up); otherwise BDF2 throughout.
  CycleResult integrate_cycle(const DynamicsState& start, bool first_from_rest, bool record,
                              bool sensitivity);

  // The residual M a - F_pin - G of the equations of motion at a given step,
  // pose and history (for tests), as a crank step evaluates it; with a
  // jacobian, also the step's Newton matrix there.
  Eigen::Vector2d residual(int step, const Eigen::Vector2d& q, const DynamicsState& history,
                           bool backward_euler, Eigen::Matrix2d* jacobian);

  // Scaled residual at which a crank step's Newton stops
  // (StepNewtonOptions::residual_tolerance, default 1e-9).
  void set_step_tolerance(double tolerance) { newton_.residual_tolerance = tolerance; }

  PistonFilm& film() { return film_; }

  // Steps (1..N) at which recording cycles keep the pressure field.
  void set_snapshot_steps(std::vector<int> steps) { snapshot_steps_ = std::move(steps); }
  // Recorded cycles then also hold, after those of set_snapshot_steps, the
  // snapshot at the step of the least film (CycleTotals::min_film_crank_deg)
  // and the one at the step of the largest |pin force|.
  void set_snapshot_extremes(bool on) { snapshot_extremes_ = on; }
  // Called before step k of every cycle integrated, for each k divisible by
  // `every` (1 .. steps per cycle): progress of long cycles. Changes nothing
  // the integrator computes.
  void set_step_observer(std::function<void(int step, int steps)> observer, int every) {
    step_observer_ = std::move(observer);
    observe_every_ = every > 0 ? every : 1;
  }
  // Called after each crank step k divisible by `stride` (>= 1) of every cycle
  // integrated, with the fields of the evaluation the step was accepted with.
  // Changes nothing the integrator computes; empty: none. The work arrays are
  // sized here, so that the cycle loop still allocates nothing.
  void set_field_observer(std::function<void(const StepFields&)> observer, int stride);
  // Tests: step k (1..N; 0 none) of every cycle is taken in substeps
  // (cut_step) as if its Newton had failed.
  void set_forced_cut_step(int k) { forced_cut_step_ = k; }

 private:
  struct StepInput {
    CrankState crank;
    double p_cyl_Pa = 0.0;
    double p_head_Pa = 0.0;
    double pin_force_N = 0.0;
    double uncovered_m = 0.0;  // the piston's length outside the bore [m]
  };
  // One crank step: its inputs, its BDF coefficients (c0, c1, c2) and the poses
  // and rates of the two steps before it.
  struct StepFrame {
    const StepInput& in;
    const double* c;
    double dt;  // the step [s]
    Eigen::Vector2d qn, qp, vn, vp;
  };
  // The reference of the small-update test (StepNewtonOptions): a Newton
  // matrix and the pose it was taken at, the pose and film load of the
  // cavitation margins `margin`; valid = false: no reference (no test).
  struct UpdateReference {
    Eigen::Matrix2d J = Eigen::Matrix2d::Zero();
    Eigen::Vector2d q = Eigen::Vector2d::Zero(), q_margin = Eigen::Vector2d::Zero();
    Eigen::Vector2d load = Eigen::Vector2d::Zero();
    const Eigen::VectorXd* margin = nullptr;
    bool valid = false;
  };
  // What a step's Newton ends with: the pose and its residual, the Newton
  // matrix (taken at q_jacobian; jacobian_current: q_jacobian is the film's
  // last evaluation) with the film's rate Jacobian G_v of it.
  struct StepSolution {
    Eigen::Vector2d q = Eigen::Vector2d::Zero(), r = Eigen::Vector2d::Zero();
    Eigen::Vector2d q_jacobian = Eigen::Vector2d::Zero();
    Eigen::Matrix2d J = Eigen::Matrix2d::Zero(), Gv = Eigen::Matrix2d::Zero();
    double norm = std::numeric_limits<double>::infinity();
    bool converged = false, jacobian_current = false;
    int iterations = 0;  // Newton iterations of every start
  };
  // The step's rates at pose q: (c0 q + c1 q_n + c2 q_{n-1}) / dt.
  Eigen::Vector2d step_rate(const StepFrame& f, const Eigen::Vector2d& q) const;
  // The film at pose q (rates from the frame), the residual r and its scaled
  // norm (infinite for a failed evaluation); records q as q_evaluated_.
  const FilmLoad& evaluate_step(const StepFrame& f, const Eigen::Vector2d& q, Eigen::Vector2d& r,
                                double& norm);
  // The Newton matrix M c0^2/dt^2 - G_q - G_v c0/dt at q, the pose of the
  // film's last evaluation; G_v into Gv.
  Eigen::Matrix2d newton_matrix(const StepFrame& f, const Eigen::Vector2d& q, Eigen::Matrix2d& Gv);
  // The residual the full Newton update dq from (q, r, norm, J) leaves
  // unevaluated, when the small-update test (StepNewtonOptions) accepts it
  // against `ref`; none when it does not.
  std::optional<double> small_update_residual(const StepFrame& f, const Eigen::Vector2d& q,
                                              const Eigen::Vector2d& r, double norm,
                                              const Eigen::Matrix2d& J, const Eigen::Vector2d& dq,
                                              const UpdateReference& ref);
  // Backtracking from q along dq (halving, 12 trials): the first trial with a
  // smaller scaled residual replaces (q, r, norm); false when none has one.
  bool line_search(const StepFrame& f, Eigen::Vector2d& q, Eigen::Vector2d& r, double& norm,
                   const Eigen::Vector2d& dq);
  // Newton from `start` until the step converges, stalls or runs out of
  // iterations, into `s` (its Newton matrix kept across starts).
  void newton_from(const StepFrame& f, const Eigen::Vector2d& start,
                   const UpdateReference& previous, StepSolution& s);
  // Step k's start: q_n from rest, else the extrapolation of q_n, q_{n-1},
  // q_{n-2}, q_{n-3} (as many as there are).
  static Eigen::Vector2d predictor(int k, bool from_rest, const Eigen::Vector2d& qn,
                                   const Eigen::Vector2d& qp, const Eigen::Vector2d& qpp,
                                   const Eigen::Vector2d& qppp);
  // A step's Newton: from the predictor, then from q_n, then from the best
  // iterate moved by the inertia alone (free_flight_start).
  StepSolution solve_step(const StepFrame& f, const Eigen::Vector2d& predictor,
                          const UpdateReference& previous);
  // The cycle's oil balance (mass-conserving cavitation) over the steps taken.
  struct OilBalance {
    double net_m3 = 0.0, through_m3 = 0.0, content_change_m3 = 0.0;
    OilBalance& operator+=(const OilBalance& o) {
      net_m3 += o.net_m3;
      through_m3 += o.through_m3;
      content_change_m3 += o.content_change_m3;
      return *this;
    }
  };
  // The monodromy's rows of the last two steps, d(q_{n-1}, q_n, v_{n-1}, v_n)/dy_0.
  struct StepSensitivity {
    Eigen::Matrix<double, 2, 8> qp, q, vp, v;
  };
  // The Newton matrix at the accepted pose for the step sensitivity, unless the
  // one the Newton ended with serves (taken there, or a small update away).
  void accept_jacobian(const StepFrame& f, StepSolution& s);
  // Adds the step just accepted (its coefficients c over dt) to `oil` and
  // commits the film's contents.
  void commit_contents(const double* c, double dt, OilBalance& oil);
  // Moves S over an accepted step: dq_{n+1} = -J^-1 (the history's terms).
  void advance_sensitivity(const StepFrame& f, const StepSolution& s, StepSensitivity& S) const;
  // Step k (frame f), whose Newton failed from every start, again in 2, 4,
  // then up to kMaxSubsteps backward-Euler substeps from (q_n, v_n), each a
  // step of its own (inputs at its end, Newton from q + h v): a kink of the
  // film load (the film ruptures or reforms over a patch) that a full step
  // crosses with no root its starts reach lies within one substep. On success
  // s is the last substep's solution, v the step's end rate, and oil and S
  // hold the step (S as a step from q_n, v_n); iterations counts every Newton
  // iteration. The step's history stays a BDF2 one: q_n, q_{n+1} and the
  // contents C_n, C_{n+1}.
  bool cut_step(const StepFrame& f, int k, bool sensitivity, StepSolution& s, Eigen::Vector2d& v,
                OilBalance& oil, StepSensitivity& S, int& iterations);
  // The record of an accepted step (pose q, rates v, its film load).
  StepRecord step_record(const StepInput& in, double crank_deg, const Eigen::Vector2d& q,
                         const Eigen::Vector2d& v, const FilmLoad& load, double norm) const;
  // The inputs of a step ending at crank angle alpha [rad].
  StepInput input_at(double alpha) const;
  // M a - F_pin - G: the unscaled residual of the equations of motion.
  Eigen::Vector2d raw_residual(const StepInput& in, const Eigen::Vector2d& a,
                               const FilmLoad& load) const;
  PressureSnapshot snapshot(double crank_deg) const;
  void observe_fields(int step, const StepInput& in, const Eigen::Vector2d& q);
  // Film Jacobians G_q, G_v at pose q and rates v, where the film was last
  // evaluated: analytic (PistonFilm::add_jacobian) or by central differences
  // (NumericsOptions::jacobian; 8 evaluations, then one at (q, v) again).
  void film_jacobians(const StepInput& in, const Eigen::Vector2d& q, const Eigen::Vector2d& v,
                      Eigen::Matrix2d& Gq, Eigen::Matrix2d& Gv);
  double scaled_norm(const StepInput& in, const Eigen::Vector2d& r, const FilmLoad& load) const;
  // A pose change in clearances: max(|dx| / c, |dphi| L / c).
  double update_size(const Eigen::Vector2d& dq) const;
  // dq, shortened to StepNewtonOptions::max_step if it is longer.
  Eigen::Vector2d limited_update(const Eigen::Vector2d& dq) const;
  // The pose at which pose q's residual r would vanish if the film carried no
  // load change (the Newton step of the inertia alone, M c0^2 / dt^2). Where the
  // film ruptures completely its load drops to zero at a kink, and the Newton
  // matrix of the loaded side points the wrong way; this start is on the other.
  // None without the piston's inertia (model.inertia = false: M = 0) or when
  // it is not finite.
  std::optional<Eigen::Vector2d> free_flight_start(const Eigen::Vector2d& q,
                                                   const Eigen::Vector2d& r, double c0,
                                                   double dt) const;

  // A Newton update smaller than this (in clearances, StepNewtonOptions) may be
  // taken without evaluating the film at it.
  static constexpr double kSmallUpdate = 1e-5;
  // The most substeps a failed step is cut into (cut_step).
  static constexpr int kMaxSubsteps = 8;
  int forced_cut_step_ = 0;
  PistonModelOptions options_;
  SliderCrank crank_;
  CylinderPressure pressure_;
  PistonFilm film_;
  std::vector<StepInput> inputs_;  // steps 1..N (index k-1)
  int steps_ = 0;
  double dt_ = 0.0;
  Eigen::Matrix2d mass_ = Eigen::Matrix2d::Zero();
  StepNewtonOptions newton_;
  std::vector<int> snapshot_steps_;
  bool snapshot_extremes_ = false;
  int peak_pin_step_ = 1;  // the first step of the largest |pin force|
  std::function<void(int, int)> step_observer_;
  int observe_every_ = 1;
  std::function<void(const StepFields&)> field_observer_;
  int field_stride_ = 1;
  Eigen::VectorXd land_shear_, groove_shear_;  // set_field_observer's work arrays
  double force_floor_N_ = 0.0;
  Eigen::VectorXd margin_previous_;  // cavitation margins of the previous step's last evaluation
  Eigen::VectorXd margin_iterate_;   // and of the previous Newton iterate of this step
  Eigen::Vector2d q_evaluated_ = Eigen::Vector2d::Zero();  // pose of the last step evaluation
};

// The multistep state (q_prev, q, v_prev, v) at a step `ratio` times finer
// than the one of `coarse`, whose step is `coarse_step_s`: q and v at the end
// are kept; one fine step before it, q and v from the cubic Hermite
// interpolant of (q, v) between the last two coarse steps (exact for a cubic
// trajectory). Moves an orbit of the two-level start to the finer step.
DynamicsState multistep_state_at_finer_step(const DynamicsState& coarse, int ratio,
                                            double coarse_step_s);

// Cylinder pressure of the options (table or ideal cycle).
CylinderPressure make_cylinder_pressure(const PistonModelOptions& options,
                                        const SliderCrank& crank);

}  // namespace pistonopt
