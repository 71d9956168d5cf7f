// The interchangeable linear-algebra back-ends of the Reynolds solver
// (model/reynolds_solver.h, model/banded_ldlt.h) give the same answers:
//  - BandedLdlt against a dense LDL^T on SPD band matrices (bandwidths 1..40),
//    one and several right-hand sides; on a block-diagonal matrix (blocks of
//    unequal size and bandwidth, factorised two or four at a time and padded) bit
//    for bit the solutions of each block factorised alone, and the two-lane (SSE2)
//    and four-lane (AVX2) kernels bit for bit equal;
//  - ReynoldsSolver with every LinearSolverKind, for both cavitation models, on
//    the base-case piston at an eccentric, tilted, squeezing pose: the same
//    pressure field, cavitated set and pressure-derivative functionals;
//  - the adjoint derivative functionals against the direct derivatives
//    (one back-substitution per direction) they replace.
// Tolerances: all are direct solvers of an SPD system whose condition number is
// below ~1e7 at these grids, so the fields agree to ~1e-16 x 1e7; 1e-9 relative
// leaves a margin of 100.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <random>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "model/banded_ldlt.h"
#include "model/film_factors.h"
#include "model/piston_mesh.h"
#include "model/reynolds_solver.h"

namespace pistonopt {
namespace {

Eigen::SparseMatrix<double> random_band_spd(int n, int b, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = std::max(0, i - b); j < i; ++j) A(i, j) = A(j, i) = u(rng);
  }
  for (int i = 0; i < n; ++i) A(i, i) = 2.0 * b + 1.0 + u(rng);  // diagonally dominant
  Eigen::SparseMatrix<double> S = A.sparseView();
  Eigen::SparseMatrix<double> upper = S.triangularView<Eigen::Upper>();
  upper.makeCompressed();
  return upper;
}

class BandedLdltTest : public ::testing::TestWithParam<std::tuple<int, int>> {};

TEST_P(BandedLdltTest, MatchesDenseLdlt) {
  const auto [n, b] = GetParam();
  const Eigen::SparseMatrix<double> upper =
      random_band_spd(n, b, static_cast<unsigned>(n * 97 + b));
  BandedLdlt band;
  band.analyze_pattern(upper);
  EXPECT_EQ(band.bandwidth(), std::min(b, n - 1));
  ASSERT_TRUE(band.factorize(upper));
  const Eigen::MatrixXd A = Eigen::MatrixXd(upper).selfadjointView<Eigen::Upper>();
  Eigen::MatrixXd B = Eigen::MatrixXd::Random(n, 3);
  const Eigen::MatrixXd exact = A.ldlt().solve(B);
  Eigen::MatrixXd X = B;
  band.solve_in_place(X);
  EXPECT_LT((X - exact).norm(), 1e-12 * exact.norm());
  Eigen::VectorXd x = B.col(0);
  band.solve_in_place(x);
  EXPECT_LT((x - exact.col(0)).norm(), 1e-12 * exact.col(0).norm());
}

INSTANTIATE_TEST_SUITE_P(Sizes, BandedLdltTest,
                         ::testing::Values(std::tuple{1, 0}, std::tuple{5, 1}, std::tuple{40, 3},
                                           std::tuple{200, 10}, std::tuple{300, 31},
                                           std::tuple{300, 33}, std::tuple{120, 40}));

TEST(BandedLdlt, RejectsAnIndefiniteMatrix) {
  Eigen::SparseMatrix<double> upper = random_band_spd(20, 2, 7);
  upper.coeffRef(10, 10) = -1.0;
  BandedLdlt band;
  band.analyze_pattern(upper);
  EXPECT_FALSE(band.factorize(upper));
}

// Block diagonal of random SPD band blocks of the given (size, bandwidth): upper triangle.
Eigen::SparseMatrix<double> block_diagonal(const std::vector<std::tuple<int, int>>& blocks) {
  int n = 0;
  for (const auto& [rows, b] : blocks) n += rows;
  std::vector<Eigen::Triplet<double>> t;
  int first = 0;
  for (size_t k = 0; k < blocks.size(); ++k) {
    const auto [rows, b] = blocks[k];
    const Eigen::SparseMatrix<double> block =
        random_band_spd(rows, b, static_cast<unsigned>(k + 3));
    for (int c = 0; c < block.outerSize(); ++c) {
      for (Eigen::SparseMatrix<double>::InnerIterator it(block, c); it; ++it) {
        t.emplace_back(first + static_cast<int>(it.row()), first + c, it.value());
      }
    }
    first += rows;
  }
  Eigen::SparseMatrix<double> upper(n, n);
  upper.setFromTriplets(t.begin(), t.end());
  upper.makeCompressed();
  return upper;
}

