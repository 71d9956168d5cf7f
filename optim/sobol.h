// Space-filling points in the unit cube for the multi-start (optim/drivers.h).
//
// Sobol' sequence (base 2) with the direction numbers of S. Joe and F. Y. Kuo,
// "Constructing Sobol sequences with better two-dimensional projections",
// SIAM J. Sci. Comput. 30 (2008) 2635-2654, file new-joe-kuo-6.21201
// (dimensions 1 to kSobolMaxDimension are embedded). Point i is the XOR of the
// direction numbers V_k for the set bits k of i (natural order; the first 2^m
// points are the same set as in Gray-code order). Scrambling is a random
// digital shift: every coordinate's 32-bit integer is XOR-ed with one value per
// dimension drawn from std::mt19937_64(seed), which keeps the net property (any
// 2^m consecutive-from-0 points put exactly one point in each of the 2^m
// intervals [j/2^m, (j+1)/2^m) of every coordinate, and the first two coordinates
// form a (0, m, 2)-net). A coordinate is the centre of its 2^-32 cell, so it is
// never exactly 0 or 1.
//
// The points depend only on (count, dimension, seed): std::mt19937_64 is fully
// specified by the standard and no library distribution is used.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace pistonopt {

inline constexpr std::size_t kSobolMaxDimension = 21;

// Points 0 .. count-1 of the digitally shifted Sobol' sequence; dimension in
// [1, kSobolMaxDimension] (std::invalid_argument otherwise).
std::vector<std::vector<double>> sobol_points(std::size_t count, std::size_t dimension,
                                              std::uint64_t seed);

// A Latin hypercube of count points: every coordinate has exactly one point in
// each of the count intervals [j/count, (j+1)/count), placed uniformly inside it;
// the strata are permuted by a Fisher-Yates shuffle driven by std::mt19937_64(seed).
std::vector<std::vector<double>> latin_hypercube_points(std::size_t count, std::size_t dimension,
                                                        std::uint64_t seed);

// sobol_points up to kSobolMaxDimension, latin_hypercube_points beyond.
std::vector<std::vector<double>> space_filling_points(std::size_t count, std::size_t dimension,
                                                      std::uint64_t seed);

}  // namespace pistonopt
