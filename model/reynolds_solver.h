// Finite-volume solver of the Reynolds equation on the piston's lubricated
// patches, in the piston frame (the bore slides at -U), gauge pressure:
//
//   d/dxi(phi_xi h^3 dp/dxi) + (1/R^2) d/dtheta(phi_theta h^3 dp/dtheta)
//       = -6 mu U d(h_T)/dxi + 6 mu U sigma d(phi_s)/dxi + 12 mu d(h_T)/dt
// (Reynolds 1886; average flow model of Patir & Cheng 1978 — the factors come
// from FilmFactorModel and are the smooth-surface values for the standard model)
//
// discretised conservatively on the non-uniform grid of PistonMesh: face
// conductances from the face-averaged film ((h_a + h_b)/2)^3, wedge term as the
// difference of face films, analytic squeeze rate at the node. After eliminating
// the Dirichlet nodes the matrix is symmetric positive definite and depends only
// on h: its sparsity pattern is analysed once, each pose is factorised
// numerically once and the factorisation serves the pressure and every
// derivative right-hand side. Factorisation (ReynoldsOptions::linear_solver):
// dense-band LDL^T with the unknowns numbered block by block along the shorter
// grid side (default, model/banded_ldlt.h), or Eigen's simplicial LDL^T in AMD
// order.
//
// The film entering conductance, wedge and the film factors is floored smoothly,
// h_eff = (h + sqrt(h^2 + delta^2)) / 2, so contact (h <= 0) keeps the matrix SPD.
//
// Cavitation:
//  - half_sommerfeld: solve, then set negative pressures to zero;
//  - reynolds (Swift-Stieber): the linear complementarity problem
//      p >= 0,  w = A p - f >= 0,  p w = 0
//    solved by a primal-dual active-set method (Hintermueller, Ito & Kunisch 2003),
//    warm-started from the previous active set. Cavitated nodes are eliminated
//    symmetrically inside the fixed pattern (explicit zeros), so no re-analysis.
//
// Derivatives: for a perturbation of the node films dh or of the squeeze rates
// dhdot the pressure perturbation at a fixed active set is
//   dp = A^-1 (df - dA p),
// one back-substitution per direction with the current factorisation; linear
// functionals w^T dp of it (the film force and moment) need one per functional
// by the adjoint, lambda = A^-1 w, w^T dp = lambda^T (df - dA p).
#pragma once

#include <Eigen/Core>
#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <vector>

#include "model/banded_ldlt.h"
#include "model/film_factors.h"
#include "model/piston_mesh.h"

namespace pistonopt {

struct ReynoldsOptions {
  CavitationModel cavitation = CavitationModel::reynolds;
  double viscosity_Pa_s = 0.002;  // mu [Pa s]
  double film_floor_m = 3e-8;     // delta of the smooth film floor [m]
  int max_active_set_iterations = 60;
  LinearSolverKind linear_solver = LinearSolverKind::banded_ldlt;
};

class ReynoldsSolver {
 public:
  ReynoldsSolver(const PistonMesh& mesh, const FilmFactorModel& factors,
                 const ReynoldsOptions& options);

  // Solves for the pressure at all nodes [Pa, gauge]. h: film at every node [m]
  // (raw, may be <= 0); hdot: dh/dt at every node [m/s]; U: piston sliding
  // velocity [m/s]; p_head: gauge pressure at the head end [Pa].
  // Returns false if the active-set iteration did not converge.
  bool solve(const Eigen::VectorXd& h, const Eigen::VectorXd& hdot, double U, double p_head);

  // Nodes held at p = 0 (gauge) at every later solve, besides the mesh's
  // Dirichlet nodes: the surface outside the bore, open to the shell. They are
  // eliminated like cavitated nodes inside the fixed pattern (cavitated() is
  // true there, the margin the largest double, the derivatives 0). One entry
  // per node; Dirichlet nodes ignored; all false: none.
  void set_vented(const std::vector<char>& vented_nodes);

  const Eigen::VectorXd& pressure() const { return p_; }
  // Nodes held at p = 0 by cavitation (all nodes; false at Dirichlet nodes).
  const std::vector<char>& cavitated() const { return cavitated_; }
  int active_set_iterations() const { return last_iterations_; }
  // Signed distance of every node to a change of the cavitated set at the last
  // solve: the linear system's pressure (half-Sommerfeld; Reynolds: at nodes
  // not held at 0) or minus the complementarity multiplier w (nodes held at 0);
  // the largest double at Dirichlet nodes. The loads are smooth in the pose
  // while no entry changes sign.
  const Eigen::VectorXd& complementarity_margin() const { return margin_; }

