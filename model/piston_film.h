// Film, contact and friction loads on the piston at one pose (docs/model.md sections
// 1, 4, 5): rigid-surface film h = h_0(xi, theta) - (x_cm + (xi - xi_cm) phi) cos(theta)
// with h_0 the centred piston's film (centred_film_m: the running clearance and
// the profile's relief, c for a cold cylinder),
// analytic squeeze rate dh/dt = -(x_cm' + (xi - xi_cm) phi') cos(theta).
//
// Generalised film load G = (F, M) about the centre of mass, both halves:
//   F = F_h + F_c,  F_h = -int p cos(theta) dA,  F_c = -int p_c cos(theta) dA
//   M = M_h + M_c + M_f, M_h = -int p cos(theta) (xi - xi_cm) dA (same for M_c),
//   M_f = -int R cos(theta) tau_z dA  (axial tractions at lateral arm R cos(theta))
// with the axial traction on the piston tau_z = -mu U (phi_f + phi_fs) / h_eff
// - phi_fp (h_eff/2) dp/dxi on the lands (the Poiseuille part only with
// ModelOptions::poiseuille_shear; standard Reynolds: phi_f = phi_fp = 1,
// phi_fs = 0; Patir & Cheng 1979), -mu U / (h_eff + depth) in the groove, and
// -f p_c sign(U) (boundary friction, Greenwood & Tripp contact p_c). The Jacobians dG/d(x_cm, phi)
// and dG/d(x_cm', phi') come from the linear Reynolds system: dG = W^T dp with
// dp = A^-1 (df - dA p), by the adjoint (two back-substitutions, for the force and
// the moment weights W, with the pose's single factorisation).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "model/film_factors.h"
#include "model/greenwood_tripp.h"
#include "model/mass_conserving_reynolds.h"
#include "model/piston_mesh.h"
#include "model/reynolds_solver.h"

namespace pistonopt {

struct Pose {
  double x_cm_m = 0.0;    // lateral position of the centre of mass [m]
  double tilt_rad = 0.0;  // phi [rad], positive: head end towards +x (thrust)
};

struct FilmLoad {
  Eigen::Vector2d load = Eigen::Vector2d::Zero();    // (F [N], M [N m]) on the piston
  Eigen::Matrix2d d_pose = Eigen::Matrix2d::Zero();  // dG/d(x_cm, phi)
  Eigen::Matrix2d d_rate = Eigen::Matrix2d::Zero();  // dG/d(x_cm', phi')
  double film_force_N = 0.0, film_moment_N_m = 0.0;
  double contact_force_N = 0.0, contact_moment_N_m = 0.0;
  double friction_moment_N_m = 0.0;
  double friction_hyd_N = 0.0;           // axial hydrodynamic friction force on the piston [N]
  double friction_bdy_N = 0.0;           // axial boundary friction force [N]
  double power_hyd_W = 0.0;              // int |tau U| dA [W]
  double power_bdy_W = 0.0;              // int f p_c |U| dA [W]
  double contact_work_rate_N_m_s = 0.0;  // int p_c |U| dA (Archard integrand) [W]
  double head_land_flow_m3_s = 0.0;      // towards the groove (skirt) positive [m^3/s]
  // Mass-conserving cavitation: the oil flows into and out of the film through
  // its boundaries (land ends, groove, patch edges), both halves [m^3/s].
  double oil_in_m3_s = 0.0, oil_out_m3_s = 0.0;
  double min_film_m = 0.0;
  double min_film_xi_m = 0.0;
  double min_film_theta_rad = 0.0;
  bool ok = true;  // false: the cavitation iteration failed
};

class PistonFilm {
 public:
  explicit PistonFilm(const PistonModelOptions& options, const MeshOptions& mesh_options);

  // Loads at pose q with rates v, sliding velocity U [m/s] and head gauge
  // pressure p_head [Pa]. Jacobians only when `jacobian` is true.
  const FilmLoad& evaluate(const Pose& q, const Pose& rate, double U, double p_head, bool jacobian);

  // The length of the piston from the skirt end that is outside the bore at
  // the next evaluations [m] (0: the whole piston in the bore; clamped to
  // [0, L]). Outside the bore there is no film: the land there carries no
  // load, contact or shear, and the nodes there are held at p = 0 (the shell
  // pressure) in the Reynolds problem. The land area of the control volume the
  // bore's edge cuts counts with its covered part. Cheap when unchanged.
  void set_uncovered_length(double uncovered_m);
  double uncovered_length_m() const { return uncovered_m_; }

