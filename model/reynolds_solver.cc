#include "model/reynolds_solver.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace pistonopt {

ReynoldsSolver::ReynoldsSolver(const PistonMesh& mesh, const FilmFactorModel& factors,
                               const ReynoldsOptions& options)
    : mesh_(mesh), factors_(factors), options_(options) {
  const int n = mesh.node_count();
  unknown_of_.assign(static_cast<size_t>(n), -1);
  for (int k = 0; k < n; ++k) {
    if (!mesh.is_dirichlet()[static_cast<size_t>(k)]) {
      unknown_of_[static_cast<size_t>(k)] = static_cast<int>(free_nodes_.size());
      free_nodes_.push_back(k);
    }
  }
  const int nu = unknowns();
  if (nu == 0) throw std::invalid_argument("ReynoldsSolver: the mesh has no unknowns");
  if (options_.linear_solver == LinearSolverKind::banded_ldlt) {
    renumber_banded();
  } else {
    renumber_fill_reducing();
  }
  wedge_geometry_.assign(static_cast<size_t>(nu), 0.0);
  faces_of_unknown_.assign(static_cast<size_t>(nu), {});

  const double R = mesh.radius_m();
  const int nx = mesh.axial_count();
  // A face between nodes a and b (b east of a for axial faces) with the
  // geometric factor of its conductance; faces between two Dirichlet nodes are
  // not needed.
  auto add_face = [&](int a, int b, bool axial, double geometry) {
    Face f;
    f.a = a;
    f.b = b;
    f.ua = unknown_of_[static_cast<size_t>(a)];
    f.ub = unknown_of_[static_cast<size_t>(b)];
    f.axial = axial;
    f.geometry = geometry;
    if (f.ua >= 0 || f.ub >= 0) faces_.push_back(f);
  };
  for (int p = 0; p < static_cast<int>(mesh.patches().size()); ++p) {
    const auto& patch = mesh.patches()[static_cast<size_t>(p)];
    for (int i = 0; i < nx; ++i) {
      for (int j = 0; j < patch.n_theta; ++j) {
        const int a = mesh.node(p, i, j);
        const int ua = unknown_of_[static_cast<size_t>(a)];
        if (ua >= 0) wedge_geometry_[static_cast<size_t>(ua)] = R * mesh.theta_extent(p, j);
        if (i + 1 < nx) {
          add_face(a, mesh.node(p, i + 1, j), true,
                   R * mesh.theta_extent(p, j) / (mesh.xi()[i + 1] - mesh.xi()[i]));
        }
        if (j + 1 < patch.n_theta) {
          add_face(a, mesh.node(p, i, j + 1), false, mesh.axial_extent(i) / (R * patch.dtheta_rad));
        }
      }
    }
  }

  // Fixed sparsity pattern: analysed once.
  std::vector<Eigen::Triplet<double>> triplets;
  for (int u = 0; u < nu; ++u) triplets.emplace_back(u, u, 1.0);
  for (const Face& f : faces_) {
    if (f.ua >= 0 && f.ub >= 0) {
      triplets.emplace_back(f.ua, f.ub, 1.0);
      triplets.emplace_back(f.ub, f.ua, 1.0);
    }
  }
  matrix_.resize(nu, nu);
  matrix_.setFromTriplets(triplets.begin(), triplets.end());
  matrix_.makeCompressed();
  auto offset = [&](int r, int c) {
    return static_cast<int>(&matrix_.coeffRef(r, c) - matrix_.valuePtr());
  };
  for (size_t k = 0; k < faces_.size(); ++k) {
    Face& f = faces_[k];
    if (f.ua >= 0) {
      f.aa = offset(f.ua, f.ua);
      faces_of_unknown_[static_cast<size_t>(f.ua)].push_back(static_cast<int>(k));
    }
    if (f.ub >= 0) {
      f.bb = offset(f.ub, f.ub);
      faces_of_unknown_[static_cast<size_t>(f.ub)].push_back(static_cast<int>(k));
    }
    if (f.ua >= 0 && f.ub >= 0) {
      f.ab = offset(f.ua, f.ub);
      f.ba = offset(f.ub, f.ua);
    }
  }
  if (options_.linear_solver == LinearSolverKind::banded_ldlt) {
    band_.analyze_pattern(matrix_);
  } else {
    ldlt_.analyzePattern(matrix_);
  }
  full_values_.assign(static_cast<size_t>(matrix_.nonZeros()), 0.0);

  rhs_.setZero(nu);
  squeeze_factor_.setOnes(nu);
  squeeze_rate_.setZero(nu);
  full_rhs_.setZero(nu);
  x_.setZero(nu);
  p_.setZero(n);
  p_system_.setZero(n);
  margin_.setConstant(n, std::numeric_limits<double>::max());
  face_wedge_a_.assign(faces_.size(), 0.0);
  face_wedge_b_.assign(faces_.size(), 0.0);
  for (size_t k = 0; k < faces_.size(); ++k) {
    const Face& f = faces_[k];
    if (f.ua >= 0) face_wedge_a_[k] = wedge_geometry_[static_cast<size_t>(f.ua)];
    if (f.ub >= 0) face_wedge_b_[k] = wedge_geometry_[static_cast<size_t>(f.ub)];
  }
  face_k_.setZero(static_cast<Eigen::Index>(faces_.size()));
  face_dk_.setZero(static_cast<Eigen::Index>(faces_.size()));
  face_wedge_d_.setZero(static_cast<Eigen::Index>(faces_.size()));
  h_eff_.setZero(n);
  h_eff_d_.setZero(n);
  cavitated_.assign(static_cast<size_t>(n), 0);
  active_.assign(static_cast<size_t>(nu), 0);
  new_active_.assign(static_cast<size_t>(nu), 0);
}