// Both kernels where the CPU runs them (automatic: the one the solver uses).
class BandedLdltSimdTest : public ::testing::TestWithParam<BandedLdlt::Simd> {
 protected:
  void SetUp() override {
    if (GetParam() == BandedLdlt::Simd::avx2 && !BandedLdlt::avx2_supported()) {
      GTEST_SKIP() << "no AVX2 on this CPU";
    }
  }
};

TEST_P(BandedLdltSimdTest, FactorisesIndependentBlocksAsIfAlone) {
  // The Reynolds blocks at the thesis grid (60 and 70 unknowns, b = 6 and 7, twice),
  // plus an odd one: two exact pairs and a block with an empty lane (SSE2), or a
  // group of four with padding and a group with three empty lanes (AVX2).
  const std::vector<std::tuple<int, int>> sizes = {{60, 6}, {70, 7}, {60, 6}, {70, 7}, {9, 2}};
  const Eigen::SparseMatrix<double> upper = block_diagonal(sizes);
  BandedLdlt band(GetParam());
  band.analyze_pattern(upper);
  EXPECT_EQ(band.blocks(), 5);
  EXPECT_EQ(band.bandwidth(), 7);
  ASSERT_TRUE(band.factorize(upper));
  const Eigen::MatrixXd B = Eigen::MatrixXd::Random(upper.rows(), 3);
  Eigen::MatrixXd X = B;
  band.solve_in_place(X);
  Eigen::VectorXd x = B.col(0);
  band.solve_in_place(x);
  const Eigen::MatrixXd A = Eigen::MatrixXd(upper).selfadjointView<Eigen::Upper>();
  const Eigen::MatrixXd exact = A.ldlt().solve(B);
  EXPECT_LT((X - exact).norm(), 1e-12 * exact.norm());
  int first = 0;
  for (const auto& [rows, b] : sizes) {
    const Eigen::SparseMatrix<double> block = upper.block(first, first, rows, rows);
    BandedLdlt alone;
    alone.analyze_pattern(block);
    EXPECT_EQ(alone.blocks(), 1);
    ASSERT_TRUE(alone.factorize(block));
    Eigen::MatrixXd Y = B.middleRows(first, rows);
    alone.solve_in_place(Y);
    // Same operations on the block's entries: equal to the last bit.
    for (Eigen::Index c = 0; c < Y.cols(); ++c) {
      for (int i = 0; i < rows; ++i) {
        EXPECT_EQ(X(first + i, c), Y(i, c)) << "block at " << first << ", row " << i;
      }
    }
    for (int i = 0; i < rows; ++i) EXPECT_EQ(x[first + i], Y(i, 0));
    first += rows;
  }
}

TEST_P(BandedLdltSimdTest, KernelsAgreeBitForBit) {
  // Each lane runs the same operations whatever the lane count (no FMA in either
  // kernel): factors and solutions equal to the last bit, on blocks that share a
  // group in one kernel and not in the other.
  const Eigen::SparseMatrix<double> upper =
      block_diagonal({{70, 7}, {60, 6}, {70, 7}, {60, 6}, {33, 4}, {17, 9}, {5, 1}});
  BandedLdlt sse2(BandedLdlt::Simd::sse2), other(GetParam());
  EXPECT_EQ(sse2.lanes(), 2);
  sse2.analyze_pattern(upper);
  other.analyze_pattern(upper);
  ASSERT_TRUE(sse2.factorize(upper));
  ASSERT_TRUE(other.factorize(upper));
  const Eigen::MatrixXd B = Eigen::MatrixXd::Random(upper.rows(), 3);
  Eigen::MatrixXd X = B, Y = B;
  sse2.solve_in_place(X);
  other.solve_in_place(Y);
  for (Eigen::Index c = 0; c < B.cols(); ++c) {
    for (Eigen::Index i = 0; i < B.rows(); ++i) EXPECT_EQ(X(i, c), Y(i, c)) << i << ", " << c;
  }
  Eigen::SparseMatrix<double> indefinite = upper;
  indefinite.coeffRef(100, 100) = -1.0;
  EXPECT_FALSE(other.factorize(indefinite));
}

INSTANTIATE_TEST_SUITE_P(Kernels, BandedLdltSimdTest,
                         ::testing::Values(BandedLdlt::Simd::sse2, BandedLdlt::Simd::avx2,
                                           BandedLdlt::Simd::automatic));