  // Adds the Jacobians d_pose, d_rate to the last evaluation (a no-op if it has
  // them): two adjoint back-substitutions with the factorisation of that pose.
  const FilmLoad& add_jacobian();

  const FilmLoad& last_load() const { return load_; }
  // Film evaluations (Reynolds solves) and Jacobians computed since construction.
  long evaluations() const { return evaluations_; }
  long jacobians() const { return jacobians_; }
  const PistonMesh& mesh() const { return *mesh_; }
  const ReynoldsSolver& reynolds() const { return *reynolds_; }
  // The pressure of the last evaluation at every node [Pa, gauge] and its
  // cavitation margins (ReynoldsSolver::complementarity_margin, or
  // MassConservingReynolds's with mass-conserving cavitation).
  const Eigen::VectorXd& pressure() const;
  const Eigen::VectorXd& complementarity_margin() const;

  // Mass-conserving cavitation (ModelOptions::cavitation): the film content
  // r m of every node is a state carried from step to step. The time term of
  // the next evaluations is the difference formula
  //   d(r m)/dt ~ (c[0] C_now + c[1] C_n + c[2] C_{n-1}) / dt
  // with the contents C_n, C_{n-1} of the last two committed steps
  // (set_time_step); commit_step() makes the last evaluation's content the
  // newest. start_contents() sets C_{n-1}, C_n of a step's history from the
  // film fractions kept at the last two commits and the films at the poses
  // q_prev, q (at first all full: r = 1). No-ops with the other models.
  bool mass_conserving() const { return jfo_ != nullptr; }
  void set_time_step(const double* c, double dt_s);  // c: 3 coefficients
  void commit_step();
  void start_contents(const Pose& q_prev, const Pose& q);
  // The committed contents C_{n-1}, C_n per node [m] and both halves' land
  // areas of the unknowns (0 elsewhere) [m^2]: volume = sum area * C.
  const Eigen::VectorXd& content_previous() const { return content_prev_; }
  const Eigen::VectorXd& content_current() const { return content_now_; }
  const Eigen::VectorXd& content_areas() const { return content_area2_; }
  // The film fractions r_{n-1}, r_n kept at the last two commits, from which
  // start_contents() builds a cycle's starting contents: with the poses, the
  // film's part of the periodic state. set_fractions() replaces them (each of
  // node_count() values in [0, 1]; 1 at Dirichlet and vented nodes).
  const Eigen::VectorXd& fraction_previous() const { return fraction_prev_; }
  const Eigen::VectorXd& fraction_current() const { return fraction_now_; }
  void set_fractions(const Eigen::VectorXd& previous, const Eigen::VectorXd& current);
  // The contents and fractions of the last two commits, to take a step in
  // substeps (each committed) and give the step its own history after them:
  // restore() puts a saved history back; after the substeps,
  // forget_substeps(before) keeps the newest commit and makes `before`'s
  // newest the one before it again.
  struct CommittedHistory {
    Eigen::VectorXd content_prev, content_now, fraction_prev, fraction_now;
  };
  CommittedHistory committed_history() const;
  void restore(const CommittedHistory& history);
  void forget_substeps(const CommittedHistory& before);
  const MassConservingReynolds* mass_conserving_solver() const { return jfo_.get(); }
  // Of the last evaluation, per node: the film h of the land surface [m] (the
  // groove's depth not added) and the asperity contact pressure p_c [Pa] (0
  // where there is no land).
  const Eigen::VectorXd& films() const { return h_; }
  const Eigen::VectorXd& contact_pressures() const { return pc_; }
  // Of the last evaluation, per node: the axial viscous traction tau_z of the
  // oil on the piston [Pa], positive towards the head, on the land (Couette and,
  // with ModelOptions::poiseuille_shear, Poiseuille part) and on the groove
  // floor (-mu U / (h_eff + depth), at the groove's edge nodes); 0 where the
  // node has no such surface in the bore. Weighted with both halves' covered
  // areas they sum to FilmLoad::friction_hyd_N. Sizes the outputs to the nodes.
  void axial_shear_stresses(Eigen::VectorXd& land_Pa, Eigen::VectorXd& groove_Pa) const;
  // Nodes x 2: the film force and moment (F_h, M_h) per unit pressure at each
  // node [m^2, m^3], both halves (0 off the lands): G_h = W^T p.
  const Eigen::MatrixXd& pressure_weights() const { return pressure_weights_; }
  // The change of the Reynolds system's own (unclipped) pressure at every node,
  // to first order, for a change dq of the pose and drate of the rates from the
  // last evaluation (ReynoldsSolver::system_change). No heap allocation once
  // sized.
  const Eigen::VectorXd& system_pressure_change(const Pose& dq, const Pose& drate);
  // Film at the pose at axial position xi and angle theta [m].
  double film(const Pose& q, double xi, double theta) const;

