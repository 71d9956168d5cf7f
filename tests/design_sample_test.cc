// A sample through the design problem (optim/design_sample.h): the designs
// scaled to the bounds, the Ishigami function's Sobol indices recovered from a
// sample of its variables in their own ranges, failures kept and counted, the
// same outcome for 1 and 3 jobs, and a stop before the end giving no indices.
#include "optim/design_sample.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <numbers>

namespace pistonopt {
namespace {

constexpr double kPi = std::numbers::pi;

std::vector<DesignVariable> ishigami_variables() {
  return {{"x1", "-", -kPi, kPi, 0.0}, {"x2", "-", -kPi, kPi, 0.0}, {"x3", "-", -kPi, kPi, 0.0}};
}

EvaluatorResult ishigami(const std::vector<double>& x) {
  EvaluatorResult r;
  r.ok = true;
  r.status = DesignStatus::converged;
  r.figures["f"] = std::sin(x[0]) + 7.0 * std::sin(x[1]) * std::sin(x[1]) +
                   0.1 * std::pow(x[2], 4) * std::sin(x[0]);
  r.figures["x2_only"] = x[1];
  return r;
}

TEST(DesignSample, SaltelliSampleOfTheIshigamiFunctionGivesItsIndices) {
  DesignProblem problem(ishigami_variables(), "f", {}, {}, ishigami);
  SampleOptions options;
  options.method = SamplingMethod::saltelli;
  options.designs = 4096;
  options.jobs = 2;
  ASSERT_EQ(sample_size(options, 3), 4096 * 5);
  const SampleOutcome outcome = run_sample(problem, options, {"f", "x2_only"});
  ASSERT_EQ(outcome.designs.size(), 4096u * 5u);
  EXPECT_EQ(outcome.failed, 0);
  ASSERT_EQ(outcome.sensitivity.size(), 2u);
  const SobolIndices& s = outcome.sensitivity[0].sobol;
  const double first[3] = {0.3139, 0.4424, 0.0}, total[3] = {0.5576, 0.4424, 0.2437};
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(s.variables[i].first, first[i], 0.01) << i;
    EXPECT_NEAR(s.variables[i].total, total[i], 0.01) << i;
    EXPECT_LE(s.variables[i].first_low, first[i]) << i;
    EXPECT_GE(s.variables[i].first_high, first[i]) << i;
  }
  // A figure of x2 alone: S2 = ST2 = 1.
  EXPECT_NEAR(outcome.sensitivity[1].sobol.variables[1].first, 1.0, 0.01);
  EXPECT_NEAR(outcome.sensitivity[1].sobol.variables[0].total, 0.0, 1e-12);
}

TEST(DesignSample, DesignsLieInTheBoundsAndFailuresAreKept) {
  std::vector<DesignVariable> variables = {{"a", "mm", 2.0, 12.0, 7.0}, {"b", "mm", 1.0, 8.0, 3.0}};
  const auto fails_above_10 = [](const std::vector<double>& x) {
    EvaluatorResult r;
    if (x[0] > 10.0) {
      r.status = DesignStatus::numerical_failure;
      r.reason = "made to fail";
      return r;
    }
    r.ok = true;
    r.status = DesignStatus::converged;
    r.figures["f"] = x[0] + x[1];
    return r;
  };
  DesignProblem problem(variables, "f", {}, {}, fails_above_10);
  SampleOptions options;
  options.method = SamplingMethod::lhs;
  options.designs = 50;
  const SampleOutcome outcome = run_sample(problem, options, {"f"});
  int failed = 0;
  for (const Evaluation& e : outcome.designs) {
    EXPECT_GE(e.x[0], 2.0);
    EXPECT_LE(e.x[0], 12.0);
    EXPECT_GE(e.x[1], 1.0);
    EXPECT_LE(e.x[1], 8.0);
    if (e.x[0] > 10.0) {
      ++failed;
      EXPECT_FALSE(e.result.ok);
      EXPECT_EQ(e.result.reason, "made to fail");
    }
  }
  EXPECT_EQ(failed, 10);  // one design per stratum of 0.2 mm: 10 above 10 mm
  EXPECT_EQ(outcome.failed, failed);
  EXPECT_TRUE(outcome.sensitivity.empty()) << "lhs samples only";
}

TEST(DesignSample, TheOutcomeDoesNotDependOnTheJobs) {
  SampleOptions options;
  options.method = SamplingMethod::morris;
  options.designs = 20;
  std::vector<std::vector<double>> x[2];
  double mu_star[2] = {0, 0};
  for (int run = 0; run < 2; ++run) {
    DesignProblem problem(ishigami_variables(), "f", {}, {}, ishigami);
    options.jobs = run == 0 ? 1 : 3;
    const SampleOutcome outcome = run_sample(problem, options, {"f"});
    for (const auto& e : outcome.designs) x[run].push_back(e.x);
    mu_star[run] = outcome.sensitivity.at(0).morris.at(2).mu_star;
  }
  EXPECT_EQ(x[0], x[1]);
  EXPECT_EQ(mu_star[0], mu_star[1]);
}

TEST(DesignSample, AStoppedSampleHasNoIndices) {
  DesignProblem problem(ishigami_variables(), "f", {}, {}, ishigami);
  SampleOptions options;
  options.method = SamplingMethod::saltelli;
  options.designs = 64;
  std::atomic<int> polled{0};
  SampleHooks hooks;
  hooks.stop = [&polled] { return ++polled > 100; };
  const SampleOutcome outcome = run_sample(problem, options, {"f"}, hooks);
  EXPECT_TRUE(outcome.stopped);
  EXPECT_TRUE(outcome.sensitivity.empty());
  EXPECT_EQ(problem.evaluations().size(), 100u);
}

TEST(DesignSample, BadGridLevelsAreNamed) {
  SampleOptions options;
  options.method = SamplingMethod::grid;
  options.levels = {3, 4};
  EXPECT_EQ(sample_size(options, 2), 12);
  EXPECT_THROW((void)sample_size(options, 3), std::invalid_argument);
  options.levels = {5};
  EXPECT_EQ(sample_size(options, 3), 125);
}

}  // namespace
}  // namespace pistonopt
