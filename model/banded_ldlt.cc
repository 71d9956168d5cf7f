#include "model/banded_ldlt.h"

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <numeric>
#include <stdexcept>
#include <type_traits>
#include <utility>

namespace pistonopt {

using Lanes = BandedLdlt::Lanes;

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
  if (!upper.isCompressed()) throw std::invalid_argument("BandedLdlt: matrix not compressed");
  n_ = static_cast<int>(upper.rows());
  b_ = bandwidth_of(upper);
  nonzeros_ = upper.nonZeros();
  const int* outer = upper.outerIndexPtr();
  const int* inner = upper.innerIndexPtr();
  // Blocks: unknown k ends one when no entry (r, c), r <= k < c, couples it onwards.
  std::vector<int> reach(static_cast<size_t>(n_)), bandwidth(static_cast<size_t>(n_), 0);
  std::iota(reach.begin(), reach.end(), 0);
  for (int c = 0; c < n_; ++c) {
    for (int k = outer[c]; k < outer[c + 1]; ++k) {
      const int r = inner[k];
      if (r < c) reach[static_cast<size_t>(r)] = std::max(reach[static_cast<size_t>(r)], c);
    }
  }
  struct Block {
    int first = 0, rows = 0, b = 0;
  };
  std::vector<Block> blocks;
  std::vector<int> block_of(static_cast<size_t>(n_));
  for (int k = 0, first = 0, end = 0; k < n_; ++k) {
    end = std::max(end, reach[static_cast<size_t>(k)]);
    block_of[static_cast<size_t>(k)] = static_cast<int>(blocks.size());
    if (end == k) {
      blocks.push_back({first, k - first + 1, 0});
      first = k + 1;
    }
  }
  for (int c = 0; c < n_; ++c) {
    Block& block = blocks[static_cast<size_t>(block_of[static_cast<size_t>(c)])];
    for (int k = outer[c]; k < outer[c + 1]; ++k) {
      if (inner[k] < c) block.b = std::max(block.b, c - inner[k]);
    }
  }
  blocks_ = static_cast<int>(blocks.size());
  // Pairs of blocks of similar size (sorted by decreasing size and bandwidth),
  // so the padding is small; an odd block, the smallest, goes with an empty lane.
  std::vector<int> order(blocks.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    const Block &x = blocks[static_cast<size_t>(a)], &y = blocks[static_cast<size_t>(b)];
    return x.rows != y.rows ? x.rows > y.rows : x.b > y.b;
  });
  pairs_.clear();
  std::vector<std::pair<int, int>> lane_of(blocks.size());  // block -> (pair, lane)
  std::size_t band = 0, diag = 0;
  for (size_t k = 0; k < order.size(); k += 2) {
    Pair p;
    for (int lane = 0; lane < 2 && k + static_cast<size_t>(lane) < order.size(); ++lane) {
      const int id = order[k + static_cast<size_t>(lane)];
      const Block& block = blocks[static_cast<size_t>(id)];
      p.first[lane] = block.first;
      p.rows[lane] = block.rows;
      p.n = std::max(p.n, block.rows);
      p.b = std::max(p.b, block.b);
      lane_of[static_cast<size_t>(id)] = {static_cast<int>(pairs_.size()), lane};
    }
    p.band = band;
    p.diag = diag;
    band += static_cast<std::size_t>(p.n) * static_cast<std::size_t>(p.b);
    diag += static_cast<std::size_t>(p.n);
    pairs_.push_back(p);
  }
  // Where each stored entry of the upper triangle goes: A(r, c), r < c, into
  // row c of L at column r; the diagonal into the pivots.
  band_slots_.clear();
  diag_slots_.clear();
  for (int c = 0; c < n_; ++c) {
    const auto [pair, lane] = lane_of[static_cast<size_t>(block_of[static_cast<size_t>(c)])];
    const Pair& p = pairs_[static_cast<size_t>(pair)];
    const int i = c - p.first[lane];
    for (int k = outer[c]; k < outer[c + 1]; ++k) {
      const int r = inner[k];
      if (r == c) {
        diag_slots_.push_back({k, lane, p.diag + static_cast<std::size_t>(i)});
      } else if (r < c) {
        const int t = r - p.first[lane] - (i - p.b);
        band_slots_.push_back({k, lane,
                               p.band +
                                   static_cast<std::size_t>(i) * static_cast<std::size_t>(p.b) +
                                   static_cast<std::size_t>(t)});
      }
    }
  }
  l_.assign(band, Lanes{0.0, 0.0});
  lc_.assign(band, Lanes{0.0, 0.0});
  d_.assign(diag, Lanes{0.0, 0.0});
  d_inv_.assign(diag, Lanes{0.0, 0.0});
  // Padding rows of the smaller block of a pair (and the empty lane): identity.
  d_start_.assign(diag, Lanes{0.0, 0.0});
  for (const Pair& p : pairs_) {
    for (int lane = 0; lane < 2; ++lane) {
      for (int i = p.rows[lane]; i < p.n; ++i)
        d_start_[p.diag + static_cast<size_t>(i)][lane] = 1.0;
    }
  }
  v_.assign(static_cast<size_t>(b_) + 1, Lanes{0.0, 0.0});
  int n_max = 0;
  for (const Pair& p : pairs_) n_max = std::max(n_max, p.n);
  x_work_.assign(2 * static_cast<size_t>(n_max), Lanes{0.0, 0.0});
}