void ReynoldsSolver::renumber_fill_reducing() {
  // Number the unknowns in approximate-minimum-degree order once, so the
  // factorisation runs in natural order (no permutation of the matrix and of
  // every right-hand side at each solve).
  const int nu = unknowns();
  const int nx = mesh_.axial_count();
  std::vector<Eigen::Triplet<double>> t;
  auto link = [&](int a, int b) {
    const int ua = unknown_of_[static_cast<size_t>(a)], ub = unknown_of_[static_cast<size_t>(b)];
    if (ua >= 0 && ub >= 0) {
      t.emplace_back(ua, ub, 1.0);
      t.emplace_back(ub, ua, 1.0);
    }
  };
  for (int p = 0; p < static_cast<int>(mesh_.patches().size()); ++p) {
    const int nt = mesh_.patches()[static_cast<size_t>(p)].n_theta;
    for (int i = 0; i < nx; ++i) {
      for (int j = 0; j < nt; ++j) {
        if (i + 1 < nx) link(mesh_.node(p, i, j), mesh_.node(p, i + 1, j));
        if (j + 1 < nt) link(mesh_.node(p, i, j), mesh_.node(p, i, j + 1));
      }
    }
  }
  for (int u = 0; u < nu; ++u) t.emplace_back(u, u, 1.0);
  Eigen::SparseMatrix<double> pattern(nu, nu);
  pattern.setFromTriplets(t.begin(), t.end());
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> perm;
  Eigen::AMDOrdering<int> amd;
  amd(pattern.selfadjointView<Eigen::Lower>(), perm);
  // perm maps new index -> old index (Eigen's convention: P^-1 applied to A).
  std::vector<int> renumbered(static_cast<size_t>(nu));
  for (int k = 0; k < nu; ++k)
    renumbered[static_cast<size_t>(k)] = free_nodes_[static_cast<size_t>(perm.indices()[k])];
  free_nodes_ = renumbered;
  for (int k = 0; k < nu; ++k)
    unknown_of_[static_cast<size_t>(free_nodes_[static_cast<size_t>(k)])] = k;
}

