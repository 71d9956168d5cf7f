// The Pareto-front methods on problems whose front is known exactly:
//  - two convex quadratics f1 = |x - a|^2, f2 = |x - b|^2: the Pareto set is the
//    segment ab and the front the curve sqrt(f1) + sqrt(f2) = |a - b|; with
//    D = |a - b|^2 and a reference point (r1, r2), r1, r2 >= D, the hypervolume is
//    r2 D - D^2 / 6 + (r1 - D) r2;
//  - the same with a flat zero region of f2 (a disc around b, like the zero wear
//    of a full film), a constraint cutting the front, and a degenerate pair;
// plus where the epsilon bounds go and pagmo's hypervolume on exact cases.
#include "optim/pareto_front.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "optim/design_problem.h"

namespace pistonopt {
namespace {

using V = std::vector<double>;

DesignVariable variable(const std::string& key, double lower, double upper, double initial) {
  DesignVariable v;
  v.key = key;
  v.lower = lower;
  v.upper = upper;
  v.initial = initial;
  return v;
}

// f1 = |x - a|^2, f2 = max(0, |x - b|^2 - r0^2) on [-1, 2]^2, a = (0, 0), b = (1, 1).
DesignEvaluator quadratics(double r0 = 0.0, std::atomic<int>* calls = nullptr) {
  return [r0, calls](const V& x) {
    if (calls != nullptr) ++*calls;
    EvaluatorResult r;
    r.ok = true;
    r.status = DesignStatus::converged;
    const double d1 = x[0] * x[0] + x[1] * x[1];
    const double d2 = (x[0] - 1) * (x[0] - 1) + (x[1] - 1) * (x[1] - 1);
    r.figures = {{"f1", d1}, {"f2", std::max(0.0, d2 - r0 * r0)}, {"g", -d2}};
    return r;
  };
}

DesignProblem quadratic_problem(double r0 = 0.0, std::vector<FigureConstraint> constraints = {},
                                std::atomic<int>* calls = nullptr) {
  return DesignProblem({variable("x", -1, 2, 0.5), variable("y", -1, 2, -0.5)}, "f1",
                       std::move(constraints), {}, quadratics(r0, calls));
}

ParetoOptions options_for(ParetoMethod method) {
  ParetoOptions o;
  o.figure = "f2";
  o.method = method;
  o.points = 8;
  o.population = 40;
  o.generations = 40;
  o.seed = 3;
  o.reference = {2.0, 2.0};
  return o;
}

DriverOptions local_driver() {
  DriverOptions d;
  d.xtol_rel = 1e-6;
  d.ftol_rel = 1e-9;
  d.max_evaluations = 300;
  return d;
}

constexpr double kD = 2.0;  // |a - b|^2

// Euclidean distance of a point (f1, f2) from the front (t^2 D, (1 - t)^2 D),
// t in [0, 1], by sampling t finely (to 1e-4 D).
double front_distance(double f1, double f2) {
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= 20000; ++k) {
    const double t = k / 20000.0;
    best = std::min(best, std::hypot(f1 - t * t * kD, f2 - (1 - t) * (1 - t) * kD));
  }
  return best;
}

double exact_hypervolume(double r1, double r2) { return r2 * kD - kD * kD / 6 + (r1 - kD) * r2; }

TEST(ParetoFront, HypervolumeExactCases) {
  EXPECT_DOUBLE_EQ(hypervolume_2d({V{1, 1}}, V{3, 4}), 6.0);
  // A staircase of two: 2x1 + 1x3 ... the union of [1,3]x[2,4] and [2,3]x[1,4].
  EXPECT_DOUBLE_EQ(hypervolume_2d({V{1, 2}, V{2, 1}}, V{3, 4}), 2.0 * 2.0 + 1.0 * 1.0);
  // A dominated point and a duplicate change nothing; a point beyond the reference is left out.
  EXPECT_DOUBLE_EQ(hypervolume_2d({V{1, 2}, V{2, 1}, V{2, 2}, V{1, 2}, V{5, 0}}, V{3, 4}), 5.0);
  EXPECT_DOUBLE_EQ(hypervolume_2d({}, V{1, 1}), 0.0);
  EXPECT_THROW((void)hypervolume_2d({V{1, 2}}, V{1}), std::invalid_argument);
  const V ref = default_reference({V{1, 10}, V{3, 0}});
  EXPECT_DOUBLE_EQ(ref[0], 3.2);
  EXPECT_DOUBLE_EQ(ref[1], 11.0);
}

TEST(ParetoFront, MethodNamesReadBack) {
  for (const ParetoMethod m : pareto_methods()) EXPECT_EQ(parse_pareto_method(to_string(m)), m);
  EXPECT_STREQ(to_string(ParetoMethod::epsilon), "epsilon");
  EXPECT_STREQ(to_string(ParetoMethod::nsga2), "nsga2");
  EXPECT_FALSE(parse_pareto_method("moead").has_value());
  EXPECT_EQ(pareto_methods().size(), 2u);
}

TEST(ParetoFront, OptionsValidate) {
  ParetoOptions o;
  EXPECT_NO_THROW(o.validate());
  auto bad = [](auto change) {
    ParetoOptions p;
    change(p);
    EXPECT_THROW(p.validate(), std::invalid_argument);
  };
  bad([](ParetoOptions& p) { p.points = -1; });
  bad([](ParetoOptions& p) { p.gaps_per_round = 0; });
  bad([](ParetoOptions& p) { p.max_evaluations = -1; });
  bad([](ParetoOptions& p) { p.population = 30; });
  bad([](ParetoOptions& p) { p.population = 4; });
  bad([](ParetoOptions& p) { p.generations = 0; });
  bad([](ParetoOptions& p) { p.jobs = 0; });
  bad([](ParetoOptions& p) { p.reference = {1.0}; });
  bad([](ParetoOptions& p) { p.reference = {1.0, NAN}; });
  bad([](ParetoOptions& p) { p.figure.clear(); });
}

// The front is every non-dominated feasible design evaluated: sorted and
// monotone (a trade-off), and no feasible evaluation of the problem dominates a
// front point.
// (second figure: "f2" minimised, or "g" maximised).
void expect_non_dominated(const DesignProblem& problem, const ParetoFront& front,
                          const std::string& figure = "f2") {
  const double sign = figure == "g" ? -1.0 : 1.0;  // to minimised form
  for (std::size_t i = 1; i < front.front.size(); ++i) {
    EXPECT_LT(front.first[i - 1], front.first[i]);
    EXPECT_GT(sign * front.second[i - 1], sign * front.second[i]);
  }
  for (const auto& e : problem.evaluations()) {
    if (!e.feasible) continue;
    const double f2 = sign * e.result.figures.at(figure);
    for (std::size_t i = 0; i < front.front.size(); ++i) {
      const double q2 = sign * front.second[i];
      EXPECT_FALSE(e.objective <= front.first[i] && f2 <= q2 &&
                   (e.objective < front.first[i] || f2 < q2))
          << "evaluation " << e.index << " dominates front point " << i;
    }
  }
}

// Both methods reach the known front: every front point within `distance` of
// the curve (the objectives span [0, 2]), the ends reached, and the
// hypervolume within a stated fraction of the exact one (the front is a finite
// set of points, so its hypervolume is below the exact value).
void expect_on_front(const ParetoFront& front, double distance, double hv_fraction,
                     std::size_t min_points) {
  ASSERT_GE(front.front.size(), min_points) << front.note;
  for (std::size_t i = 0; i < front.front.size(); ++i) {
    EXPECT_LT(front_distance(front.first[i], front.second[i]), distance)
        << "point " << i << ": f1 " << front.first[i] << " f2 " << front.second[i];
  }
  EXPECT_LT(front.first.front(), 1e-3);  // the least-f1 end
  EXPECT_LT(front.second.back(), 1e-3);  // the least-f2 end
  const double exact = exact_hypervolume(2.0, 2.0);
  EXPECT_LE(front.hypervolume, exact * (1 + 1e-9));
  EXPECT_GE(front.hypervolume, hv_fraction * exact)
      << "hypervolume " << front.hypervolume << " of exact " << exact;
  EXPECT_EQ(front.reference, (V{2.0, 2.0}));
  EXPECT_LT(front.knee, front.front.size());
}

// Every bound solve ends on its bound and on the curve; the front of all
// evaluations (iterates included, which can lie off the curve in a gap no
// solve has filled yet) is non-dominated and covers nearly all of the exact
// hypervolume.
TEST(ParetoFront, EpsilonConstraintReachesTheQuadraticFront) {
  DesignProblem problem = quadratic_problem();
  const ParetoFront front =
      compute_pareto_front(problem, options_for(ParetoMethod::epsilon), local_driver());
  EXPECT_TRUE(front.note.empty()) << front.note;
  ASSERT_EQ(front.solves.size(), 2u + 1u + 8u);  // two anchors, the least-f2 end, 8 bounds
  for (const auto& s : front.solves) {
    ASSERT_TRUE(s.best.has_value()) << s.name << ": " << to_string(s.status) << " " << s.message;
    EXPECT_LT(front_distance(s.best->objective, s.best->result.figures.at("f2")), 1e-4) << s.name;
  }
  for (std::size_t i = 2; i < front.solves.size(); ++i) {
    const auto& s = front.solves[i];
    const double f2 = s.best->result.figures.at("f2");
    EXPECT_NEAR(f2, s.epsilon, 1e-3 * std::max(s.epsilon, 1e-3)) << s.name;  // active bound
  }
  expect_non_dominated(problem, front);
  expect_on_front(front, 0.2, 0.97, 10);
}

// The midpoint, in the second figure, of the widest gap between neighbouring
// designs of a front (objectives normalised to its ranges).
double widest_gap_midpoint(const ParetoFront& f) {
  const double range1 = f.first.back() - f.first.front();
  const double range2 = f.second.front() - f.second.back();
  double widest = -1.0, midpoint = NAN;
  for (std::size_t i = 0; i + 1 < f.front.size(); ++i) {
    const double d = std::hypot((f.first[i + 1] - f.first[i]) / range1,
                                (f.second[i] - f.second[i + 1]) / range2);
    if (d > widest) {
      widest = d;
      midpoint = 0.5 * (f.second[i] + f.second[i + 1]);
    }
  }
  return midpoint;
}

// The first bound goes in the middle of the widest gap of the front of what
// the anchors and the least-f2 end evaluated;
// no bound is placed twice; each round of bounds raises the hypervolume.
TEST(ParetoFront, BoundsFillTheWidestGaps) {
  auto run = [](int points) {
    DesignProblem problem = quadratic_problem();
    ParetoOptions o = options_for(ParetoMethod::epsilon);
    o.points = points;
    o.gaps_per_round = 1;
    return compute_pareto_front(problem, o, local_driver());
  };
  const ParetoFront ends = run(0);
  ASSERT_EQ(ends.solves.size(), 3u);
  const ParetoFront one = run(1);
  ASSERT_EQ(one.solves.size(), 4u);
  EXPECT_DOUBLE_EQ(one.solves[3].epsilon, widest_gap_midpoint(ends));
  const ParetoFront six = run(6);
  ASSERT_EQ(six.solves.size(), 9u);
  for (std::size_t i = 2; i < six.solves.size(); ++i) {
    for (std::size_t j = 2; j < i; ++j) EXPECT_NE(six.solves[i].epsilon, six.solves[j].epsilon);
  }
  EXPECT_GT(one.hypervolume, ends.hypervolume);
  EXPECT_GT(six.hypervolume, one.hypervolume);
  EXPECT_LE(six.hypervolume, exact_hypervolume(2.0, 2.0));
}

// The budget bounds the whole run's evaluations.
TEST(ParetoFront, EvaluationBudgetEndsTheBounds) {
  std::atomic<int> calls{0};
  DesignProblem problem = quadratic_problem(0.0, {}, &calls);
  ParetoOptions o = options_for(ParetoMethod::epsilon);
  o.points = 100;
  o.max_evaluations = 400;
  const ParetoFront front = compute_pareto_front(problem, o, local_driver());
  int evaluations = 0;
  for (const auto& s : front.solves) evaluations += s.evaluations;
  EXPECT_LE(evaluations, 400);
  EXPECT_LE(calls.load(), 400);
  EXPECT_GT(front.solves.size(), 3u);    // the budget leaves room for some bounds
  EXPECT_LT(front.solves.size(), 103u);  // but not for all
}

// A reference point the front does not lie inside is reported.
TEST(ParetoFront, ReferenceLeavingDesignsOutIsWarnedAbout) {
  DesignProblem problem = quadratic_problem();
  ParetoOptions o = options_for(ParetoMethod::epsilon);
  o.points = 2;
  o.reference = {1.0, 1.0};
  const ParetoFront front = compute_pareto_front(problem, o, local_driver());
  ASSERT_EQ(front.warnings.size(), 1u);
  EXPECT_NE(front.warnings[0].find("worse than the hypervolume reference (1, 1)"),
            std::string::npos)
      << front.warnings[0];
}

TEST(ParetoFront, Nsga2ReachesTheQuadraticFront) {
  DesignProblem problem = quadratic_problem();
  const ParetoFront front =
      compute_pareto_front(problem, options_for(ParetoMethod::nsga2), local_driver());
  EXPECT_EQ(front.generations, 40);
  // 40 x 40 evaluations: the front of every evaluation is spread along the
  // curve but not every point is on it.
  expect_non_dominated(problem, front);
  expect_on_front(front, 0.06, 0.97, 20);
}

TEST(ParetoFront, Nsga2IsReproducibleForAnyJobs) {
  auto run = [](int jobs) {
    DesignProblem problem = quadratic_problem();
    ParetoOptions o = options_for(ParetoMethod::nsga2);
    o.generations = 10;
    o.jobs = jobs;
    const ParetoFront f = compute_pareto_front(problem, o, local_driver());
    std::vector<V> xs;
    for (const auto& e : f.front) xs.push_back(e.x);
    return std::make_pair(xs, f.hypervolume);
  };
  const auto one = run(1);
  EXPECT_EQ(run(1), one);  // bitwise, run to run
  EXPECT_EQ(run(2), one);  // and with two threads
}

TEST(ParetoFront, EpsilonIsReproducibleForAnyJobs) {
  auto run = [](int jobs) {
    DesignProblem problem = quadratic_problem();
    ParetoOptions o = options_for(ParetoMethod::epsilon);
    o.points = 5;
    o.jobs = jobs;
    const ParetoFront f = compute_pareto_front(problem, o, local_driver());
    std::vector<V> xs;
    for (const auto& e : f.front) xs.push_back(e.x);
    return xs;
  };
  const auto one = run(1);
  EXPECT_EQ(run(3), one);
}

// A zero region of f2 (a disc of radius 0.5 around b): the front is
// f1 = (sqrt 2 - s)^2, f2 = s^2 - 1/4 for s in [1/2, sqrt 2] (s = |x - b|); its
// least-f2 end is the point of the disc nearest a, f1 = (sqrt 2 - 1/2)^2,
// f2 = 0, which the least-f2 end solve reaches (to the feasibility tolerance).
double zero_region_distance(double f1, double f2) {
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= 20000; ++k) {
    const double s = 0.5 + (std::sqrt(2.0) - 0.5) * k / 20000.0;
    best = std::min(best, std::hypot(f1 - std::pow(std::sqrt(2.0) - s, 2), f2 - (s * s - 0.25)));
  }
  return best;
}

