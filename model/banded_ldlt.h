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
// half bandwidth. The blocks are taken in groups, each block in one lane of a
// SIMD register: two lanes (SSE2, every x86-64) or four (AVX2, chosen at run time
// when the CPU has it; no FMA, so every lane's arithmetic is the same). The lanes
// run the same instructions, so a group costs about as much as its largest block
// alone (the factorisation and the substitutions are chains of dependent
// operations, latency bound). The smaller blocks of a group are padded to the
// largest one's size and bandwidth with exact zeros in the band and identity
// rows at their end, which change none of their operations' results: every
// block's factors and solutions are bit for bit those of the plain banded
// algorithm, whatever the lane count.
//
// For the Reynolds matrix (model/reynolds_solver.h) the blocks are patch x land,
// each numbered line by line along its shorter side (b = unknowns on that side);
// the two patches' blocks of one land are equal, and with four lanes the two
// lands share one group.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cstddef>
#include <new>
#include <vector>

namespace pistonopt {

class BandedLdlt {
 public:
  // Lanes per group: automatic = avx2 where the CPU has it, else sse2.
  enum class Simd { automatic, sse2, avx2 };

  // std::invalid_argument for Simd::avx2 on a CPU without AVX2.
  explicit BandedLdlt(Simd simd = Simd::automatic);
  // Whether this CPU (and its operating system) runs AVX2 code.
  static bool avx2_supported();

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
  // Blocks factorised side by side: 2 (SSE2) or 4 (AVX2).
  int lanes() const { return lanes_; }

 private:
  static constexpr int kMaxLanes = 4;
  // Blocks factorised together, one per lane (rows = 0: an empty lane).
  struct Group {
    int first[kMaxLanes] = {};  // first unknown of each block
    int rows[kMaxLanes] = {};   // unknowns of each block
    int n = 0, b = 0;           // rows and half bandwidth of the group: its largest block's
    std::size_t band = 0;       // offset of the group's n b band entries in l_, lc_ [lanes]
    std::size_t diag = 0;       // offset of its n pivots in d_, d_inv_ [lanes]
  };
  // Entry `value` of the compressed matrix goes to element `index` of the
  // interleaved storage (slot * lanes + lane).
  struct Slot {
    int value = 0;
    std::size_t index = 0;
  };
  // Storage aligned for the widest lanes (32 bytes): the kernels read it as vectors.
  template <class T>
  struct AlignedAllocator {
    using value_type = T;
    static constexpr std::align_val_t kAlignment{32};
    AlignedAllocator() = default;
    template <class U>
    explicit AlignedAllocator(const AlignedAllocator<U>&) {}
    T* allocate(std::size_t n) {
      return static_cast<T*>(::operator new(n * sizeof(T), kAlignment));
    }
    void deallocate(T* p, std::size_t) { ::operator delete(p, kAlignment); }
    bool operator==(const AlignedAllocator&) const { return true; }
  };
  using Buffer = std::vector<double, AlignedAllocator<double>>;

  // The kernels of one group, 2 lanes (banded_ldlt.cc) or 4 (banded_ldlt_avx2.cc),
  // on interleaved arrays (see model/banded_ldlt_kernels.h).
  static bool factorize_group_avx2(int n, int b, double* l, double* lc, double* d, double* w);
  static void solve_group_avx2(int n, int b, const double* l, const double* lc, const double* d_inv,
                               double* x0, double* x1);
  void solve_columns(double* x0, double* x1) const;

  int lanes_ = 2;
  int n_ = 0, b_ = 0, blocks_ = 0;
  Eigen::Index nonzeros_ = 0;
  std::vector<Group> groups_;
  std::vector<Slot> band_slots_, diag_slots_;
  // Interleaved by lane (element slot * lanes_ + lane):
  Buffer l_;               // row i: L(i, i - b .. i - 1)
  Buffer lc_;              // column j: L(j + 1 .. j + b, j) (forward substitution)
  Buffer d_, d_inv_;       // pivots and their inverses
  Buffer d_start_;         // d_ before the scatter: 0, 1 on padding rows
  Buffer v_;               // work: the pivot column of the Schur complement
  mutable Buffer x_work_;  // work: two right-hand sides of one group
};

}  // namespace pistonopt