void ReynoldsSolver::renumber_banded() {
  // Connected blocks of unknowns (patch x land), each numbered line by line
  // along its shorter grid direction: the half bandwidth is the number of
  // unknowns on that side, and no coupling crosses a block.
  const int nu = unknowns();
  const int nx = mesh_.axial_count();
  struct Key {
    int p = 0, i = 0, j = 0, block = -1;
  };
  std::vector<Key> key(static_cast<size_t>(nu));
  std::vector<std::vector<int>> neighbours(static_cast<size_t>(nu));
  for (int p = 0; p < static_cast<int>(mesh_.patches().size()); ++p) {
    const int nt = mesh_.patches()[static_cast<size_t>(p)].n_theta;
    for (int i = 0; i < nx; ++i) {
      for (int j = 0; j < nt; ++j) {
        const int u = unknown_of_[static_cast<size_t>(mesh_.node(p, i, j))];
        if (u < 0) continue;
        key[static_cast<size_t>(u)] = {p, i, j, -1};
        auto link = [&](int other_node) {
          const int v = unknown_of_[static_cast<size_t>(other_node)];
          if (v < 0) return;
          neighbours[static_cast<size_t>(u)].push_back(v);
          neighbours[static_cast<size_t>(v)].push_back(u);
        };
        if (i + 1 < nx) link(mesh_.node(p, i + 1, j));
        if (j + 1 < nt) link(mesh_.node(p, i, j + 1));
      }
    }
  }
  int blocks = 0;
  std::vector<int> stack;
  for (int s = 0; s < nu; ++s) {
    if (key[static_cast<size_t>(s)].block >= 0) continue;
    key[static_cast<size_t>(s)].block = blocks;
    stack.assign(1, s);
    while (!stack.empty()) {
      const int u = stack.back();
      stack.pop_back();
      for (int v : neighbours[static_cast<size_t>(u)]) {
        if (key[static_cast<size_t>(v)].block < 0) {
          key[static_cast<size_t>(v)].block = blocks;
          stack.push_back(v);
        }
      }
    }
    ++blocks;
  }
  // Extent of each block in i and j: number along the shorter one.
  std::vector<int> imin(static_cast<size_t>(blocks), 1 << 30),
      imax(static_cast<size_t>(blocks), -1), jmin = imin, jmax = imax;
  for (const Key& k : key) {
    const auto b = static_cast<size_t>(k.block);
    imin[b] = std::min(imin[b], k.i);
    imax[b] = std::max(imax[b], k.i);
    jmin[b] = std::min(jmin[b], k.j);
    jmax[b] = std::max(jmax[b], k.j);
  }
  std::vector<int> order(static_cast<size_t>(nu));
  for (int u = 0; u < nu; ++u) order[static_cast<size_t>(u)] = u;
  auto sort_key = [&](int u) {
    const Key& k = key[static_cast<size_t>(u)];
    const auto b = static_cast<size_t>(k.block);
    const bool theta_fastest = jmax[b] - jmin[b] <= imax[b] - imin[b];
    return std::array<int, 3>{k.block, theta_fastest ? k.i : k.j, theta_fastest ? k.j : k.i};
  };
  std::sort(order.begin(), order.end(), [&](int a, int b) { return sort_key(a) < sort_key(b); });
  std::vector<int> renumbered(static_cast<size_t>(nu));
  for (int k = 0; k < nu; ++k) {
    renumbered[static_cast<size_t>(k)] =
        free_nodes_[static_cast<size_t>(order[static_cast<size_t>(k)])];
  }
  free_nodes_ = renumbered;
  for (int k = 0; k < nu; ++k)
    unknown_of_[static_cast<size_t>(free_nodes_[static_cast<size_t>(k)])] = k;
}

bool ReynoldsSolver::factorize_matrix() {
  if (options_.linear_solver == LinearSolverKind::banded_ldlt) return band_.factorize(matrix_);
  ldlt_.factorize(matrix_);
  return ldlt_.info() == Eigen::Success;
}