TEST(ParetoFront, ZeroRegionOfTheSecondFigure) {
  for (const ParetoMethod method : pareto_methods()) {
    DesignProblem problem = quadratic_problem(0.5);
    const ParetoFront front = compute_pareto_front(problem, options_for(method), local_driver());
    ASSERT_FALSE(front.front.empty()) << to_string(method);
    const double zero_end = std::pow(std::sqrt(2.0) - 0.5, 2);
    EXPECT_LE(front.second.back(), 1e-6) << to_string(method);
    EXPECT_NEAR(front.first.back(), zero_end, method == ParetoMethod::epsilon ? 1e-4 : 2e-2)
        << to_string(method);
    expect_non_dominated(problem, front);
    for (std::size_t i = 0; i < front.front.size(); ++i) {
      EXPECT_LT(zero_region_distance(front.first[i], front.second[i]), 0.06)
          << to_string(method) << " point " << i;
    }
    for (std::size_t i = 0; i < front.solves.size(); ++i) {
      if (i == 1) continue;  // the least-f2 anchor: any design of the disc
      const EpsilonSolve& s = front.solves[i];
      ASSERT_TRUE(s.best) << s.name;
      EXPECT_LT(zero_region_distance(s.best->objective, s.best->result.figures.at("f2")), 1e-4)
          << s.name;
    }
  }
}