  // Pressure derivatives at the last solution. Each column of dh (node films) is
  // one direction; returns dp/d(direction) at all nodes (0 at Dirichlet and
  // cavitated nodes).
  Eigen::MatrixXd gap_derivative(const Eigen::MatrixXd& dh) const;
  Eigen::MatrixXd squeeze_derivative(const Eigen::MatrixXd& dhdot) const;
  // Both at once with one multi-column back-substitution: columns of `dp` are
  // dp/d(dh columns) followed by dp/d(dhdot columns). Reuses work arrays: no
  // heap allocation once the sizes are stable.
  void derivatives(const Eigen::MatrixXd& dh, const Eigen::MatrixXd& dhdot,
                   Eigen::MatrixXd& dp) const;
  // The change of the linear system's own solution (unclipped: the
  // half-Sommerfeld system pressure at cavitated nodes too; 0 at Dirichlet
  // nodes and eliminated unknowns) for the film change dh and the squeeze-rate
  // change dhdot together (at every node), at every node: one back-substitution.
  // No heap allocation once sized.
  void system_change(const Eigen::VectorXd& dh, const Eigen::VectorXd& dhdot,
                     Eigen::VectorXd& dp) const;

  // Linear functionals of the pressure derivatives by the adjoint method: with
  // weights W (nodes x m; cavitated and Dirichlet nodes do not count)
  //   out(i, c) = sum_k W(k, i) dp_k/d(direction c),
  // directions = the dh columns then the dhdot columns. Since the eliminated
  // matrix is symmetric, lambda_i = A^-1 W_i gives out(i, c) = lambda_i^T (df - dA p)_c:
  // m back-substitutions instead of one per direction, and no nodal dp. No heap
  // allocation once the sizes are stable.
  void derivative_functionals(const Eigen::MatrixXd& weights, const Eigen::MatrixXd& dh,
                              const Eigen::MatrixXd& dhdot, Eigen::MatrixXd& out) const;

  // The floored film and dh_eff/dh at every node of the last solve (the shear
  // integration reuses them instead of recomputing the floor).
  const Eigen::VectorXd& effective_films() const { return h_eff_; }
  const Eigen::VectorXd& effective_film_derivatives() const { return h_eff_d_; }

  // Smooth film floor used by the solver and the shear integration.
  double effective_film(double h) const;
  double effective_film_derivative(double h) const;

  // Residual w = A p - f of the discrete equation (before cavitation elimination)
  // at every node for the last assembled system and a nodal pressure field; 0 at
  // Dirichlet nodes. For the complementarity solution w = 0 where p > 0 and
  // w >= 0 where p = 0.
  Eigen::VectorXd discrete_residual(const Eigen::VectorXd& p_nodes) const;

  int unknowns() const { return static_cast<int>(free_nodes_.size()); }

  // The system of the last factorisation (upper triangle, unknowns in the
  // solver's numbering, cavitated unknowns eliminated) and its right-hand side:
  // for the linear-solver benchmarks and tests.
  const Eigen::SparseMatrix<double>& system_matrix() const { return matrix_; }
  const Eigen::VectorXd& system_rhs() const { return rhs_; }
  // The node of every unknown.
  const std::vector<int>& free_nodes() const { return free_nodes_; }

 private:
  // A face between nodes a and b (b east of a for axial faces, north for theta
  // faces) with at least one unknown: the cold paths (active set, residual,
  // nodal derivatives) go through these.
  struct Face {
    int a = 0, b = 0;      // node indices
    int ua = -1, ub = -1;  // unknown indices (-1: Dirichlet)
    int s = 0;             // index into the structured face arrays
    int ab = -1, ba = -1;  // offsets of the off-diagonal matrix values (both unknowns)
    bool axial = true;     // xi face or theta face
  };
  // A run of structured faces with nodes a = first_node + k, b = a + stride,
  // k < count, numbered first_face + k: the axial faces (stride n_theta) or the
  // theta faces (stride 1) of a patch. The face loops of the hot paths run over
  // these with no indirection; faces between two Dirichlet nodes and the
  // line-to-line pairs of a theta run are included and contribute exact zeros.
  struct FaceRun {
    int first_face = 0, first_node = 0, count = 0, stride = 1;
  };
  // Matrix scatter of a face between two unknowns: offsets of the values.
  struct InteriorFace {
    int s = 0, aa = 0, bb = 0, ab = 0, ba = 0;
  };
  // A face between an unknown and a Dirichlet node: the unknown's diagonal and
  // the Dirichlet node's fraction of p_head.
  struct BoundaryFace {
    int s = 0, diag = 0, u = 0;
    double fraction = 0.0;
  };
  // A wedge term of an axial face on the right-hand side of unknown u:
  // f_u += sign 6 mu U geometry g_s (sign +1 for the face's west node, -1 east).
  struct WedgeTerm {
    int s = 0, u = 0;
    double geometry = 0.0;
  };