void ReynoldsSolver::solve_in_place(Eigen::VectorXd& x) const {
  if (options_.linear_solver == LinearSolverKind::banded_ldlt) {
    band_.solve_in_place(x);
  } else {
    x = ldlt_.solve(x);
  }
}

void ReynoldsSolver::solve_in_place(Eigen::MatrixXd& x) const {
  if (options_.linear_solver == LinearSolverKind::banded_ldlt) {
    band_.solve_in_place(x);
  } else {
    x = ldlt_.solve(x);
  }
}

double ReynoldsSolver::effective_film(double h) const {
  const double d = options_.film_floor_m;
  return 0.5 * (h + std::sqrt(h * h + d * d));
}

double ReynoldsSolver::effective_film_derivative(double h) const {
  const double d = options_.film_floor_m;
  return 0.5 * (1.0 + h / std::sqrt(h * h + d * d));
}

void ReynoldsSolver::assemble(const Eigen::VectorXd& h, const Eigen::VectorXd& hdot, double U,
                              double p_head) {
  // The floor and its derivative at every node from one square root each,
  // sqrt(h^2 + delta^2) held in h_eff_d_ meanwhile (element-wise packet
  // arithmetic: the values of effective_film and effective_film_derivative).
  const double delta = options_.film_floor_m;
  h_eff_d_ = (h.array().square() + delta * delta).sqrt();
  h_eff_ = 0.5 * (h.array() + h_eff_d_.array());
  h_eff_d_ = 0.5 * (1.0 + h.array() / h_eff_d_.array());
  const double mu = options_.viscosity_Pa_s;
  const auto& frac = mesh_.dirichlet_fraction();
  std::fill(full_values_.begin(), full_values_.end(), 0.0);
  full_rhs_.setZero();
  // Standard Reynolds: every factor at its smooth-surface value (FilmFactorModel),
  // without the calls.
  const bool standard = factors_.model() == ReynoldsModel::standard;
  for (size_t k = 0; k < faces_.size(); ++k) {
    const Face& f = faces_[k];
    const double hf = 0.5 * (h_eff_[f.a] + h_eff_[f.b]);
    const FactorValue phi = standard  ? FactorValue{1.0, 0.0}
                            : f.axial ? factors_.pressure_flow_xi(hf)
                                      : factors_.pressure_flow_theta(hf);
    const double h3 = hf * hf * hf;
    const double kf = f.geometry * phi.value * h3;
    face_k_[static_cast<Eigen::Index>(k)] = kf;
    face_dk_[static_cast<Eigen::Index>(k)] =
        f.geometry * (phi.derivative * h3 + 3.0 * phi.value * hf * hf);
    if (f.ua >= 0) full_values_[static_cast<size_t>(f.aa)] += kf;
    if (f.ub >= 0) full_values_[static_cast<size_t>(f.bb)] += kf;
    if (f.ua >= 0 && f.ub >= 0) {
      full_values_[static_cast<size_t>(f.ab)] -= kf;
      full_values_[static_cast<size_t>(f.ba)] -= kf;
    } else if (f.ua >= 0) {
      full_rhs_[f.ua] += kf * frac[static_cast<size_t>(f.b)] * p_head;
    } else {
      full_rhs_[f.ub] += kf * frac[static_cast<size_t>(f.a)] * p_head;
    }
    if (f.axial) {
      // -d/dxi(...) = 6 mu U d(h_T - sigma phi_s)/dxi: face values east minus west.
      const FactorValue gap = standard ? FactorValue{hf, 1.0} : factors_.mean_gap(hf);
      const FactorValue shear = standard ? FactorValue{0.0, 0.0} : factors_.shear_flow(hf);
      const double g = gap.value - shear.value;
      face_wedge_d_[static_cast<Eigen::Index>(k)] = gap.derivative - shear.derivative;
      if (f.ua >= 0) full_rhs_[f.ua] += 6.0 * mu * U * wedge_geometry_[f.ua] * g;
      if (f.ub >= 0) full_rhs_[f.ub] -= 6.0 * mu * U * wedge_geometry_[f.ub] * g;
    }
  }
  const auto& area = mesh_.land_area();
  for (int u = 0; u < unknowns(); ++u) {
    const int node = free_nodes_[static_cast<size_t>(u)];
    // d(h_T)/dt = (dh_T/dh) dh/dt, the factor taken at the floored film.
    squeeze_factor_[u] = standard ? 1.0 : factors_.mean_gap(h_eff_[node]).derivative;
    squeeze_rate_[u] = hdot[node];
    full_rhs_[u] -= 12.0 * mu * area[static_cast<size_t>(node)] * squeeze_factor_[u] * hdot[node];
  }
  U_ = U;
}