// A constraint f1 <= 1 cuts the front: no front point violates it, and NSGA-II
// (penalty) and epsilon both still find the constrained end f1 = 1.
TEST(ParetoFront, ConstraintsCutTheFront) {
  FigureConstraint c;
  c.figure = "f1";
  c.upper = true;
  c.limit = 1.0;
  c.reason = "test";
  for (const ParetoMethod method : pareto_methods()) {
    DesignProblem problem = quadratic_problem(0.0, {c});
    const ParetoFront front = compute_pareto_front(problem, options_for(method), local_driver());
    ASSERT_FALSE(front.front.empty()) << to_string(method);
    for (const double f1 : front.first) EXPECT_LE(f1, 1.0 + 1e-6) << to_string(method);
    // The constrained least-f2 end: f1 = 1 on the segment, f2 = (sqrt 2 - 1)^2.
    EXPECT_NEAR(front.second.back(), std::pow(std::sqrt(2.0) - 1.0, 2),
                method == ParetoMethod::epsilon ? 1e-4 : 1e-2)
        << to_string(method);
  }
}

// The second figure maximised: g = -|x - b|^2 maximised is f2 minimised, so the
// front is the same curve.
TEST(ParetoFront, MaximisedSecondFigure) {
  DesignProblem problem = quadratic_problem();
  ParetoOptions o = options_for(ParetoMethod::epsilon);
  o.figure = "g";
  o.maximise = true;
  o.reference = {2.0, -2.0};  // in the figure's own sign
  const ParetoFront front = compute_pareto_front(problem, o, local_driver());
  ASSERT_GE(front.front.size(), 5u);
  expect_non_dominated(problem, front, "g");
  for (const auto& s : front.solves) {
    ASSERT_TRUE(s.best) << s.name;
    EXPECT_LT(front_distance(s.best->objective, -s.best->result.figures.at("g")), 1e-4) << s.name;
  }
  EXPECT_EQ(front.reference, (V{2.0, 2.0}));                         // minimised form
  EXPECT_GE(front.hypervolume, 0.90 * exact_hypervolume(2.0, 2.0));  // as the minimised case
}

