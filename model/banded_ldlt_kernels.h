// The inner kernels of BandedLdlt (model/banded_ldlt.h) for one group of blocks
// side by side, one block per lane of a vector V of doubles (GCC/Clang vector
// extension, element-wise IEEE arithmetic; the lane count is sizeof(V) / 8).
// Every lane runs the plain banded algorithm on its own block: the results of a
// lane do not depend on the lane count.
//
// Included by exactly one source file per vector width, after that file has
// chosen its instruction set (banded_ldlt_avx2.cc: #pragma GCC target), so each
// width is compiled for its own target; the templates have internal linkage.
// Arrays are interleaved: entry s of lane k at element [s * lanes + k], aligned
// to sizeof(V).
#pragma once

#include <algorithm>
#include <cstddef>
#include <type_traits>
#include <utility>

namespace pistonopt {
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

// Right-looking (outer-product) factorisation of one group: at pivot j the rows
// below it in the band are updated by axpy's over contiguous row segments.
// B: the half bandwidth as a compile-time constant, or 0 (run-time b).
template <class V, int B>
bool factorize_band(int n, int b_runtime, V* l, V* lc, V* d, V* w) {
  constexpr int kLanes = static_cast<int>(sizeof(V) / sizeof(double));
  const int b = B > 0 ? B : b_runtime;
  // Pivot j updating the m_last rows below it (b, a compile-time constant,
  // except in the last b pivots).
  const auto pivot = [&](int j, int m_last) {
    const V dj = d[j];
    for (int k = 0; k < kLanes; ++k) {
      if (!(dj[k] > 0.0)) return false;
    }
    const V inv = 1.0 / dj;
    // w_m = A(j + m, j) of the current Schur complement, m = 1..m_last.
    for (int m = 1; m <= m_last; ++m) w[m] = l[static_cast<size_t>(j + m) * b + (b - m)];
    for (int m = 1; m <= m_last; ++m) {
      V* Li = l + static_cast<size_t>(j + m) * b;
      const V lij = w[m] * inv;
      // A(i, k) -= L(i, j) A(k, j) for k = j + 1 .. i - 1 (at Li[b - m + 1 ..]).
      V* row = Li + (b - m + 1);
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
// by rows for one group and one or two right-hand sides (x1 null: one).
template <class V, int B>
void solve_band(int n, int b_runtime, const V* l, const V* lc, const V* d_inv, V* x0, V* x1) {
  const int b = B > 0 ? B : b_runtime;
  // y -= L x over len entries, for one or both right-hand sides.
  const auto axpy = [&](const V* L, int len, int target, int source) {
    const V xs0 = x0[source];
    for (int m = 0; m < len; ++m) x0[target + m] -= L[m] * xs0;
    if (x1 != nullptr) {
      const V xs1 = x1[source];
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

// The entry points of one width on interleaved double arrays.
template <class V>
bool factorize_group(int n, int b, double* l, double* lc, double* d, double* w) {
  return with_bandwidth(b, [&](auto B) {
    return factorize_band<V, B.value>(n, b, reinterpret_cast<V*>(l), reinterpret_cast<V*>(lc),
                                      reinterpret_cast<V*>(d), reinterpret_cast<V*>(w));
  });
}

template <class V>
void solve_group(int n, int b, const double* l, const double* lc, const double* d_inv, double* x0,
                 double* x1) {
  with_bandwidth(b, [&](auto B) {
    solve_band<V, B.value>(n, b, reinterpret_cast<const V*>(l), reinterpret_cast<const V*>(lc),
                           reinterpret_cast<const V*>(d_inv), reinterpret_cast<V*>(x0),
                           reinterpret_cast<V*>(x1));
  });
}

}  // namespace
}  // namespace pistonopt