  void renumber_fill_reducing();
  void renumber_banded();
  bool factorize_matrix();
  void solve_in_place(Eigen::VectorXd& x) const;
  void solve_in_place(Eigen::MatrixXd& x) const;
  void assemble(const Eigen::VectorXd& h, const Eigen::VectorXd& hdot, double U, double p_head);
  // The film part of df - dA p for the node film change dh, at the nodes
  // (work_change_node_), and from it the right-hand side of unknown u (with
  // the average model's squeeze term through dh_T/dh): the derivatives and
  // system_change share them.
  void film_change_at_nodes(const double* dh) const;
  double film_change_rhs(int u, const double* dh) const;
  bool factorize_with_active_set();
  void expand_solution(double p_head);
  // d/dh of the squeeze term 12 mu A dh_T/dt at unknown u through dh_T/dh
  // (average model; the gap derivative and the effective film of the last solve).
  double squeeze_gap_term(int u) const;

  const PistonMesh& mesh_;
  const FilmFactorModel& factors_;
  ReynoldsOptions options_;

  std::vector<int> free_nodes_;  // unknown -> node
  std::vector<int> unknown_of_;  // node -> unknown (-1: Dirichlet)
  std::vector<int> dirichlet_nodes_;
  std::vector<Face> faces_;
  std::vector<std::vector<int>> faces_of_unknown_;
  // Structured faces: the axial ones (all patches) first, then the theta ones.
  std::vector<FaceRun> face_runs_;
  int axial_faces_ = 0;
  std::vector<double> face_geometry_;  // conductance = geometry * phi * h_f^3
  // R dtheta_cv (the wedge geometry) of a structured axial face's nodes, 0 at
  // Dirichlet nodes.
  std::vector<double> face_wedge_a_, face_wedge_b_;
  std::vector<InteriorFace> interior_faces_;
  std::vector<BoundaryFace> boundary_faces_;
  std::vector<WedgeTerm> wedge_west_, wedge_east_;

  Eigen::SparseMatrix<double> matrix_;
  // Matrix values before cavitation elimination (Reynolds cavitation; with
  // half-Sommerfeld the matrix is assembled in place).
  std::vector<double> full_values_;
  // Upper + natural ordering: Eigen factorises the stored matrix in place (no
  // permuted copy per factorisation); the fill-reducing order is in the unknown
  // numbering (renumber_fill_reducing).
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Upper, Eigen::NaturalOrdering<int>>
      ldlt_;
  BandedLdlt band_;

  // Work arrays, sized once.
  // p_system_: the linear system's own solution at every node (unclipped for
  // half-Sommerfeld, 0 at eliminated unknowns, the Dirichlet value elsewhere).
  Eigen::VectorXd p_system_, margin_;
  // Per unknown: the squeeze coefficient -12 mu A dh_T/dh and dh/dt;
  // per structured face: film hf, conductance, its derivative, the wedge value
  // g and dg/dhf (axial faces).
  Eigen::VectorXd rhs_, full_rhs_, squeeze_coef_, squeeze_rate_, x_, p_, face_hf_, face_k_,
      face_dk_, face_wedge_g_, face_wedge_d_, h_eff_, h_eff_d_;
  std::vector<char> cavitated_, active_, new_active_;
  std::vector<char> vented_;  // per unknown: held at p = 0 (set_vented)
  bool any_vented_ = false;
  mutable Eigen::MatrixXd work_rhs_, work_x_, work_lambda_;
  mutable Eigen::VectorXd work_change_node_, work_change_face_, work_change_x_;
  double U_ = 0.0;
  int last_iterations_ = 0;
};

}  // namespace pistonopt
