#include "model/banded_ldlt.h"

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <numeric>
#include <stdexcept>
#include <utility>

#include "model/banded_ldlt_kernels.h"

namespace pistonopt {
namespace {

// Two doubles: an SSE2 register on x86-64 (may_alias: read from double arrays).
using Lanes2 = double __attribute__((vector_size(2 * sizeof(double)), may_alias));

}  // namespace

BandedLdlt::BandedLdlt(Simd simd) {
  if (simd == Simd::avx2 && !avx2_supported()) {
    throw std::invalid_argument("BandedLdlt: Simd::avx2 requested, the CPU has no AVX2");
  }
  lanes_ = simd == Simd::avx2 || (simd == Simd::automatic && avx2_supported()) ? 4 : 2;
}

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
  // Groups of blocks of similar size (sorted by decreasing size and bandwidth),
  // so the padding is small; the last group's missing blocks are empty lanes.
  const auto lanes = static_cast<std::size_t>(lanes_);
  std::vector<int> order(blocks.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    const Block &x = blocks[static_cast<size_t>(a)], &y = blocks[static_cast<size_t>(b)];
    return x.rows != y.rows ? x.rows > y.rows : x.b > y.b;
  });
  groups_.clear();
  std::vector<std::pair<int, int>> lane_of(blocks.size());  // block -> (group, lane)
  std::size_t band = 0, diag = 0;
  for (size_t k = 0; k < order.size(); k += lanes) {
    Group g;
    for (int lane = 0; lane < lanes_ && k + static_cast<size_t>(lane) < order.size(); ++lane) {
      const int id = order[k + static_cast<size_t>(lane)];
      const Block& block = blocks[static_cast<size_t>(id)];
      g.first[lane] = block.first;
      g.rows[lane] = block.rows;
      g.n = std::max(g.n, block.rows);
      g.b = std::max(g.b, block.b);
      lane_of[static_cast<size_t>(id)] = {static_cast<int>(groups_.size()), lane};
    }
    g.band = band;
    g.diag = diag;
    band += static_cast<std::size_t>(g.n) * static_cast<std::size_t>(g.b);
    diag += static_cast<std::size_t>(g.n);
    groups_.push_back(g);
  }
  // Where each stored entry of the upper triangle goes: A(r, c), r < c, into
  // row c of L at column r; the diagonal into the pivots.
  band_slots_.clear();
  diag_slots_.clear();
  for (int c = 0; c < n_; ++c) {
    const auto [group, lane] = lane_of[static_cast<size_t>(block_of[static_cast<size_t>(c)])];
    const Group& g = groups_[static_cast<size_t>(group)];
    const int i = c - g.first[lane];
    for (int k = outer[c]; k < outer[c + 1]; ++k) {
      const int r = inner[k];
      if (r == c) {
        diag_slots_.push_back(
            {k, (g.diag + static_cast<std::size_t>(i)) * lanes + static_cast<std::size_t>(lane)});
      } else if (r < c) {
        const int t = r - g.first[lane] - (i - g.b);
        const std::size_t slot = g.band +
                                 static_cast<std::size_t>(i) * static_cast<std::size_t>(g.b) +
                                 static_cast<std::size_t>(t);
        band_slots_.push_back({k, slot * lanes + static_cast<std::size_t>(lane)});
      }
    }
  }
  l_.assign(band * lanes, 0.0);
  lc_.assign(band * lanes, 0.0);
  d_.assign(diag * lanes, 0.0);
  d_inv_.assign(diag * lanes, 0.0);
  // Padding rows of the smaller blocks of a group (and the empty lanes): identity.
  d_start_.assign(diag * lanes, 0.0);
  for (const Group& g : groups_) {
    for (int lane = 0; lane < lanes_; ++lane) {
      for (int i = g.rows[lane]; i < g.n; ++i) {
        d_start_[(g.diag + static_cast<size_t>(i)) * lanes + static_cast<size_t>(lane)] = 1.0;
      }
    }
  }
  v_.assign((static_cast<size_t>(b_) + 1) * lanes, 0.0);
  int n_max = 0;
  for (const Group& g : groups_) n_max = std::max(n_max, g.n);
  x_work_.assign(2 * static_cast<size_t>(n_max) * lanes, 0.0);
}

bool BandedLdlt::avx2_supported() {
#if defined(__x86_64__) || defined(__i386__)
  return __builtin_cpu_supports("avx2");
#else
  return false;
#endif
}

bool BandedLdlt::factorize(const Eigen::SparseMatrix<double>& upper) {
  if (upper.rows() != n_ || upper.cols() != n_ || upper.nonZeros() != nonzeros_ ||
      !upper.isCompressed()) {
    throw std::invalid_argument("BandedLdlt::factorize: not the analysed pattern");
  }
  const double* values = upper.valuePtr();
  std::fill(l_.begin(), l_.end(), 0.0);
  std::copy(d_start_.begin(), d_start_.end(), d_.begin());
  for (const Slot& s : band_slots_) l_[s.index] = values[s.value];
  for (const Slot& s : diag_slots_) d_[s.index] = values[s.value];
  const auto lanes = static_cast<std::size_t>(lanes_);
  for (const Group& g : groups_) {
    double* l = l_.data() + g.band * lanes;
    double* lc = lc_.data() + g.band * lanes;
    double* d = d_.data() + g.diag * lanes;
    const bool ok = lanes_ == 4 ? factorize_group_avx2(g.n, g.b, l, lc, d, v_.data())
                                : factorize_group<Lanes2>(g.n, g.b, l, lc, d, v_.data());
    if (!ok) return false;
  }
  for (size_t i = 0; i < d_.size(); ++i) d_inv_[i] = 1.0 / d_[i];
  return true;
}

void BandedLdlt::solve_columns(double* x0, double* x1) const {
  // Per group: gather the blocks' entries into the lanes, solve, scatter.
  // Padding entries start at 0 and stay 0 (no coupling to the block's rows).
  const auto lanes = static_cast<std::size_t>(lanes_);
  for (const Group& g : groups_) {
    const auto n = static_cast<size_t>(g.n);
    double* w0 = x_work_.data();
    double* w1 = x1 != nullptr ? w0 + n * lanes : nullptr;
    std::fill(x_work_.begin(), x_work_.begin() + static_cast<std::ptrdiff_t>(2 * n * lanes), 0.0);
    for (int lane = 0; lane < lanes_; ++lane) {
      const auto first = static_cast<size_t>(g.first[lane]);
      for (size_t i = 0; i < static_cast<size_t>(g.rows[lane]); ++i) {
        w0[i * lanes + static_cast<size_t>(lane)] = x0[first + i];
        if (w1 != nullptr) w1[i * lanes + static_cast<size_t>(lane)] = x1[first + i];
      }
    }
    const double* l = l_.data() + g.band * lanes;
    const double* lc = lc_.data() + g.band * lanes;
    const double* d_inv = d_inv_.data() + g.diag * lanes;
    if (lanes_ == 4) {
      solve_group_avx2(g.n, g.b, l, lc, d_inv, w0, w1);
    } else {
      solve_group<Lanes2>(g.n, g.b, l, lc, d_inv, w0, w1);
    }
    for (int lane = 0; lane < lanes_; ++lane) {
      const auto first = static_cast<size_t>(g.first[lane]);
      for (size_t i = 0; i < static_cast<size_t>(g.rows[lane]); ++i) {
        x0[first + i] = w0[i * lanes + static_cast<size_t>(lane)];
        if (w1 != nullptr) x1[first + i] = w1[i * lanes + static_cast<size_t>(lane)];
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