bool ReynoldsSolver::factorize_with_active_set() {
  const int nu = unknowns();
  double* values = matrix_.valuePtr();
  const bool lcp = options_.cavitation == CavitationModel::reynolds;
  if (!lcp) std::fill(active_.begin(), active_.end(), 0);
  double fscale = 0.0;
  for (int u = 0; u < nu; ++u) fscale = std::max(fscale, std::abs(full_rhs_[u]));
  const double ftol = 1e-13 * fscale;
  bool restarted = false;
  for (int it = 0; it < options_.max_active_set_iterations; ++it) {
    std::copy(full_values_.begin(), full_values_.end(), values);
    rhs_ = full_rhs_;
    for (int u = 0; u < nu; ++u) {
      if (!active_[static_cast<size_t>(u)]) continue;
      rhs_[u] = 0.0;
      for (int fk : faces_of_unknown_[static_cast<size_t>(u)]) {
        const Face& f = faces_[static_cast<size_t>(fk)];
        if (f.ab >= 0) {
          values[f.ab] = 0.0;
          values[f.ba] = 0.0;
        }
      }
    }
    if (!factorize_matrix()) return false;
    x_ = rhs_;
    solve_in_place(x_);
    last_iterations_ = it + 1;
    if (!lcp) {
      for (int u = 0; u < nu; ++u) margin_[free_nodes_[static_cast<size_t>(u)]] = x_[u];
      return true;
    }
    double pscale = 0.0;
    for (int u = 0; u < nu; ++u) pscale = std::max(pscale, std::abs(x_[u]));
    const double ptol = 1e-13 * pscale;
    bool changed = false;
    for (int u = 0; u < nu; ++u) {
      char next;
      if (!active_[static_cast<size_t>(u)]) {
        next = x_[u] < -ptol ? 1 : 0;
        margin_[free_nodes_[static_cast<size_t>(u)]] = x_[u];
      } else {
        // Multiplier w_u = (A p - f)_u with p_u = 0.
        double w = -full_rhs_[u];
        for (int fk : faces_of_unknown_[static_cast<size_t>(u)]) {
          const Face& f = faces_[static_cast<size_t>(fk)];
          const int other = f.ua == u ? f.ub : f.ua;
          if (other >= 0 && !active_[static_cast<size_t>(other)]) {
            w -= face_k_[fk] * x_[other];
          }
        }
        next = w > -ftol ? 1 : 0;
        margin_[free_nodes_[static_cast<size_t>(u)]] = -w;
      }
      new_active_[static_cast<size_t>(u)] = next;
      changed = changed || next != active_[static_cast<size_t>(u)];
    }
    if (!changed) return true;
    active_.swap(new_active_);
    if (!restarted && it + 1 == options_.max_active_set_iterations / 2) {
      // Warm start failed to settle: restart from the unconstrained solution.
      std::fill(active_.begin(), active_.end(), 0);
      restarted = true;
    }
  }
  return false;
}

