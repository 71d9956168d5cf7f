// Banded LDL^T factorisation of a symmetric positive definite matrix,
//   A = L D L^T,  L unit lower triangular, L(i, j) = 0 for i - j > b,
// with b the half bandwidth of A (Golub & Van Loan, Matrix Computations, 4th ed.,
// section 4.3). No fill outside the band and no pivoting (A is SPD), so the
// storage is fixed by the pattern: L is kept row by row (factorisation, back
// substitution) and column by column (forward substitution), so that every inner
// loop is an axpy over contiguous memory. Cost: n b^2 / 2 multiply-adds per
// factorisation, 2 n b per right-hand side.
//
// Independent blocks: analyze_pattern splits A into its diagonal blocks (ranges
// of unknowns that no entry couples to the rest) and factorises each with its own
// half bandwidth. The blocks are taken two at a time, each in one lane of a
// two-double SIMD register: the two lanes run the same instructions, so a pair
// costs about as much as its larger block alone (the factorisation and the
// substitutions are chains of dependent operations, latency bound). The smaller
// block of a pair is padded to the larger one's size and bandwidth with exact
// zeros in the band and identity rows at its end, which change none of its
// operations' results: every block's factors and solutions are bit for bit those
// of the plain banded algorithm with the global bandwidth.
//
// For the Reynolds matrix (model/reynolds_solver.h) the blocks are patch x land,
// each numbered line by line along its shorter side (b = unknowns on that side),
// and the two patches' blocks of one land pair exactly.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cstddef>
#include <vector>

namespace pistonopt {

class BandedLdlt {
 public:
  // Two doubles, one per block of a pair (an SSE2 register on x86-64; GCC/Clang
  // vector extension, element-wise IEEE arithmetic).
  using Lanes = double __attribute__((vector_size(2 * sizeof(double))));

  // Half bandwidth max |i - j| over the stored entries of a compressed matrix.
  static int bandwidth_of(const Eigen::SparseMatrix<double>& matrix);

  // Sizes the storage for the pattern of `upper` (compressed; its upper triangle
  // is read, entries below the diagonal are ignored) and finds the independent
  // blocks. Allocates; call once.
  void analyze_pattern(const Eigen::SparseMatrix<double>& upper);
  // Numeric factorisation of A from the values of a matrix with the pattern of
  // analyze_pattern (std::invalid_argument if its size or entry count differ).
  // false if a pivot is not positive (A not SPD). No allocation.
  bool factorize(const Eigen::SparseMatrix<double>& upper);
  // x := A^-1 x for every column of x (rows = size()). No allocation; uses a
  // work array of the object, so one object must not solve on two threads at once.
  void solve_in_place(Eigen::MatrixXd& x) const;
  void solve_in_place(Eigen::VectorXd& x) const;

  int size() const { return n_; }
  int bandwidth() const { return b_; }  // of the whole matrix
  // Independent diagonal blocks found by analyze_pattern.
  int blocks() const { return blocks_; }

 private:
  // Two blocks factorised together, one per lane (rows = 0: an empty lane).
  struct Pair {
    int first[2] = {0, 0};  // first unknown of each block
    int rows[2] = {0, 0};   // unknowns of each block
    int n = 0, b = 0;       // rows and half bandwidth of the pair: the larger block's
    std::size_t band = 0;   // offset of the pair's n b band entries in l_, lc_
    std::size_t diag = 0;   // offset of its n pivots in d_, d_inv_
  };
  // Entry `value` of the compressed matrix goes to lane `lane` of slot `slot`.
  struct Slot {
    int value = 0, lane = 0;
    std::size_t slot = 0;
  };

  void solve_columns(double* x0, double* x1) const;

  int n_ = 0, b_ = 0, blocks_ = 0;
  Eigen::Index nonzeros_ = 0;
  std::vector<Pair> pairs_;
  std::vector<Slot> band_slots_, diag_slots_;
  std::vector<Lanes> l_;   // row i: L(i, i - b .. i - 1)
  std::vector<Lanes> lc_;  // column j: L(j + 1 .. j + b, j) (forward substitution)
  std::vector<Lanes> d_, d_inv_;
  std::vector<Lanes> d_start_;         // d_ before the scatter: 0, 1 on padding rows
  std::vector<Lanes> v_;               // work: the pivot column of the Schur complement
  mutable std::vector<Lanes> x_work_;  // work: two right-hand sides of one pair
};

}  // namespace pistonopt
