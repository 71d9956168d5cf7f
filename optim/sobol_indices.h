// Global sensitivity of one figure to the design variables.
//
// Sobol indices from Saltelli's design (design_sampling.h, saltelli_points):
// with f_A, f_B and f_ABi the figure on the rows of A, B and AB_i (N rows
// each) and V the variance of the 2N values of f_A and f_B,
//   first order  S_i  = (1/N) sum_j (f_B,j - f0) (f_ABi,j - f_A,j) / V   (Saltelli et al. 2010)
//   total        ST_i = (1/2N) sum_j (f_A,j - f_ABi,j)^2 / V            (Jansen 1999)
// with f0 the mean of the f_A and f_B values: centring leaves the estimator's
// expectation unchanged (the mean of f_ABi - f_A is 0) and cuts its variance
// when the figure's mean is large against its spread (a friction power).
// S_i is the share of the variance variable i explains alone, ST_i the share
// it takes part in, interactions included. Confidence intervals: percentile
// bootstrap over the N base rows (the same resampled rows in every matrix),
// seeded. A failed design (NaN) drops its base row from every estimator.
//
// Morris elementary effects (design_sampling.h, morris_points): for each
// trajectory and variable, EE = (f(x + delta e_i) - f(x)) / delta in units of
// the figure per unit of the variable's whole range; mu* = mean |EE| ranks the
// variables, sigma (the standard deviation of EE) shows non-linearity or
// interaction.
#pragma once

#include <cstdint>
#include <vector>

#include "optim/design_sampling.h"

namespace pistonopt {

struct SobolIndex {
  double first = 0.0, first_low = 0.0, first_high = 0.0;  // S_i and its interval
  double total = 0.0, total_low = 0.0, total_high = 0.0;  // ST_i and its interval
};

struct SobolIndices {
  double mean = 0.0;      // of the f_A and f_B values
  double variance = 0.0;  // V
  int rows_used = 0;      // base rows without a failed design
  std::vector<SobolIndex> variables;
};

struct SobolIndexOptions {
  int bootstrap = 1000;      // resamples
  double confidence = 0.95;  // of the intervals
  std::uint64_t seed = 1;
};

// values: the figure at saltelli_points(dimension, base, ...), in that order.
// Throws std::invalid_argument when the sizes disagree, fewer than 2 rows are
// usable or the figure does not vary (V = 0).
SobolIndices sobol_indices(const std::vector<double>& values, int dimension, int base,
                           const SobolIndexOptions& options = {});

struct MorrisEffect {
  double mu = 0.0;       // mean EE
  double mu_star = 0.0;  // mean |EE|
  double sigma = 0.0;    // standard deviation of EE (0 with one trajectory)
  int effects = 0;       // trajectories without a failed design on that step
};

// values: the figure at design.points, in order.
std::vector<MorrisEffect> morris_effects(const MorrisDesign& design,
                                         const std::vector<double>& values);

}  // namespace pistonopt