// Same figure twice: no trade-off, a one-point front and a note saying why.
TEST(ParetoFront, DegenerateFront) {
  DesignProblem problem = quadratic_problem();
  ParetoOptions o = options_for(ParetoMethod::epsilon);
  o.figure = "f1";
  const ParetoFront front = compute_pareto_front(problem, o, local_driver());
  EXPECT_NE(front.note.find("degenerate"), std::string::npos) << front.note;
  ASSERT_EQ(front.front.size(), 1u);
  EXPECT_LT(front.first[0], 1e-6);
}

// Failed designs (half of the space fails to simulate) are recorded and the run
// goes on; no front point is a failed design.
TEST(ParetoFront, FailedDesignsAreNotFatal) {
  for (const ParetoMethod method : pareto_methods()) {
    DesignProblem problem({variable("x", -1, 2, 0.5), variable("y", -1, 2, -0.5)}, "f1", {}, {},
                          [](const V& x) {
                            EvaluatorResult r = quadratics()(x);
                            if (x[0] + x[1] > 1.6) {
                              r.ok = false;
                              r.status = DesignStatus::not_converged;
                              r.reason = "test: x + y > 1.6";
                            }
                            return r;
                          });
    const ParetoFront front = compute_pareto_front(problem, options_for(method), local_driver());
    ASSERT_FALSE(front.front.empty()) << to_string(method);
    int failed = 0;
    for (const auto& e : problem.evaluations()) failed += e.result.ok ? 0 : 1;
    EXPECT_GT(failed, 0) << to_string(method);
    for (const auto& e : front.front) {
      EXPECT_TRUE(e.result.ok) << to_string(method);
      EXPECT_LE(e.x[0] + e.x[1], 1.6) << to_string(method);
    }
  }
}

// The stop callback ends the run early with what it has.
TEST(ParetoFront, StopEndsTheRun) {
  DesignProblem problem = quadratic_problem();
  ParetoRunHooks hooks;
  std::atomic<int> polls{0};
  hooks.stop = [&polls] { return ++polls > 3; };
  const ParetoFront front =
      compute_pareto_front(problem, options_for(ParetoMethod::nsga2), local_driver(), hooks);
  EXPECT_TRUE(front.stopped);
  EXPECT_LT(front.generations, 40);
}

}  // namespace
}  // namespace pistonopt
