// Pareto utilities for bi- and multi-objective design comparison: dominance and
// the non-dominated filter (all objectives minimised). Pure free functions
// (pagmo's utils/multi_objective.hpp style); the hypervolume of a front is left
// to pagmo.
#pragma once

#include <cstddef>
#include <vector>

namespace pistonopt {

// a dominates b: a is no worse in every objective and better in at least one.
// Both must have the same size (std::invalid_argument otherwise). Objectives
// with NaN never dominate nor are dominated (a NaN design is not comparable).
bool dominates(const std::vector<double>& a, const std::vector<double>& b);

// Indices of the non-dominated points, in input order. Duplicates (equal
// objective vectors) do not dominate each other: all copies are kept, so callers
// decide how to report ties. Points with a NaN objective are excluded. O(n^2 m).
std::vector<std::size_t> non_dominated(const std::vector<std::vector<double>>& points);

// For a bi-objective front sorted by the first objective, the knee: the point
// farthest from the straight line through the two extreme points, in
// objectives normalised to [0, 1] by the front's own ranges. Returns the index
// into `points` (which must be non-empty and all of size 2); with one or two
// points, the first (lowest first objective).
std::size_t knee_point(const std::vector<std::vector<double>>& points);

}  // namespace pistonopt
