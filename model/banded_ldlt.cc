#include "model/banded_ldlt.h"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <utility>

namespace pistonopt {

int BandedLdlt::bandwidth_of(const Eigen::SparseMatrix<double>& matrix) {
  int b = 0;
  for (int c = 0; c < matrix.outerSize(); ++c) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(matrix, c); it; ++it) {
      b = std::max(b, std::abs(static_cast<int>(it.row()) - c));
    }
  }
  return b;
}

void BandedLdlt::analyze_pattern(const Eigen::SparseMatrix<double>& upper) {
  if (upper.rows() != upper.cols()) throw std::invalid_argument("BandedLdlt: matrix not square");
  n_ = static_cast<int>(upper.rows());
  b_ = bandwidth_of(upper);
  l_.assign(static_cast<size_t>(n_) * static_cast<size_t>(b_), 0.0);
  lc_.assign(static_cast<size_t>(n_) * static_cast<size_t>(b_), 0.0);
  d_.assign(static_cast<size_t>(n_), 0.0);
  d_inv_.assign(static_cast<size_t>(n_), 0.0);
  v_.assign(static_cast<size_t>(b_) + 1, 0.0);
}

namespace {

// Right-looking (outer-product) factorisation: at pivot j the rows below it in
// the band are updated by axpy's over contiguous row segments, which vectorise
// without reassociating sums. B: the half bandwidth as a compile-time constant
// (B > 0: the short loops unroll) or 0 (run-time b).
template <int B>
bool factorize_band(int n, int b_runtime, double* l, double* lc, double* d, double* w) {
  const int b = B > 0 ? B : b_runtime;
  for (int j = 0; j < n; ++j) {
    const double dj = d[j];
    if (!(dj > 0.0)) return false;
    const double inv = 1.0 / dj;
    const int m_last = std::min(n - 1 - j, b);
    // w_m = A(j + m, j) of the current Schur complement, m = 1..m_last.
    for (int m = 1; m <= m_last; ++m) w[m] = l[static_cast<size_t>(j + m) * b + (b - m)];
    for (int m = 1; m <= m_last; ++m) {
      double* Li = l + static_cast<size_t>(j + m) * b;
      const double lij = w[m] * inv;
      // A(i, k) -= L(i, j) A(k, j) for k = j + 1 .. i - 1 (at Li[b - m + 1 ..]).
      double* row = Li + (b - m + 1);
      for (int t = 0; t < m - 1; ++t) row[t] -= lij * w[t + 1];
      d[j + m] -= lij * w[m];
      Li[b - m] = lij;
      lc[static_cast<size_t>(j) * b + (m - 1)] = lij;
    }
  }
  return true;
}

template <int... Bs>
bool dispatch(std::integer_sequence<int, Bs...>, int n, int b, double* l, double* lc, double* d,
              double* w) {
  bool result = false;
  const bool fixed =
      ((b == Bs + 1 && (result = factorize_band<Bs + 1>(n, b, l, lc, d, w), true)) || ...);
  return fixed ? result : factorize_band<0>(n, b, l, lc, d, w);
}

}  // namespace

bool BandedLdlt::factorize(const Eigen::SparseMatrix<double>& upper) {
  const int n = n_, b = b_;
  std::fill(l_.begin(), l_.end(), 0.0);
  // A(c, r) for r < c (the upper triangle's column c) into row c of L.
  for (int c = 0; c < n; ++c) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(upper, c); it; ++it) {
      const int r = static_cast<int>(it.row());
      if (r == c) {
        d_[static_cast<size_t>(c)] = it.value();
      } else if (r < c) {
        l_[static_cast<size_t>(c) * b + static_cast<size_t>(r - (c - b))] = it.value();
      }
    }
  }
  // Half bandwidths up to 32 (grids up to about 65 x 41) with unrolled loops.
  if (!dispatch(std::make_integer_sequence<int, 32>{}, n, b, l_.data(), lc_.data(), d_.data(),
                v_.data())) {
    return false;
  }
  for (int i = 0; i < n; ++i) d_inv_[static_cast<size_t>(i)] = 1.0 / d_[static_cast<size_t>(i)];
  return true;
}

void BandedLdlt::solve_columns(double* x0, double* x1) const {
  // Forward substitution by columns of L and back substitution by rows: both
  // are axpy's over contiguous memory. x1 may be null (one right-hand side).
  const int n = n_, b = b_;
  for (int j = 0; j < n; ++j) {
    const double* Lc = lc_.data() + static_cast<size_t>(j) * b;  // L(j + 1 .., j)
    const int m_last = std::min(b, n - 1 - j);
    const double xj0 = x0[j];
    double* y0 = x0 + j + 1;
    for (int m = 0; m < m_last; ++m) y0[m] -= Lc[m] * xj0;
    if (x1 != nullptr) {
      const double xj1 = x1[j];
      double* y1 = x1 + j + 1;
      for (int m = 0; m < m_last; ++m) y1[m] -= Lc[m] * xj1;
    }
  }
  for (int i = 0; i < n; ++i) x0[i] *= d_inv_[static_cast<size_t>(i)];
  if (x1 != nullptr) {
    for (int i = 0; i < n; ++i) x1[i] *= d_inv_[static_cast<size_t>(i)];
  }
  for (int i = n - 1; i >= 0; --i) {
    const double* Li = l_.data() + static_cast<size_t>(i) * b;
    const int t0 = std::max(0, b - i);
    const double* Lt = Li + t0;
    const int len = b - t0;
    double* y0 = x0 + (i - b + t0);
    const double xi0 = x0[i];
    for (int t = 0; t < len; ++t) y0[t] -= Lt[t] * xi0;
    if (x1 != nullptr) {
      double* y1 = x1 + (i - b + t0);
      const double xi1 = x1[i];
      for (int t = 0; t < len; ++t) y1[t] -= Lt[t] * xi1;
    }
  }
}

void BandedLdlt::solve_in_place(Eigen::MatrixXd& x) const {
  Eigen::Index c = 0;
  for (; c + 1 < x.cols(); c += 2) solve_columns(x.col(c).data(), x.col(c + 1).data());
  if (c < x.cols()) solve_columns(x.col(c).data(), nullptr);
}

void BandedLdlt::solve_in_place(Eigen::VectorXd& x) const { solve_columns(x.data(), nullptr); }

}  // namespace pistonopt
