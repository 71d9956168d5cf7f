// Two doubles in the lanes of an SSE2 register (Eigen's fixed-size packet), for
// the loops over nodes or faces that take two per step and the odd one last in
// scalar form: load<T>(x, k) reads x[k] (T = double) or x[k], x[k + 1] (T = Pair).
#pragma once

#include <Eigen/Core>

namespace pistonopt::lanes {

using Pair = Eigen::Array2d;

template <class T>
T load(const double* x, int k);
template <>
inline double load<double>(const double* x, int k) {
  return x[k];
}
template <>
inline Pair load<Pair>(const double* x, int k) {
  return Eigen::Map<const Pair>(x + k);
}

}  // namespace pistonopt::lanes