void ReynoldsSolver::expand_solution(double p_head) {
  const auto& frac = mesh_.dirichlet_fraction();
  std::fill(cavitated_.begin(), cavitated_.end(), 0);
  for (int k = 0; k < mesh_.node_count(); ++k) {
    const int u = unknown_of_[static_cast<size_t>(k)];
    if (u < 0) {
      p_[k] = frac[static_cast<size_t>(k)] * p_head;
      p_system_[k] = p_[k];
    } else if (active_[static_cast<size_t>(u)] || x_[u] < 0.0) {
      p_[k] = 0.0;
      p_system_[k] = active_[static_cast<size_t>(u)] ? 0.0 : x_[u];
      cavitated_[static_cast<size_t>(k)] = 1;
    } else {
      p_[k] = x_[u];
      p_system_[k] = x_[u];
    }
  }
}

bool ReynoldsSolver::solve(const Eigen::VectorXd& h, const Eigen::VectorXd& hdot, double U,
                           double p_head) {
  assemble(h, hdot, U, p_head);
  const bool ok = factorize_with_active_set();
  expand_solution(p_head);
  return ok;
}

Eigen::MatrixXd ReynoldsSolver::gap_derivative(const Eigen::MatrixXd& dh) const {
  Eigen::MatrixXd dp;
  derivatives(dh, Eigen::MatrixXd(dh.rows(), 0), dp);
  return dp;
}

Eigen::MatrixXd ReynoldsSolver::squeeze_derivative(const Eigen::MatrixXd& dhdot) const {
  Eigen::MatrixXd dp;
  derivatives(Eigen::MatrixXd(dhdot.rows(), 0), dhdot, dp);
  return dp;
}

void ReynoldsSolver::derivatives(const Eigen::MatrixXd& dh, const Eigen::MatrixXd& dhdot,
                                 Eigen::MatrixXd& dp) const {
  const int nu = unknowns();
  const Eigen::Index ng = dh.cols(), ns = dhdot.cols(), nc = ng + ns;
  const double mu = options_.viscosity_Pa_s;
  work_rhs_.resize(nu, nc);
  work_rhs_.setZero();
  // The linear system's own solution (unclipped for half-Sommerfeld).
  auto system_p = [&](int node) {
    const int u = unknown_of_[static_cast<size_t>(node)];
    if (u < 0) return p_[node];
    return active_[static_cast<size_t>(u)] ? 0.0 : x_[u];
  };
  // Film directions: df - dA p, with dA from the face conductances and df from
  // the wedge term, both through the face film.
  for (size_t k = 0; k < faces_.size(); ++k) {
    const Face& f = faces_[k];
    const auto ki = static_cast<Eigen::Index>(k);
    const double dpa = system_p(f.a) - system_p(f.b);
    const double dT = f.axial ? face_wedge_d_[ki] : 0.0;
    const double wa = f.ua >= 0 ? wedge_geometry_[static_cast<size_t>(f.ua)] : 0.0;
    const double wb = f.ub >= 0 ? wedge_geometry_[static_cast<size_t>(f.ub)] : 0.0;
    for (Eigen::Index c = 0; c < ng; ++c) {
      const double dhf = 0.5 * (h_eff_d_[f.a] * dh(f.a, c) + h_eff_d_[f.b] * dh(f.b, c));
      const double dk = face_dk_[ki] * dhf;
      const double dw = f.axial ? 6.0 * mu * U_ * dT * dhf : 0.0;
      if (f.ua >= 0) work_rhs_(f.ua, c) += -dk * dpa + wa * dw;
      if (f.ub >= 0) work_rhs_(f.ub, c) += dk * dpa - wb * dw;
    }
  }
  // The squeeze term through dh_T/dh (average model only).
  const auto& area = mesh_.land_area();
  if (factors_.model() == ReynoldsModel::average) {
    for (int u = 0; u < nu; ++u) {
      const int node = free_nodes_[static_cast<size_t>(u)];
      const double g = -12.0 * mu * area[static_cast<size_t>(node)] * squeeze_rate_[u] *
                       factors_.mean_gap_curvature(h_eff_[node]) * h_eff_d_[node];
      for (Eigen::Index c = 0; c < ng; ++c) work_rhs_(u, c) += g * dh(node, c);
    }
  }
  // Squeeze directions.
  for (int u = 0; u < nu; ++u) {
    const int node = free_nodes_[static_cast<size_t>(u)];
    const double g = -12.0 * mu * area[static_cast<size_t>(node)] * squeeze_factor_[u];
    for (Eigen::Index c = 0; c < ns; ++c) work_rhs_(u, ng + c) = g * dhdot(node, c);
  }
  for (int u = 0; u < nu; ++u) {
    if (active_[static_cast<size_t>(u)]) work_rhs_.row(u).setZero();
  }
  work_x_.resize(nu, nc);
  work_x_ = work_rhs_;
  solve_in_place(work_x_);
  dp.resize(mesh_.node_count(), nc);
  dp.setZero();
  for (int u = 0; u < nu; ++u) {
    const int node = free_nodes_[static_cast<size_t>(u)];
    if (!cavitated_[static_cast<size_t>(node)]) dp.row(node) = work_x_.row(u);
  }
}