TEST(BandedLdlt, LaneCountFollowsTheCpu) {
  EXPECT_EQ(BandedLdlt().lanes(), BandedLdlt::avx2_supported() ? 4 : 2);
  if (BandedLdlt::avx2_supported()) {
    EXPECT_EQ(BandedLdlt(BandedLdlt::Simd::avx2).lanes(), 4);
  } else {
    EXPECT_THROW(BandedLdlt{BandedLdlt::Simd::avx2}, std::invalid_argument);
  }
}

TEST(BandedLdlt, RejectsAnIndefiniteBlockInEitherLane) {
  for (int row : {5, 25}) {  // in the first or the second block of the pair
    Eigen::SparseMatrix<double> upper = block_diagonal({{20, 3}, {20, 3}});
    upper.coeffRef(row, row) = -1.0;
    BandedLdlt band;
    band.analyze_pattern(upper);
    EXPECT_FALSE(band.factorize(upper)) << "row " << row;
  }
}

TEST(BandedLdlt, RejectsAnotherPattern) {
  BandedLdlt band;
  band.analyze_pattern(random_band_spd(20, 2, 7));
  EXPECT_THROW(band.factorize(random_band_spd(20, 3, 7)), std::invalid_argument);
}

// The base-case piston (double patch, groove) at the thesis grid or the default.
struct Piston {
  PistonGeometry piston;
  GrooveGeometry groove;
  ModelOptions model;
  SurfaceOptions surface;
  std::unique_ptr<PistonMesh> mesh;
  std::unique_ptr<FilmFactorModel> factors;
  Eigen::VectorXd h, hdot;
  Eigen::MatrixXd direction;

  Piston(int axial, int circ, ReynoldsModel reynolds) {
    model.reynolds = reynolds;
    mesh = std::make_unique<PistonMesh>(piston, groove, model, MeshOptions{axial, circ, 0});
    factors = std::make_unique<FilmFactorModel>(reynolds, surface);
    const int n = mesh->node_count();
    h.resize(n);
    hdot.resize(n);
    direction.resize(n, 2);
    // x_cm = 1.2 um towards thrust, phi = 0.15 mrad, squeezing towards thrust.
    for (int k = 0; k < n; ++k) {
      const double c = mesh->cos_theta()[static_cast<size_t>(k)];
      const double arm = mesh->node_xi()[static_cast<size_t>(k)] - piston.cm_from_skirt_m;
      direction(k, 0) = -c;
      direction(k, 1) = -arm * c;
      h[k] = piston.clearance_m - (1.2e-6 + arm * 1.5e-4) * c;
      hdot[k] = -(3e-4 + arm * -0.05) * c;
    }
  }
};

ReynoldsOptions solver_options(CavitationModel cav, LinearSolverKind kind) {
  ReynoldsOptions o;
  o.cavitation = cav;
  o.linear_solver = kind;
  return o;
}

using SolverCase = std::tuple<LinearSolverKind, CavitationModel, ReynoldsModel>;
class ReynoldsLinearSolverTest : public ::testing::TestWithParam<SolverCase> {};

TEST_P(ReynoldsLinearSolverTest, SamePressureAndDerivativesAsTheDefault) {
  const auto [kind, cav, reynolds] = GetParam();
  for (auto [axial, circ] : {std::pair{17, 11}, std::pair{33, 21}}) {
    Piston p(axial, circ, reynolds);
    ReynoldsSolver reference(*p.mesh, *p.factors,
                             solver_options(cav, LinearSolverKind::banded_ldlt));
    ReynoldsSolver variant(*p.mesh, *p.factors, solver_options(cav, kind));
    const double U = 2.5, p_head = 4e5;
    ASSERT_TRUE(reference.solve(p.h, p.hdot, U, p_head));
    ASSERT_TRUE(variant.solve(p.h, p.hdot, U, p_head));
    const Eigen::VectorXd& pr = reference.pressure();
    const Eigen::VectorXd& pv = variant.pressure();
    EXPECT_LT((pv - pr).norm(), 1e-9 * pr.norm()) << axial << "x" << circ;
    EXPECT_EQ(variant.cavitated(), reference.cavitated());
    EXPECT_GT(pr.maxCoeff(), 1e5);  // a loaded film, not a trivial field
    // Weights: force and moment of the film (nodal land areas), as PistonFilm.
    Eigen::MatrixXd w(p.mesh->node_count(), 2);
    for (int k = 0; k < p.mesh->node_count(); ++k) {
      const double a = 2.0 * p.mesh->land_area()[static_cast<size_t>(k)];
      w(k, 0) = a * p.direction(k, 0);
      w(k, 1) = a * p.direction(k, 1);
    }
    Eigen::MatrixXd gr, gv;
    reference.derivative_functionals(w, p.direction, p.direction, gr);
    variant.derivative_functionals(w, p.direction, p.direction, gv);
    EXPECT_LT((gv - gr).norm(), 1e-9 * gr.norm());
    // The adjoint functionals equal the direct derivatives contracted with W.
    Eigen::MatrixXd dp;
    variant.derivatives(p.direction, p.direction, dp);
    const Eigen::MatrixXd direct = w.transpose() * dp;
    EXPECT_LT((gv - direct).norm(), 1e-9 * direct.norm()) << "adjoint vs direct";
    // Other shapes than PistonFilm's 2 functionals x 2 film directions take the
    // general path: 3 functionals, the tilt direction alone, both squeeze ones.
    Eigen::MatrixXd w3(w.rows(), 3), dh1 = p.direction.rightCols(1);
    w3 << w, w.col(0) - 3.0 * w.col(1);
    Eigen::MatrixXd g3, dp3;
    variant.derivative_functionals(w3, dh1, p.direction, g3);
    variant.derivatives(dh1, p.direction, dp3);
    const Eigen::MatrixXd direct3 = w3.transpose() * dp3;
    EXPECT_LT((g3 - direct3).norm(), 1e-9 * direct3.norm()) << "general shape";
  }
}

