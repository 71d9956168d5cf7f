#include "optim/drivers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <ostream>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "optim/design_problem.h"
#include "optim/sensitivity.h"
#include "optim/sobol.h"

namespace pistonopt {
namespace {

using Figures = std::map<std::string, double>;
using Analytic = std::function<Figures(const std::vector<double>&)>;

DesignVariable variable(const std::string& key, double lower, double upper, double initial) {
  DesignVariable v;
  v.key = key;
  v.unit = "mm";
  v.lower = lower;
  v.upper = upper;
  v.initial = initial;
  return v;
}

// An evaluator from analytic figures, counting its calls.
DesignEvaluator analytic(Analytic figures, std::atomic<int>* calls = nullptr) {
  return [figures = std::move(figures), calls](const std::vector<double>& x) {
    if (calls != nullptr) ++*calls;
    EvaluatorResult r;
    r.ok = true;
    r.status = DesignStatus::converged;
    r.figures = figures(x);
    return r;
  };
}

double distance(const std::vector<double>& a, const std::vector<double>& b) {
  double sum = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(sum);
}

// f = 1 + (x - 0.3)^2 + 2 (y + 0.7)^2 on [-2, 2]^2: interior minimum at (0.3, -0.7).
// (The + 1 keeps f positive, as the Ceres driver needs.)
const std::vector<double> kQuadraticOptimum = {0.3, -0.7};
Figures quadratic(const std::vector<double>& x) {
  const double dx = x[0] - 0.3, dy = x[1] + 0.7;
  return {{"f", 1.0 + dx * dx + 2.0 * dy * dy}};
}

// Rosenbrock, minimum 0 at (1, 1).
Figures rosenbrock(const std::vector<double>& x) {
  const double a = 1.0 - x[0], b = x[1] - x[0] * x[0];
  return {{"f", a * a + 100.0 * b * b}};
}

// f = x^2 + y^2 with s = x + y >= 1: minimum at (0.5, 0.5), multiplier 1.
Figures disc(const std::vector<double>& x) {
  return {{"f", x[0] * x[0] + x[1] * x[1]}, {"s", x[0] + x[1]}};
}

std::vector<DesignVariable> square(double x0, double y0) {
  return {variable("x", -2.0, 2.0, x0), variable("y", -2.0, 2.0, y0)};
}

// Per-algorithm budget and tolerances (Euclidean distance to the known
// optimum; the box is 4 wide, so 4e-3 is 1e-3 of the range). The local
// algorithms converge to xtol_rel = 1e-6; the global ones are limited by their
// budget: DIRECT-L's trisection reaches ~range / 3^k, ISRES's population
// contracts stochastically, so their bounds are looser, and Rosenbrock's
// curved valley needs a larger budget. rosenbrock_tol < 0: Rosenbrock not run
// (Ceres' single residual sqrt(f) degenerates to a scaled gradient method
// there: 0.16 from the optimum after 6000 designs). constrained_tol is for the
// best FEASIBLE point: the exact constraint drivers (COBYLA, AUGLAG) approach
// the boundary; the penalty drivers (BOBYQA, SBPLX with the sequential
// penalty; Ceres with a softplus penalty whose minimiser is about 5e-3 inside,
// see optim/ceres_driver.cc) see feasible points near it.
struct AlgorithmCase {
  Algorithm algorithm;
  int budget;
  double quadratic_tol;
  int rosenbrock_budget;
  double rosenbrock_tol;
  double constrained_tol;
};

const AlgorithmCase kCases[] = {
    {Algorithm::ln_cobyla, 2000, 4e-3, 12000, 1e-2, 1e-3},
    {Algorithm::ln_bobyqa, 2000, 4e-3, 6000, 1e-2, 2e-3},
    {Algorithm::ln_sbplx, 3000, 4e-3, 6000, 1e-2, 2e-3},
    {Algorithm::ln_neldermead, 4000, 4e-3, 6000, 1e-2, 2e-3},
    {Algorithm::gn_orig_direct_l, 2000, 2e-2, 6000, 1e-2, 5e-2},
    {Algorithm::gn_isres, 10000, 2e-2, 20000, 1e-2, 1e-2},
    {Algorithm::ceres, 2000, 4e-3, 0, -1.0, 1e-2},
};

DriverOptions options_for(const AlgorithmCase& c) {
  DriverOptions o;
  o.algorithm = c.algorithm;
  o.max_evaluations = c.budget;
  o.xtol_rel = 1e-6;
  o.ftol_rel = 1e-10;
  o.initial_step = 0.1;
  return o;
}

void PrintTo(const AlgorithmCase& c, std::ostream* out) { *out << to_string(c.algorithm); }

class Drivers : public ::testing::TestWithParam<AlgorithmCase> {};

std::string case_name(const ::testing::TestParamInfo<AlgorithmCase>& info) {
  return to_string(info.param.algorithm);
}

TEST_P(Drivers, BoundedQuadraticInteriorOptimum) {
  DesignProblem problem(square(1.5, 1.0), "f", {}, {}, analytic(quadratic));
  const OptimiserResult r = run_driver(problem, options_for(GetParam()), problem.initial());
  ASSERT_TRUE(r.best.has_value()) << r.message;
  EXPECT_LT(distance(r.best->x, kQuadraticOptimum), GetParam().quadratic_tol) << r.message;
  EXPECT_TRUE(r.status == OptimiserStatus::converged ||
              r.status == OptimiserStatus::max_evaluations)
      << to_string(r.status);
  EXPECT_TRUE(r.active_constraints.empty());
  EXPECT_GT(r.evaluations, 0);
  // + 1: the initial design (the reference objective) for DIRECT, which does not start there.
  EXPECT_LE(r.evaluations, GetParam().budget + 1);
}

// The NLopt drivers (rosenbrock_tol > 0).
class RosenbrockDrivers : public Drivers {};

TEST_P(RosenbrockDrivers, FromTheClassicStart) {
  DesignProblem problem(square(-1.2, 1.0), "f", {}, {}, analytic(rosenbrock));
  DriverOptions o = options_for(GetParam());
  o.max_evaluations = GetParam().rosenbrock_budget;
  o.xtol_rel = 1e-8;
  o.ftol_rel = 1e-14;
  const OptimiserResult r = run_driver(problem, o, problem.initial());
  ASSERT_TRUE(r.best.has_value()) << r.message;
  EXPECT_LT(distance(r.best->x, {1.0, 1.0}), GetParam().rosenbrock_tol) << r.message;
}

void expect_constrained_optimum(const OptimiserResult& r, const DesignProblem& problem,
                                double tol) {
  ASSERT_TRUE(r.best.has_value()) << to_string(r.status) << ": " << r.message;
  EXPECT_TRUE(r.best->feasible);
  EXPECT_GE(r.best->x[0] + r.best->x[1], 1.0 - problem.feasibility_tolerance());
  EXPECT_LT(distance(r.best->x, {0.5, 0.5}), tol) << r.message;
  // At the optimum f = 0.5; feasibility means f >= 0.5 up to the tolerance.
  EXPECT_GE(r.best->objective, 0.5 - 1e-6);
}

TEST_P(Drivers, ActiveFigureConstraint) {
  FigureConstraint c;
  c.figure = "s";
  c.upper = false;  // s >= 1
  c.limit = 1.0;
  DesignProblem problem(square(1.2, 1.6), "f", {c}, {}, analytic(disc));
  const OptimiserResult r = run_driver(problem, options_for(GetParam()), problem.initial());
  expect_constrained_optimum(r, problem, GetParam().constrained_tol);
  ASSERT_TRUE(r.best.has_value()) << to_string(r.status) << ": " << r.message;
  ASSERT_EQ(r.best->constraints.size(), 1u);
  // The best point is on the constraint (within the 1e-3 the drivers report
  // active constraints at), so s is reported active, without a multiplier.
  EXPECT_LE(std::abs(r.best->constraints[0]), 1e-3);
  ASSERT_EQ(r.active_constraints.size(), 1u);
  EXPECT_EQ(r.active_constraints[0], "s");
  ASSERT_EQ(r.sensitivities.size(), 1u);
  EXPECT_TRUE(std::isnan(r.sensitivities[0]));  // optimum_sensitivity fills them in
}

// f = x^2 + y^2 with x + y >= L has f* = L^2 / 2: d f* / d L = L = 1 at L = 1.
// The differences of a quadratic are exact, so the multiplier is to rounding.
TEST(LimitSensitivities, FigureConstraintMultiplierIsTheSlopeOfTheOptimum) {
  FigureConstraint c;
  c.figure = "s";
  c.upper = false;  // s >= 1
  c.limit = 1.0;
  DesignProblem problem(square(1.2, 1.6), "f", {c}, {}, analytic(disc));
  const Evaluation optimum = problem.evaluate({0.5, 0.5});
  const auto active = active_constraints(optimum);
  ASSERT_EQ(active, std::vector<std::size_t>{0});
  const OptimumSensitivity sensitivity = optimum_sensitivity(problem, optimum, active);
  ASSERT_TRUE(sensitivity.ok);
  const auto& s = sensitivity.d_objective_d_limit;
  ASSERT_EQ(s.size(), 1u);
  EXPECT_NEAR(s[0], 1.0, 1e-9);
  // The gradients at (0.5, 0.5): of f = x^2 + y^2 and of the figure s = x + y.
  EXPECT_NEAR(sensitivity.objective_gradient[0], 1.0, 1e-9);
  EXPECT_NEAR(sensitivity.objective_gradient[1], 1.0, 1e-9);
  ASSERT_EQ(sensitivity.constraint_gradients.size(), 1u);
  EXPECT_NEAR(sensitivity.constraint_gradients[0][0], 1.0, 1e-9);
  EXPECT_NEAR(sensitivity.constraint_gradients[0][1], 1.0, 1e-9);
  EXPECT_EQ(sensitivity.bound_side, (std::vector<int>{0, 0}));
  // The same with the limit as an upper bound of -s: -(x + y) <= -1, slope -L = -1 per unit of b.
  LinearConstraint l;
  l.name = "sum";
  l.a = {-1.0, -1.0};
  l.b = -1.0;
  DesignProblem linear(square(1.2, 1.6), "f", {}, {l}, analytic(disc));
  const Evaluation at = linear.evaluate({0.5, 0.5});
  EXPECT_NEAR(optimum_sensitivity(linear, at, active_constraints(at)).d_objective_d_limit[0], -1.0,
              1e-9);
}

// An active bound takes its own multiplier: f = (x - 3)^2 + y^2 with x <= 2
// (the box) and y >= L has f* = 1 + L^2, d f* / d L = 2 L = 1 at L = 0.5; the
// bound's pull on x must not leak into it. A finite step that reaches a kink
// (the box edge) is taken one-sided.
TEST(LimitSensitivities, ActiveBoundsDoNotLeakIntoTheConstraints) {
  const auto shifted = [](const std::vector<double>& x) -> Figures {
    return {{"f", (x[0] - 3.0) * (x[0] - 3.0) + x[1] * x[1]}, {"y", x[1]}};
  };
  FigureConstraint c;
  c.figure = "y";
  c.upper = false;
  c.limit = 0.5;
  c.scale = 2.0;  // the scale of the constraint value must not change d f* / d limit
  DesignProblem problem(square(1.0, 1.0), "f", {c}, {}, analytic(shifted));
  const Evaluation optimum = problem.evaluate({2.0, 0.5});
  const OptimumSensitivity sensitivity =
      optimum_sensitivity(problem, optimum, active_constraints(optimum));
  ASSERT_TRUE(sensitivity.ok);
  const auto& s = sensitivity.d_objective_d_limit;
  ASSERT_EQ(s.size(), 1u);
  EXPECT_NEAR(s[0], 1.0, 1e-9);
  // The bound x <= 2 has its own slope: f* = (u - 3)^2 + L^2, d f* / d u = 2 (u - 3)
  // = -2, from the one-sided difference at the bound (error h = 4e-3 of it).
  EXPECT_EQ(sensitivity.bound_side, (std::vector<int>{1, 0}));
  EXPECT_NEAR(sensitivity.d_objective_d_bound[0], -2.0, 5e-3);
  EXPECT_TRUE(std::isnan(sensitivity.d_objective_d_bound[1]));
}

// With only a bound active (no constraint), the bound's slope is the
// objective's: f = (x - 3)^2 + (y + 1)^2 on the box has its optimum at (2, -1),
// x on its upper bound, y free: d f* / d u_x = d f / d x = -2, d f / d y = 0.
TEST(LimitSensitivities, ABoundAloneHasTheObjectivesSlope) {
  const auto corner = [](const std::vector<double>& x) -> Figures {
    return {{"f", (x[0] - 3.0) * (x[0] - 3.0) + (x[1] + 1.0) * (x[1] + 1.0)}};
  };
  DesignProblem problem(square(1.0, 1.0), "f", {}, {}, analytic(corner));
  const Evaluation optimum = problem.evaluate({2.0, -1.0});
  const OptimumSensitivity s = optimum_sensitivity(problem, optimum, {});
  ASSERT_TRUE(s.ok);
  EXPECT_TRUE(s.d_objective_d_limit.empty());
  EXPECT_NEAR(s.objective_gradient[1], 0.0, 1e-9);
  EXPECT_EQ(s.bound_side, (std::vector<int>{1, 0}));
  EXPECT_NEAR(s.d_objective_d_bound[0], -2.0, 5e-3);
  EXPECT_NEAR(s.d_objective_d_bound[0], s.objective_gradient[0], 1e-12);
}

TEST_P(Drivers, ActiveLinearConstraint) {
  LinearConstraint c;
  c.name = "sum";
  c.a = {-1.0, -1.0};  // -(x + y) <= -1
  c.b = -1.0;
  DesignProblem problem(square(1.2, 1.6), "f", {}, {c}, analytic(disc));
  const OptimiserResult r = run_driver(problem, options_for(GetParam()), problem.initial());
  expect_constrained_optimum(r, problem, GetParam().constrained_tol);
}

// The evaluator fails for x > 1 (ok = false, or a throw the problem records);
// the start is next to that region, so the first steps probe it.
void run_with_failures(const AlgorithmCase& param, bool throws) {
  const Analytic figures = quadratic;
  DesignEvaluator evaluator = [figures, throws](const std::vector<double>& x) {
    EvaluatorResult r;
    if (x[0] > 1.0) {
      if (throws) throw std::runtime_error("solver blew up");
      r.status = DesignStatus::not_converged;
      r.reason = "no periodic state";
      return r;
    }
    r.ok = true;
    r.figures = figures(x);
    return r;
  };
  DesignProblem problem(square(0.9, 1.0), "f", {}, {}, evaluator);
  DriverOptions o = options_for(param);
  o.initial_step = 0.25;
  const OptimiserResult r = run_driver(problem, o, problem.initial());
  int failed = 0;
  for (const auto& e : problem.evaluations()) {
    if (e.result.ok) continue;
    ++failed;
    EXPECT_FALSE(e.feasible);
    EXPECT_GT(e.x[0], 1.0);
    EXPECT_FALSE(e.result.reason.empty());
    if (throws) {
      EXPECT_EQ(e.result.reason, "solver blew up");
    }
  }
  EXPECT_GT(failed, 0) << "the run never probed the failing region";
  ASSERT_TRUE(r.best.has_value()) << r.message;
  EXPECT_TRUE(r.best->result.ok);
  EXPECT_LT(distance(r.best->x, kQuadraticOptimum), 2.0 * param.quadratic_tol) << r.message;
}

TEST_P(Drivers, FailedDesignsAreRecordedAndTheRunGoesOn) { run_with_failures(GetParam(), false); }

TEST_P(Drivers, EvaluatorExceptionIsAFailedDesign) { run_with_failures(GetParam(), true); }

TEST_P(Drivers, StopEndsTheRunWithTheBestPoint) {
  std::atomic<int> calls{0};
  DesignProblem problem(square(1.5, 1.0), "f", {}, {}, analytic(quadratic, &calls));
  const OptimiserResult r = run_driver(problem, options_for(GetParam()), problem.initial(),
                                       [&calls] { return calls.load() >= 6; });
  EXPECT_EQ(r.status, OptimiserStatus::forced_stop) << r.message;
  ASSERT_TRUE(r.best.has_value());
  // Stopped at the first poll after the 6th simulation; the best is the best seen.
  EXPECT_EQ(calls.load(), 6);
  EXPECT_EQ(r.simulations, 6);
  const auto seen = problem.best_feasible();
  ASSERT_TRUE(seen.has_value());
  EXPECT_EQ(r.best->x, seen->x);
}

TEST_P(Drivers, MaxTimeEndsTheRun) {
  DesignEvaluator slow = [](const std::vector<double>& x) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    EvaluatorResult r;
    r.ok = true;
    r.figures = quadratic(x);
    return r;
  };
  DesignProblem problem(square(1.5, 1.0), "f", {}, {}, slow);
  DriverOptions o = options_for(GetParam());
  o.max_evaluations = 100000;
  o.max_time_s = 0.2;
  const OptimiserResult r = run_driver(problem, o, problem.initial());
  EXPECT_EQ(r.status, OptimiserStatus::max_time) << r.message;
  ASSERT_TRUE(r.best.has_value());
  // About 10 evaluations fit; the limit is checked between evaluations, so the
  // run overshoots by at most one (20 ms) plus scheduling.
  EXPECT_LT(r.wall_time_s, 0.5);
  EXPECT_GE(r.evaluations, 3);
}

TEST_P(Drivers, OneSimulationPerDesign) {
  std::atomic<int> calls{0};
  FigureConstraint c;
  c.figure = "s";
  c.upper = false;
  c.limit = 1.0;
  LinearConstraint l;
  l.name = "x_below_y_plus_1";
  l.a = {1.0, -1.0};
  l.b = 1.0;
  DesignProblem problem(square(1.2, 1.6), "f", {c}, {l}, analytic(disc, &calls));
  DriverOptions o = options_for(GetParam());
  o.max_evaluations = 300;
  const OptimiserResult r = run_driver(problem, o, problem.initial());
  const auto all = problem.evaluations();
  EXPECT_EQ(calls.load(), problem.simulations());
  EXPECT_EQ(r.simulations, calls.load());
  EXPECT_EQ(r.evaluations, calls.load());
  EXPECT_EQ(static_cast<int>(all.size()), calls.load());
  // A second identical run is served by the cache: the same designs, no simulation.
  const OptimiserResult again = run_driver(problem, o, problem.initial());
  EXPECT_EQ(again.simulations, 0);
  EXPECT_EQ(again.evaluations, r.evaluations);
  ASSERT_TRUE(again.best && r.best);
  EXPECT_EQ(again.best->x, r.best->x);
}

Figures stretched_quadratic(const std::vector<double>& x) {
  const double dx = x[0] - 0.3, dy = x[1] - 50.0;
  return {{"f", 1.0 + dx * dx + dy * dy / 1000.0}};
}

// With unequal ranges NLopt's COBYLA and BOBYQA rescale the variables and hand
// back the start perturbed by an ulp; the driver maps it to the start, so the
// initial design is simulated once.
TEST_P(Drivers, TheStartIsSimulatedOnce) {
  std::atomic<int> calls{0};
  const std::vector<DesignVariable> vars = {variable("x", -2.3, 2.9, 1.1),
                                            variable("y", 0.7, 103.0, 31.7)};
  DesignProblem problem(vars, "f", {}, {}, analytic(stretched_quadratic, &calls));
  DriverOptions o = options_for(GetParam());
  o.max_evaluations = 40;
  const auto start = problem.initial();
  run_driver(problem, o, start);
  for (const auto& e : problem.evaluations()) {
    if (e.x == start) continue;
    EXPECT_GT(distance(e.x, start), 1e-9) << "a second simulation of the start";
  }
  EXPECT_EQ(calls.load(), problem.simulations());
}

// f = (x^2 - 1)^2 + 0.3 x + 1 on [-2, 2]: wells near -1 (global) and +1 (local).
Figures two_well(const std::vector<double>& x) {
  const double q = x[0] * x[0] - 1.0;
  return {{"f", q * q + 0.3 * x[0] + 1.0}};
}
// The stationary point of f near x0 (Newton on f' = 4x(x^2 - 1) + 0.3).
double two_well_minimum(double x0) {
  double x = x0;
  for (int i = 0; i < 50; ++i) x -= (4.0 * x * (x * x - 1.0) + 0.3) / (12.0 * x * x - 4.0);
  return x;
}

// The local drivers (not GN_*).
class LocalDrivers : public Drivers {};

TEST_P(LocalDrivers, MultistartFindsTheGlobalWell) {
  const Algorithm algorithm = GetParam().algorithm;
  const double local = two_well_minimum(1.0), global = two_well_minimum(-1.0);
  DesignProblem problem({variable("x", -2.0, 2.0, 1.5)}, "f", {}, {}, analytic(two_well));
  DriverOptions o = options_for(GetParam());
  o.max_evaluations = 400;
  const OptimiserResult single = run_driver(problem, o, problem.initial());
  ASSERT_TRUE(single.best.has_value()) << single.message;
  if (algorithm == Algorithm::ceres) {
    // Gauss-Newton on the single residual sqrt(f / f_ref) aims at f = 0 and
    // leaps; the trust region accepts a leap into the other well whenever it
    // lowers f, so from 1.5 Ceres may end in either well (here: the global one).
    EXPECT_LT(std::min(std::abs(single.best->x[0] - local), std::abs(single.best->x[0] - global)),
              1e-3)
        << single.message;
  } else {
    EXPECT_NEAR(single.best->x[0], local, 1e-3) << single.message;
  }
  o.starts = 4;
  const OptimiserResult multi = run_multistart(problem, o);
  ASSERT_TRUE(multi.best.has_value()) << multi.message;
  EXPECT_NEAR(multi.best->x[0], global, 1e-3) << multi.message;
  EXPECT_EQ(multi.driver.rfind("multistart(4)x", 0), 0u) << multi.driver;
}

std::set<std::vector<double>> designs(const DesignProblem& problem) {
  std::set<std::vector<double>> out;
  for (const auto& e : problem.evaluations()) out.insert(e.x);
  return out;
}

TEST_P(Drivers, MultistartIndependentOfJobs) {
  FigureConstraint c;
  c.figure = "s";
  c.upper = false;
  c.limit = 1.0;
  DriverOptions o = options_for(GetParam());
  o.max_evaluations = 150;
  o.starts = 5;
  o.seed = 7;
  std::vector<OptimiserResult> results;
  std::vector<std::set<std::vector<double>>> seen;
  for (const int jobs : {1, 2, 3}) {
    std::atomic<int> calls{0};
    DesignProblem problem(square(1.2, 1.6), "f", {c}, {}, analytic(disc, &calls));
    o.jobs = jobs;
    results.push_back(run_multistart(problem, o));
    seen.push_back(designs(problem));
    // Counts over all starts: distinct designs, each simulated once.
    EXPECT_EQ(results.back().simulations, calls.load());
    EXPECT_EQ(results.back().evaluations, calls.load());
  }
  for (std::size_t i = 1; i < results.size(); ++i) {
    ASSERT_TRUE(results[i].best && results[0].best);
    EXPECT_EQ(results[i].best->x, results[0].best->x);
    EXPECT_EQ(results[i].status, results[0].status);
    EXPECT_EQ(results[i].evaluations, results[0].evaluations);
    EXPECT_EQ(seen[i], seen[0]);
  }
}

struct HistoryWriteError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

TEST_P(Drivers, ExceptionFromTheProblemReachesTheCaller) {
  DesignProblem problem(square(1.5, 1.0), "f", {}, {}, analytic(quadratic));
  int seen = 0;
  problem.set_observer([&seen](const Evaluation&) {
    if (++seen == 4) throw HistoryWriteError("disk full");
  });
  DriverOptions o = options_for(GetParam());
  try {
    run_driver(problem, o, problem.initial());
    ADD_FAILURE() << "no exception";
  } catch (const HistoryWriteError& e) {
    EXPECT_STREQ(e.what(), "disk full");
  }
  EXPECT_EQ(seen, 4);  // nothing evaluated after the failure
}

std::vector<AlgorithmCase> cases_where(bool (*keep)(const AlgorithmCase&)) {
  std::vector<AlgorithmCase> out;
  for (const auto& c : kCases) {
    if (keep(c)) out.push_back(c);
  }
  return out;
}

INSTANTIATE_TEST_SUITE_P(Algorithms, Drivers, ::testing::ValuesIn(kCases), case_name);
INSTANTIATE_TEST_SUITE_P(Algorithms, RosenbrockDrivers,
                         ::testing::ValuesIn(cases_where([](const AlgorithmCase& c) {
                           return c.rosenbrock_tol > 0.0;
                         })),
                         case_name);
INSTANTIATE_TEST_SUITE_P(Algorithms, LocalDrivers,
                         ::testing::ValuesIn(cases_where([](const AlgorithmCase& c) {
                           return std::string(to_string(c.algorithm)).rfind("GN_", 0) != 0;
                         })),
                         case_name);

TEST(Drivers, EveryAlgorithmIsListed) {
  std::set<Algorithm> listed(driver_algorithms().begin(), driver_algorithms().end());
  for (const auto& c : kCases) EXPECT_EQ(listed.count(c.algorithm), 1u) << to_string(c.algorithm);
  EXPECT_EQ(listed.size(), std::size(kCases));
}

TEST(Drivers, AlgorithmNamesReadBack) {
  for (const Algorithm a : driver_algorithms()) {
    EXPECT_EQ(parse_algorithm(to_string(a)), a) << to_string(a);
  }
  EXPECT_STREQ(to_string(Algorithm::ln_cobyla), "LN_COBYLA");
  EXPECT_STREQ(to_string(Algorithm::gn_orig_direct_l), "GN_ORIG_DIRECT_L");
  EXPECT_STREQ(to_string(Algorithm::ceres), "ceres");
  EXPECT_FALSE(parse_algorithm("LD_LBFGS").has_value());
  EXPECT_FALSE(parse_algorithm("ln_cobyla").has_value());  // the names are case-sensitive
  EXPECT_FALSE(parse_algorithm("").has_value());
}

TEST(Drivers, MultistartExceptionFromAnyThreadReachesTheCaller) {
  DesignProblem problem(square(1.5, 1.0), "f", {}, {}, analytic(quadratic));
  std::atomic<int> seen{0};
  problem.set_observer([&seen](const Evaluation&) {
    if (++seen == 30) throw HistoryWriteError("disk full");
  });
  DriverOptions o;
  o.starts = 4;
  o.jobs = 2;
  EXPECT_THROW(run_multistart(problem, o), HistoryWriteError);
}

TEST(Drivers, MultistartStopEndsEveryStart) {
  std::atomic<int> calls{0};
  DesignProblem problem(square(1.5, 1.0), "f", {}, {}, analytic(quadratic, &calls));
  DriverOptions o;
  o.starts = 6;
  o.jobs = 2;
  const OptimiserResult r = run_multistart(problem, o, [&calls] { return calls.load() >= 10; });
  EXPECT_EQ(r.status, OptimiserStatus::forced_stop) << r.message;
  ASSERT_TRUE(r.best.has_value());
  // Each of the two running starts may finish the evaluation it is in.
  EXPECT_LE(calls.load(), 12);
}

TEST(Drivers, NoFeasiblePoint) {
  FigureConstraint c;
  c.figure = "s";
  c.upper = false;
  c.limit = 10.0;  // x + y >= 10 is impossible in [-2, 2]^2
  DesignProblem problem(square(1.2, 1.6), "f", {c}, {}, analytic(disc));
  DriverOptions o;
  o.max_evaluations = 100;
  const OptimiserResult r = run_driver(problem, o, problem.initial());
  EXPECT_EQ(r.status, OptimiserStatus::no_feasible_point);
  EXPECT_FALSE(r.best.has_value());
  EXPECT_GT(r.evaluations, 0);
}

TEST(DriverOptions, DefaultsAreValid) { EXPECT_NO_THROW(DriverOptions{}.validate()); }

TEST(DriverOptions, EachInvalidFieldIsNamed) {
  const auto expect_invalid = [](const std::string& field, auto change) {
    DriverOptions o;
    change(o);
    try {
      o.validate();
      ADD_FAILURE() << field << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  expect_invalid("initial_step", [](DriverOptions& o) { o.initial_step = 0.0; });
  expect_invalid("initial_step", [](DriverOptions& o) { o.initial_step = 1.5; });
  expect_invalid("xtol_rel", [](DriverOptions& o) { o.xtol_rel = 0.0; });
  expect_invalid("ftol_rel", [](DriverOptions& o) { o.ftol_rel = -1.0; });
  expect_invalid("ftol_rel", [](DriverOptions& o) { o.ftol_rel = std::nan(""); });
  expect_invalid("max_evaluations", [](DriverOptions& o) { o.max_evaluations = 0; });
  expect_invalid("max_time_s", [](DriverOptions& o) { o.max_time_s = -1.0; });
  expect_invalid("starts", [](DriverOptions& o) { o.starts = 0; });
  expect_invalid("jobs", [](DriverOptions& o) { o.jobs = 0; });
  expect_invalid("ceres_relative_step", [](DriverOptions& o) { o.ceres_relative_step = 0.5; });
  expect_invalid("ceres_relative_step", [](DriverOptions& o) { o.ceres_relative_step = 0.0; });
  expect_invalid("penalty_weight", [](DriverOptions& o) { o.penalty_weight = 0.0; });
  expect_invalid("reference_objective", [](DriverOptions& o) {
    o.reference_objective = std::numeric_limits<double>::infinity();
  });
}

TEST(DriverOptions, RunDriverValidatesAndChecksTheStart) {
  DesignProblem problem(square(1.5, 1.0), "f", {}, {}, analytic(quadratic));
  DriverOptions o;
  o.jobs = 0;
  EXPECT_THROW(run_driver(problem, o, problem.initial()), std::invalid_argument);
  EXPECT_THROW(run_driver(problem, DriverOptions{}, {1.0}), std::invalid_argument);
  EXPECT_EQ(problem.simulations(), 0);
}

TEST(Drivers, CeresNeedsAPositiveReference) {
  DesignProblem problem(square(1.5, 1.0), "f", {}, {}, analytic(quadratic));
  DriverOptions o;
  o.algorithm = Algorithm::ceres;
  o.reference_objective = -2.0;
  EXPECT_THROW(run_driver(problem, o, problem.initial()), std::invalid_argument);
}

// Each coordinate of the first 2^m points has one point in each interval
// [j/2^m, (j+1)/2^m); the first two coordinates are a (0, m, 2)-net: every
// box [i/2^a, (i+1)/2^a) x [j/2^b, (j+1)/2^b) with a + b = m holds one point.
TEST(Sobol, NetPropertyOfTheFirstPowerOfTwoPoints) {
  constexpr int m = 7;
  constexpr std::size_t count = std::size_t{1} << m;
  const auto points = sobol_points(count, kSobolMaxDimension, 12345);
  for (std::size_t d = 0; d < kSobolMaxDimension; ++d) {
    std::vector<int> bins(count, 0);
    for (const auto& p : points) {
      ASSERT_GT(p[d], 0.0);
      ASSERT_LT(p[d], 1.0);
      ++bins[static_cast<std::size_t>(p[d] * count)];
    }
    EXPECT_EQ(*std::min_element(bins.begin(), bins.end()), 1) << "dimension " << d;
  }
  for (int a = 0; a <= m; ++a) {
    const int b = m - a;
    std::map<std::pair<int, int>, int> boxes;
    for (const auto& p : points) {
      ++boxes[{static_cast<int>(std::ldexp(p[0], a)), static_cast<int>(std::ldexp(p[1], b))}];
    }
    EXPECT_EQ(boxes.size(), count) << "a = " << a;
  }
}

// Point i XOR point 0 is the unshifted point i: V_1 = 1/2 in every dimension;
// point 2 is V_2 = m_2 / 4 = (1/4, 3/4, 3/4, 3/4, 1/4) for dimensions 1-5 (dimension 2:
// m_2 = 3 from its recurrence).
TEST(Sobol, DirectionNumbersOfTheFirstDimensions) {
  const auto points = sobol_points(4, 5, 99);
  const auto bits = [](double u) { return static_cast<std::uint32_t>(std::ldexp(u, 32)); };
  const double v2[] = {0.25, 0.75, 0.75, 0.75, 0.25};
  for (std::size_t d = 0; d < 5; ++d) {
    const std::uint32_t shift = bits(points[0][d]);
    EXPECT_EQ(std::ldexp(static_cast<double>(bits(points[1][d]) ^ shift), -32), 0.5) << d;
    EXPECT_EQ(std::ldexp(static_cast<double>(bits(points[2][d]) ^ shift), -32), v2[d]) << d;
  }
}

TEST(Sobol, DeterministicInTheSeed) {
  EXPECT_EQ(sobol_points(16, 3, 5), sobol_points(16, 3, 5));
  EXPECT_NE(sobol_points(16, 3, 5), sobol_points(16, 3, 6));
  EXPECT_THROW(sobol_points(4, kSobolMaxDimension + 1, 1), std::invalid_argument);
  EXPECT_THROW(sobol_points(4, 0, 1), std::invalid_argument);
}

TEST(LatinHypercube, OnePointPerStratumInEveryCoordinate) {
  constexpr std::size_t count = 37;
  const auto points = latin_hypercube_points(count, 30, 3);
  for (std::size_t d = 0; d < 30; ++d) {
    std::vector<int> bins(count, 0);
    for (const auto& p : points)
      ++bins[std::min(count - 1, static_cast<std::size_t>(p[d] * count))];
    EXPECT_EQ(*std::min_element(bins.begin(), bins.end()), 1) << d;
  }
  EXPECT_EQ(points, latin_hypercube_points(count, 30, 3));
  EXPECT_EQ(space_filling_points(count, 30, 3), points);
}

}  // namespace
}  // namespace pistonopt