 private:
  // pressure_weights_ and weights_ from the (covered) land areas.
  void refresh_pressure_weights();
  // The smoothly floored films of the solver in use.
  const Eigen::VectorXd& effective_films() const;

  PistonModelOptions options_;
  std::unique_ptr<PistonMesh> mesh_;
  FilmFactorModel factors_;
  AsperityContact contact_;
  std::unique_ptr<ReynoldsSolver> reynolds_;
  std::unique_ptr<MassConservingReynolds> jfo_;  // mass-conserving cavitation only
  // Its committed contents and fractions (C_n, C_{n-1}; r_n, r_{n-1}), the
  // time term's history and coefficient, the areas of the balance.
  Eigen::VectorXd content_now_, content_prev_, fraction_now_, fraction_prev_, history_;
  Eigen::VectorXd content_area2_;
  double kappa_ = 0.0;
  Eigen::MatrixXd direction_;     // nodes x 2: dh/d(x_cm, phi) = dhdot/d(x_cm', phi')
  Eigen::VectorXd centred_film_;  // per node: h_0, the film of the centred piston
  Eigen::VectorXd h_, hdot_, pc_, dpc_;
  Eigen::VectorXd change_dh_, change_dhdot_, change_dp_;  // system_pressure_change
  // Nodes x 2: the (F_h, M_h) weights of the nodal pressure, both halves (0 off
  // the lands), fixed by the mesh; weights_ adds the Poiseuille moment's stencil.
  Eigen::MatrixXd pressure_weights_, weights_;
  Eigen::MatrixXd functional_;  // 2 x 4: d(F_h, M_h + M_f,poiseuille)/d(pose, rate)
  struct Gradient {             // dp/dxi at a node = w_lo p_lo + w_self p + w_hi p_hi [1/m]
    int lo = -1, hi = -1;
    double w_lo = 0.0, w_self = 0.0, w_hi = 0.0;
  };
  std::vector<Gradient> gradient_;
  Eigen::VectorXd poiseuille_coef_;  // moment weight of dp/dxi per node (Jacobian)
  // Per node, fixed by the mesh: both halves' land area and the lateral arm
  // -R cos(theta) of an axial traction (sign of M_f); the nodes with groove area.
  Eigen::VectorXd land_area2_, arm_;
  std::vector<int> groove_nodes_;
  // Both halves' land and groove areas of the whole piston in the bore;
  // land_area2_, groove_area2_ and the pressure weights are their covered
  // parts (set_uncovered_length).
  Eigen::VectorXd full_land_area2_, full_groove_area2_, groove_area2_;
  double uncovered_m_ = 0.0;
  std::vector<char> vented_;           // per node: outside the bore (Reynolds p = 0)
  double sliding_velocity_m_s_ = 0.0;  // U of the last evaluation
  // Per node and evaluation, read by the vectorised load loop (0 where the land
  // area is 0): the Couette shear factor and its derivative (average model),
  // the Poiseuille shear and its moment derivative (poiseuille_shear).
  Eigen::VectorXd shear_factor_, shear_factor_d_, tau_p_, dmf_p_;
  FilmLoad load_;
  // Parts of the Jacobian gathered during evaluate(): contact and friction.
  Eigen::Matrix2d dgc_ = Eigen::Matrix2d::Zero();
  Eigen::Vector2d dmf_dq_ = Eigen::Vector2d::Zero();
  bool jacobian_ready_ = false;
  long evaluations_ = 0, jacobians_ = 0;
};

}  // namespace pistonopt