INSTANTIATE_TEST_SUITE_P(Kinds, ReynoldsLinearSolverTest,
                         ::testing::Combine(::testing::Values(LinearSolverKind::banded_ldlt,
                                                              LinearSolverKind::simplicial_ldlt),
                                            ::testing::Values(CavitationModel::half_sommerfeld,
                                                              CavitationModel::reynolds),
                                            ::testing::Values(ReynoldsModel::standard,
                                                              ReynoldsModel::average)));

// ReynoldsSolver::system_change (the small-update test's look at the nodes
// that may cross 0): the first-order change of the half-Sommerfeld system
// pressure at every node — cavitated ones too — for a film and a squeeze-rate
// change together, against a central difference of the system pressure (the
// complementarity margin), and equal to the direct derivatives where no node is
// clipped. Both Reynolds models.
TEST(ReynoldsSystemChange, MatchesTheDifferenceOfTheSystemPressure) {
  for (ReynoldsModel reynolds : {ReynoldsModel::standard, ReynoldsModel::average}) {
    Piston p(17, 11, reynolds);
    ReynoldsSolver solver(
        *p.mesh, *p.factors,
        solver_options(CavitationModel::half_sommerfeld, LinearSolverKind::banded_ldlt));
    const double U = 2.5, p_head = 4e5;
    // A pose change of 1e-3 of the clearance and a rate change of the same
    // size over 1e-4 s, along both directions of the film.
    const Eigen::VectorXd dh = 3e-9 * p.direction.col(0) + 1e-7 * p.direction.col(1);
    const Eigen::VectorXd dhdot = 1e4 * dh;
    ASSERT_TRUE(solver.solve(p.h, p.hdot, U, p_head));
    Eigen::VectorXd dp;
    solver.system_change(dh, dhdot, dp);
    int cavitated = 0;
    for (char c : solver.cavitated()) cavitated += c;
    EXPECT_GT(cavitated, 10);  // a cavitated region, whose system pressure counts too
    const double e = 1e-3;
    ASSERT_TRUE(solver.solve(p.h + e * dh, p.hdot + e * dhdot, U, p_head));
    const Eigen::VectorXd plus = solver.complementarity_margin();
    ASSERT_TRUE(solver.solve(p.h - e * dh, p.hdot - e * dhdot, U, p_head));
    const Eigen::VectorXd minus = solver.complementarity_margin();
    double worst = 0.0, scale = 0.0;
    for (int u = 0; u < solver.unknowns(); ++u) {
      const int node = solver.free_nodes()[static_cast<size_t>(u)];
      const double fd = (plus[node] - minus[node]) / (2 * e);
      worst = std::max(worst, std::abs(dp[node] - fd));
      scale = std::max(scale, std::abs(fd));
    }
    EXPECT_GT(scale, 1e3);  // [Pa]: a real change
    EXPECT_LT(worst, 1e-6 * scale) << static_cast<int>(reynolds);
    // Where no node is clipped the direct derivatives say the same.
    ASSERT_TRUE(solver.solve(p.h, p.hdot, U, p_head));
    Eigen::MatrixXd direct;
    solver.derivatives(Eigen::MatrixXd(dh), Eigen::MatrixXd(dhdot), direct);
    for (int k = 0; k < p.mesh->node_count(); ++k) {
      if (solver.cavitated()[static_cast<size_t>(k)]) continue;
      EXPECT_NEAR(dp[k], direct(k, 0) + direct(k, 1), 1e-9 * scale) << k;
    }
  }
}

}  // namespace
}  // namespace pistonopt
