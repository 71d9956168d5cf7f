// The near-optimal set of optim/near_optimal.h on hand-made evaluations: which
// designs count (feasible, within the fraction of the optimum's objective) and
// the ranges they span.
#include "optim/near_optimal.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace pistonopt {
namespace {

Evaluation design(std::vector<double> x, double objective, bool feasible = true) {
  Evaluation e;
  e.x = std::move(x);
  e.objective = objective;
  e.feasible = feasible;
  return e;
}

TEST(NearOptimalSet, RangesOfTheFeasibleDesignsWithinTheFraction) {
  const Evaluation optimum = design({4.0, 8.0}, 2.0);
  const std::vector<Evaluation> evaluations = {
      optimum,
      design({3.0, 8.0}, 2.001),          // within 0.1 %: widens the first variable down
      design({6.0, 7.5}, 2.0019),         // within too
      design({9.0, 1.0}, 2.0021),         // just beyond
      design({0.5, 0.5}, 1.5, false),     // better but infeasible
      design({12.0, 9.0}, 2.0005, false)  // near but infeasible
  };
  const NearOptimalSet set = near_optimal_set(evaluations, optimum, 1e-3);
  EXPECT_EQ(set.designs, 3);
  EXPECT_DOUBLE_EQ(set.objective_limit, 2.002);
  ASSERT_EQ(set.ranges.size(), 2u);
  EXPECT_EQ(set.ranges[0].lower, 3.0);
  EXPECT_EQ(set.ranges[0].upper, 6.0);
  EXPECT_EQ(set.ranges[1].lower, 7.5);
  EXPECT_EQ(set.ranges[1].upper, 8.0);
}

TEST(NearOptimalSet, AloneItIsThePointAndANegativeObjectiveWidensUpwards) {
  const Evaluation optimum = design({1.0}, -10.0);
  const NearOptimalSet alone = near_optimal_set({optimum}, optimum, 0.0);
  EXPECT_EQ(alone.designs, 1);
  EXPECT_EQ(alone.ranges[0].lower, 1.0);
  EXPECT_EQ(alone.ranges[0].upper, 1.0);
  // f* = -10: within 1 % means f <= -9.9.
  const NearOptimalSet set =
      near_optimal_set({optimum, design({2.0}, -9.95), design({3.0}, -9.8)}, optimum, 1e-2);
  EXPECT_DOUBLE_EQ(set.objective_limit, -9.9);
  EXPECT_EQ(set.designs, 2);
  EXPECT_EQ(set.ranges[0].upper, 2.0);
  EXPECT_THROW((void)near_optimal_set({optimum}, optimum, -1e-3), std::invalid_argument);
}

}  // namespace
}  // namespace pistonopt