namespace {

// Calls f(std::integral_constant<int, B>) with B = b for half bandwidths 1..32
// (grids up to about 65 x 41: the short loops unroll), else with B = 0 (run-time b).
template <class F, int... Bs>
decltype(auto) with_bandwidth(int b, std::integer_sequence<int, Bs...>, F&& f) {
  using R = decltype(f(std::integral_constant<int, 0>{}));
  if constexpr (std::is_void_v<R>) {
    if (!((b == Bs + 1 && (f(std::integral_constant<int, Bs + 1>{}), true)) || ...)) {
      f(std::integral_constant<int, 0>{});
    }
  } else {
    R result{};
    if (!((b == Bs + 1 && (result = f(std::integral_constant<int, Bs + 1>{}), true)) || ...)) {
      result = f(std::integral_constant<int, 0>{});
    }
    return result;
  }
}

template <class F>
decltype(auto) with_bandwidth(int b, F&& f) {
  return with_bandwidth(b, std::make_integer_sequence<int, 32>{}, std::forward<F>(f));
}

// Right-looking (outer-product) factorisation of one pair: at pivot j the rows
// below it in the band are updated by axpy's over contiguous row segments.
// B: the half bandwidth as a compile-time constant, or 0 (run-time b).
template <int B>
bool factorize_band(int n, int b_runtime, Lanes* l, Lanes* lc, Lanes* d, Lanes* w) {
  const int b = B > 0 ? B : b_runtime;
  // Pivot j updating the m_last rows below it (b, a compile-time constant,
  // except in the last b pivots).
  const auto pivot = [&](int j, int m_last) {
    const Lanes dj = d[j];
    if (!(dj[0] > 0.0 && dj[1] > 0.0)) return false;
    const Lanes inv = 1.0 / dj;
    // w_m = A(j + m, j) of the current Schur complement, m = 1..m_last.
    for (int m = 1; m <= m_last; ++m) w[m] = l[static_cast<size_t>(j + m) * b + (b - m)];
    for (int m = 1; m <= m_last; ++m) {
      Lanes* Li = l + static_cast<size_t>(j + m) * b;
      const Lanes lij = w[m] * inv;
      // A(i, k) -= L(i, j) A(k, j) for k = j + 1 .. i - 1 (at Li[b - m + 1 ..]).
      Lanes* row = Li + (b - m + 1);
      for (int t = 0; t < m - 1; ++t) row[t] -= lij * w[t + 1];
      d[j + m] -= lij * w[m];
      Li[b - m] = lij;
      lc[static_cast<size_t>(j) * b + (m - 1)] = lij;
    }
    return true;
  };
  const int full_pivots = std::max(0, n - b);
  for (int j = 0; j < full_pivots; ++j) {
    if (!pivot(j, b)) return false;
  }
  for (int j = full_pivots; j < n; ++j) {
    if (!pivot(j, n - 1 - j)) return false;
  }
  return true;
}

// Forward substitution by columns of L, scaling by D^-1 and back substitution
// by rows for one pair and one or two right-hand sides (x1 null: one).
template <int B>
void solve_band(int n, int b_runtime, const Lanes* l, const Lanes* lc, const Lanes* d_inv,
                Lanes* x0, Lanes* x1) {
  const int b = B > 0 ? B : b_runtime;
  // y -= L x over len entries, for one or both right-hand sides.
  const auto axpy = [&](const Lanes* L, int len, int target, int source) {
    const Lanes xs0 = x0[source];
    for (int m = 0; m < len; ++m) x0[target + m] -= L[m] * xs0;
    if (x1 != nullptr) {
      const Lanes xs1 = x1[source];
      for (int m = 0; m < len; ++m) x1[target + m] -= L[m] * xs1;
    }
  };
  // Forward: column j of L updates rows j + 1 .. j + b (full length b, a
  // compile-time constant, except in the last b columns).
  const int full_columns = std::max(0, n - b);
  for (int j = 0; j < full_columns; ++j) axpy(lc + static_cast<size_t>(j) * b, b, j + 1, j);
  for (int j = full_columns; j < n; ++j) {
    axpy(lc + static_cast<size_t>(j) * b, n - 1 - j, j + 1, j);
  }
  for (int i = 0; i < n; ++i) x0[i] *= d_inv[i];
  if (x1 != nullptr) {
    for (int i = 0; i < n; ++i) x1[i] *= d_inv[i];
  }
  // Backward: row i of L updates x(i - b .. i - 1) (full length except in the
  // first b rows).
  for (int i = n - 1; i >= b; --i) axpy(l + static_cast<size_t>(i) * b, b, i - b, i);
  for (int i = std::min(b, n) - 1; i >= 0; --i) {
    axpy(l + static_cast<size_t>(i) * b + (b - i), i, 0, i);
  }
}

}  // namespace

