// The four-lane kernels of BandedLdlt (model/banded_ldlt.h), compiled for AVX2
// alone, whatever the global flags: BandedLdlt calls them only where
// BandedLdlt::avx2_supported(). The target has no FMA, so no multiply-add is
// contracted and every lane's arithmetic is that of the two-lane SSE2 kernels.
#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "model/banded_ldlt.h"

#if defined(__x86_64__) || defined(__i386__)
#if defined(__clang__)
// Clang has no GCC target pragma: the attribute on every function below (AVX2
// does not imply FMA there, and no -mfma is given).
#pragma clang attribute push(__attribute__((target("avx2"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx2,no-fma")
#endif
#include "model/banded_ldlt_kernels.h"

namespace pistonopt {
namespace {

// Four doubles: an AVX register (may_alias: read from double arrays).
using Lanes4 = double __attribute__((vector_size(4 * sizeof(double)), may_alias));

}  // namespace

bool BandedLdlt::factorize_group_avx2(int n, int b, double* l, double* lc, double* d, double* w) {
  return factorize_group<Lanes4>(n, b, l, lc, d, w);
}

void BandedLdlt::solve_group_avx2(int n, int b, const double* l, const double* lc,
                                  const double* d_inv, double* x0, double* x1) {
  solve_group<Lanes4>(n, b, l, lc, d_inv, x0, x1);
}

}  // namespace pistonopt
#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif

#else  // no AVX2 on this architecture: never called (avx2_supported() is false)

namespace pistonopt {

bool BandedLdlt::factorize_group_avx2(int, int, double*, double*, double*, double*) {
  throw std::logic_error("BandedLdlt: no AVX2 kernels on this architecture");
}

void BandedLdlt::solve_group_avx2(int, int, const double*, const double*, const double*, double*,
                                  double*) {
  throw std::logic_error("BandedLdlt: no AVX2 kernels on this architecture");
}

}  // namespace pistonopt
#endif
