// Dominance, the non-dominated filter and the knee point on exact small cases:
// ties, duplicates, NaN, empty input, size mismatch.
#include "optim/pareto.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace pistonopt {
namespace {

using V = std::vector<double>;

TEST(Pareto, Dominance) {
  EXPECT_TRUE(dominates(V{1, 1}, V{2, 2}));
  EXPECT_TRUE(dominates(V{1, 2}, V{1, 3}));   // equal in one, better in the other
  EXPECT_FALSE(dominates(V{1, 2}, V{1, 2}));  // equal: no dominance either way
  EXPECT_FALSE(dominates(V{1, 3}, V{2, 2}));  // a trade-off
  EXPECT_FALSE(dominates(V{2, 2}, V{1, 3}));
  EXPECT_FALSE(dominates(V{NAN, 0}, V{1, 1}));
  EXPECT_FALSE(dominates(V{1, 1}, V{NAN, 2}));
  EXPECT_TRUE(dominates(V{0, 0, 0}, V{0, 0, 1}));
  EXPECT_THROW((void)dominates(V{1}, V{1, 2}), std::invalid_argument);
}

TEST(Pareto, NonDominatedFilter) {
  EXPECT_TRUE(non_dominated({}).empty());
  EXPECT_EQ(non_dominated({V{3, 3}}), (std::vector<std::size_t>{0}));
  // A front of three, one dominated point, one duplicate of a front point, a NaN.
  const std::vector<V> pts = {V{1, 5}, V{2, 2}, V{3, 3}, V{5, 1}, V{2, 2}, V{NAN, 0}, V{4, 4}};
  EXPECT_EQ(non_dominated(pts), (std::vector<std::size_t>{0, 1, 3, 4}));
  // Ties in one objective: the better in the other wins.
  EXPECT_EQ(non_dominated({V{1, 2}, V{1, 3}, V{0, 4}}), (std::vector<std::size_t>{0, 2}));
  // Every point of a strictly convex curve is non-dominated.
  std::vector<V> curve;
  for (int i = 0; i <= 20; ++i) curve.push_back(V{i / 20.0, std::pow(1 - i / 20.0, 2)});
  EXPECT_EQ(non_dominated(curve).size(), curve.size());
}

TEST(Pareto, KneePoint) {
  // An L-shaped front: the corner is the knee.
  const std::vector<V> front = {V{0, 10}, V{1, 1}, V{10, 0}, V{5, 0.5}};
  EXPECT_EQ(knee_point(front), 1u);
  EXPECT_EQ(knee_point({V{2, 1}}), 0u);
  EXPECT_EQ(knee_point({V{3, 1}, V{1, 3}}), 1u);  // lowest first objective
  EXPECT_THROW((void)knee_point({}), std::invalid_argument);
  EXPECT_THROW((void)knee_point({V{1, 2, 3}}), std::invalid_argument);
}

}  // namespace
}  // namespace pistonopt
