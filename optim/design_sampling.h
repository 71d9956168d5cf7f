// Designs of experiments in the unit cube [0, 1)^d: the points a sample
// evaluates, before they are scaled to the variables' bounds. Every method is
// seeded and gives the same points for the same arguments on any machine.
//
// - Sobol: the first points of Sobol's low-discrepancy sequence (the all-zero
//   point, then boost::random::sobol's, Joe-Kuo direction numbers), randomised
//   by a digital shift: every coordinate's 64-bit digits XOR-ed with a seeded
//   random word per dimension. The shift keeps the net structure (the first
//   2^m points put one point in each interval [k/2^m, (k+1)/2^m) of every
//   coordinate) and makes each point uniformly distributed.
// - Latin hypercube: each coordinate's n strata [k/n, (k+1)/n) hold exactly one
//   point, the strata permuted independently per coordinate, the point uniform
//   inside its stratum.
// - Grid: the full factorial of `levels[i]` equally spaced values per
//   coordinate, both ends included (a single level is the midpoint 0.5).
// - Saltelli: the design of the Sobol-index estimators (sobol_indices.h).
// - Morris: r one-at-a-time trajectories on a p-level grid (sobol_indices.h).
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

namespace pistonopt {

enum class SamplingMethod { sobol, lhs, grid, saltelli, morris };
const char* to_string(SamplingMethod method);  // "sobol", "lhs", "grid", "saltelli", "morris"
std::optional<SamplingMethod> parse_sampling_method(std::string_view text);

using UnitPoints = std::vector<std::vector<double>>;  // [point][coordinate], in [0, 1]

// Throw std::invalid_argument for dimension < 1 or count < 1 (levels < 1).
UnitPoints sobol_points(int dimension, int count, std::uint64_t seed);
UnitPoints latin_hypercube_points(int dimension, int count, std::uint64_t seed);
UnitPoints grid_points(const std::vector<int>& levels);

// Saltelli's design for first-order and total Sobol indices: base matrices A
// and B of `base` rows each (columns 0..d-1 and d..2d-1 of one shifted Sobol
// sequence of dimension 2d), then for every variable i the matrix AB_i: A
// with column i taken from B. The points are A, B, AB_0, ..., AB_{d-1}, row by
// row: base x (d + 2) in all.
UnitPoints saltelli_points(int dimension, int base, std::uint64_t seed);

// Morris's elementary-effects design: `trajectories` paths of d + 1 points on
// the grid {0, 1/(p-1), ..., 1} of p = `levels` (even) values; each path
// starts at a random grid point with every coordinate <= 1 - delta, delta =
// p / (2 (p - 1)), and moves the coordinates one at a time in a random order
// by +delta. Points path by path: trajectories x (d + 1) in all.
struct MorrisDesign {
  int dimension = 0;
  int trajectories = 0;
  double delta = 0.0;
  UnitPoints points;
  // order[t][k]: the coordinate that step k of path t moves.
  std::vector<std::vector<int>> order;
};
MorrisDesign morris_points(int dimension, int trajectories, int levels, std::uint64_t seed);

}  // namespace pistonopt