bool BandedLdlt::factorize(const Eigen::SparseMatrix<double>& upper) {
  if (upper.rows() != n_ || upper.cols() != n_ || upper.nonZeros() != nonzeros_ ||
      !upper.isCompressed()) {
    throw std::invalid_argument("BandedLdlt::factorize: not the analysed pattern");
  }
  const double* values = upper.valuePtr();
  std::fill(l_.begin(), l_.end(), Lanes{0.0, 0.0});
  std::copy(d_start_.begin(), d_start_.end(), d_.begin());
  for (const Slot& s : band_slots_) l_[s.slot][s.lane] = values[s.value];
  for (const Slot& s : diag_slots_) d_[s.slot][s.lane] = values[s.value];
  for (const Pair& p : pairs_) {
    Lanes* l = l_.data() + p.band;
    Lanes* lc = lc_.data() + p.band;
    Lanes* d = d_.data() + p.diag;
    const bool ok = with_bandwidth(
        p.b, [&](auto B) { return factorize_band<B.value>(p.n, p.b, l, lc, d, v_.data()); });
    if (!ok) return false;
  }
  for (size_t i = 0; i < d_.size(); ++i) d_inv_[i] = 1.0 / d_[i];
  return true;
}

void BandedLdlt::solve_columns(double* x0, double* x1) const {
  // Per pair: gather the two blocks' entries into the lanes, solve, scatter.
  // Padding entries start at 0 and stay 0 (no coupling to the block's rows).
  for (const Pair& p : pairs_) {
    const auto n = static_cast<size_t>(p.n);
    Lanes* w0 = x_work_.data();
    Lanes* w1 = x1 != nullptr ? w0 + n : nullptr;
    std::fill(x_work_.begin(), x_work_.begin() + static_cast<std::ptrdiff_t>(2 * n),
              Lanes{0.0, 0.0});
    for (int lane = 0; lane < 2; ++lane) {
      for (int i = 0; i < p.rows[lane]; ++i) {
        w0[i][lane] = x0[p.first[lane] + i];
        if (w1 != nullptr) w1[i][lane] = x1[p.first[lane] + i];
      }
    }
    with_bandwidth(p.b, [&](auto B) {
      solve_band<B.value>(p.n, p.b, l_.data() + p.band, lc_.data() + p.band, d_inv_.data() + p.diag,
                          w0, w1);
    });
    for (int lane = 0; lane < 2; ++lane) {
      for (int i = 0; i < p.rows[lane]; ++i) {
        x0[p.first[lane] + i] = w0[i][lane];
        if (w1 != nullptr) x1[p.first[lane] + i] = w1[i][lane];
      }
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