void ReynoldsSolver::derivative_functionals(const Eigen::MatrixXd& weights,
                                            const Eigen::MatrixXd& dh, const Eigen::MatrixXd& dhdot,
                                            Eigen::MatrixXd& out) const {
  const int nu = unknowns();
  const int n = mesh_.node_count();
  const Eigen::Index m = weights.cols(), ng = dh.cols(), ns = dhdot.cols();
  const double mu = options_.viscosity_Pa_s;
  work_rhs_.resize(nu, m);
  for (Eigen::Index i = 0; i < m; ++i) {
    for (int u = 0; u < nu; ++u) {
      const int node = free_nodes_[static_cast<size_t>(u)];
      work_rhs_(u, i) = cavitated_[static_cast<size_t>(node)] ? 0.0 : weights(node, i);
    }
  }
  solve_in_place(work_rhs_);  // the adjoint fields lambda (A symmetric)
  // lambda at the nodes: 0 at Dirichlet nodes and at eliminated (active)
  // unknowns, whose rows carry no equation (their df - dA p is 0).
  work_lambda_.resize(n, m);
  work_lambda_.setZero();
  for (Eigen::Index i = 0; i < m; ++i) {
    for (int u = 0; u < nu; ++u) {
      if (!active_[static_cast<size_t>(u)]) {
        work_lambda_(free_nodes_[static_cast<size_t>(u)], i) = work_rhs_(u, i);
      }
    }
  }
  // Film directions: the face terms of derivatives() contracted with lambda,
  //   lambda_a (-dk dpa + w_a dw) + lambda_b (dk dpa - w_b dw),  dk, dw linear in
  // the face film dhf = (h'_a dh_a + h'_b dh_b) / 2, gathered into nodal weights.
  work_node_.resize(n, m);
  work_node_.setZero();
  const double six_mu_U = 6.0 * mu * U_;
  auto gather = [&](Eigen::Index i0, Eigen::Index count) {
    // count = 1 or 2 adjoint fields per pass over the faces.
    const double* lam0 = work_lambda_.col(i0).data();
    const double* lam1 = count > 1 ? work_lambda_.col(i0 + 1).data() : lam0;
    double* gamma0 = work_node_.col(i0).data();
    double* gamma1 = count > 1 ? work_node_.col(i0 + 1).data() : nullptr;
    for (size_t k = 0; k < faces_.size(); ++k) {
      const Face& f = faces_[k];
      const auto ki = static_cast<Eigen::Index>(k);
      const double kd = face_dk_[ki] * (p_system_[f.a] - p_system_[f.b]);
      const double wd = f.axial ? six_mu_U * face_wedge_d_[ki] : 0.0;
      const double wa = wd * face_wedge_a_[k], wb = wd * face_wedge_b_[k];
      const double ha = 0.5 * h_eff_d_[f.a], hb = 0.5 * h_eff_d_[f.b];
      const double beta0 = kd * (lam0[f.b] - lam0[f.a]) + wa * lam0[f.a] - wb * lam0[f.b];
      gamma0[f.a] += ha * beta0;
      gamma0[f.b] += hb * beta0;
      if (gamma1 != nullptr) {
        const double beta1 = kd * (lam1[f.b] - lam1[f.a]) + wa * lam1[f.a] - wb * lam1[f.b];
        gamma1[f.a] += ha * beta1;
        gamma1[f.b] += hb * beta1;
      }
    }
  };
  for (Eigen::Index i = 0; i < m; i += 2) gather(i, std::min<Eigen::Index>(2, m - i));
  const auto& area = mesh_.land_area();
  if (factors_.model() == ReynoldsModel::average) {
    for (int u = 0; u < nu; ++u) {
      const int node = free_nodes_[static_cast<size_t>(u)];
      const double g = -12.0 * mu * area[static_cast<size_t>(node)] * squeeze_rate_[u] *
                       factors_.mean_gap_curvature(h_eff_[node]) * h_eff_d_[node];
      for (Eigen::Index i = 0; i < m; ++i) work_node_(node, i) += g * work_lambda_(node, i);
    }
  }
  out.resize(m, ng + ns);
  for (Eigen::Index c = 0; c < ng; ++c) {
    for (Eigen::Index i = 0; i < m; ++i) out(i, c) = work_node_.col(i).dot(dh.col(c));
  }
  // Squeeze directions: out(i, ng + c) = sum_u g_u dhdot(node, c) lambda_i(node),
  // the two directions of a pass summed side by side (independent chains).
  for (Eigen::Index c = 0; c < ns; c += 2) {
    const bool two = c + 1 < ns;
    for (Eigen::Index i = 0; i < m; ++i) {
      const double* lam = work_lambda_.col(i).data();
      const double* s0 = dhdot.col(c).data();
      const double* s1 = two ? dhdot.col(c + 1).data() : s0;
      double sum0 = 0.0, sum1 = 0.0;
      for (int u = 0; u < nu; ++u) {
        const int node = free_nodes_[static_cast<size_t>(u)];
        const double g = -12.0 * mu * area[static_cast<size_t>(node)] * squeeze_factor_[u];
        sum0 += g * s0[node] * lam[node];
        sum1 += g * s1[node] * lam[node];
      }
      out(i, ng + c) = sum0;
      if (two) out(i, ng + c + 1) = sum1;
    }
  }
}

Eigen::VectorXd ReynoldsSolver::discrete_residual(const Eigen::VectorXd& p_nodes) const {
  Eigen::VectorXd w = Eigen::VectorXd::Zero(mesh_.node_count());
  for (size_t k = 0; k < faces_.size(); ++k) {
    const Face& f = faces_[k];
    const double flux = face_k_[static_cast<Eigen::Index>(k)] * (p_nodes[f.a] - p_nodes[f.b]);
    if (f.ua >= 0) w[f.a] += flux;
    if (f.ub >= 0) w[f.b] -= flux;
  }
  // full_rhs_ holds the Dirichlet couplings too; remove them, they are in the flux.
  for (size_t k = 0; k < faces_.size(); ++k) {
    const Face& f = faces_[k];
    const double kf = face_k_[static_cast<Eigen::Index>(k)];
    if (f.ua >= 0 && f.ub < 0) w[f.a] += kf * p_nodes[f.b];
    if (f.ub >= 0 && f.ua < 0) w[f.b] += kf * p_nodes[f.a];
  }
  for (int u = 0; u < unknowns(); ++u) w[free_nodes_[static_cast<size_t>(u)]] -= full_rhs_[u];
  return w;
}

}  // namespace pistonopt
