// Banded LDL^T factorisation of a symmetric positive definite matrix,
//   A = L D L^T,  L unit lower triangular, L(i, j) = 0 for i - j > b,
// with b the half bandwidth of A (Golub & Van Loan, Matrix Computations, 4th ed.,
// section 4.3). No fill outside the band and no pivoting (A is SPD), so the
// storage is fixed by the pattern: L is kept row by row (factorisation, back
// substitution) and column by column (forward substitution), so that every inner
// loop is an axpy over contiguous memory. Cost: n b^2 / 2 multiply-adds per factorisation, 2 n b
// per right-hand side.
//
// For the Reynolds matrix of one structured patch numbered line by line along its
// shorter side, b is the number of unknowns on that side: the factorisation of
// the thesis grid (b = 10) costs a few microseconds.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

namespace pistonopt {

class BandedLdlt {
 public:
  // Half bandwidth max |i - j| over the stored entries of a compressed matrix.
  static int bandwidth_of(const Eigen::SparseMatrix<double>& matrix);

  // Sizes the storage for the pattern of `upper` (the upper triangle of A,
  // column-major, compressed). Allocates; call once.
  void analyze_pattern(const Eigen::SparseMatrix<double>& upper);
  // Numeric factorisation of A from its upper triangle (the pattern of
  // analyze_pattern). false if a pivot is not positive (A not SPD). No allocation.
  bool factorize(const Eigen::SparseMatrix<double>& upper);
  // x := A^-1 x for every column of x (rows = size()). No allocation.
  void solve_in_place(Eigen::MatrixXd& x) const;
  void solve_in_place(Eigen::VectorXd& x) const;

  int size() const { return n_; }
  int bandwidth() const { return b_; }

 private:
  void solve_columns(double* x0, double* x1) const;

  int n_ = 0, b_ = 0;
  std::vector<double> l_;   // row i: L(i, i - b .. i - 1)
  std::vector<double> lc_;  // column j: L(j + 1 .. j + b, j) (forward substitution)
  std::vector<double> d_, d_inv_;
  std::vector<double> v_;  // work: the pivot column of the Schur complement
};

}  // namespace pistonopt
