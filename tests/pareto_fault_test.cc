// Killed and interrupted runs of `pistonopt pareto`, the real executable as a child process
// (two jobs, so rows are appended from two threads): a run killed with SIGKILL
// at a random moment leaves a valid evaluations.csv whose every complete row is
// a design of the uninterrupted run with its figures bit for bit; --resume
// simulates none of them again and ends at the uninterrupted run's front; SIGINT
// stops cleanly with what was found, and a resume then completes the front.
//
// The problem is the coarse one of tests/pareto_run_test.cc (groove width and
// viscosity on rough surfaces, 9 x 5 nodes, 2 deg steps), with 3 levels.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "app/history.h"
#include "tests/child_process.h"
#include "tests/cli_fixture.h"
#include "tests/coarse_pareto.h"

namespace {

namespace fs = std::filesystem;

using pistonopt_test::ChildExit;
using pistonopt_test::ChildProcess;
using pistonopt_test::kSourceDir;
using pistonopt_test::read;

const std::vector<std::string> kKeys = {"groove.width_mm", "lubricant.viscosity_Pa_s"};

std::string pareto_text() {
  return pistonopt_test::coarse_pareto_problem() +
         "[driver]\nxtol_rel = 1e-3\nftol_rel = 1e-5\nmax_evaluations = 40\n"
         "[pareto]\nfigure = \"wear_rate_m3_per_s\"\npoints = 3\njobs = 2\n";
}

// Designs of a history with their objective, bit for bit.
std::map<std::vector<double>, double> designs(const fs::path& history) {
  std::map<std::vector<double>, double> out;
  for (const auto& e : pistonopt::read_history(history, kKeys).evaluations) {
    out[e.x] = e.objective;
  }
  return out;
}

// The front of a pareto.json: (power, wear) pairs.
std::vector<std::pair<double, double>> front_of(const std::string& json) {
  std::vector<std::pair<double, double>> out;
  const nlohmann::json doc = nlohmann::json::parse(json);  // outlives the loop
  for (const auto& point : doc.at("front")) {
    out.emplace_back(point.at("power_total_W").get<double>(),
                     point.at("wear_rate_m3_per_s").get<double>());
  }
  return out;
}

class ParetoFaultSlow : public pistonopt_test::CliFixture {
 protected:
  void SetUp() override {
    CliFixture::SetUp();
    std::ofstream(dir_ / "p.toml") << pareto_text();
  }

  std::vector<std::string> args(const std::string& out, bool resume) const {
    std::vector<std::string> a = {"pareto", (dir_ / "p.toml").string(), "--out",
                                  (dir_ / out).string(), "--json"};
    if (resume) a.push_back("--resume");
    return a;
  }

  ChildExit run_to_end(const std::string& out, bool resume) {
    ChildProcess child(args(out, resume), dir_ / (out + ".stdout"), dir_ / (out + ".stderr"));
    return child.wait(600);
  }

  // Starts a run, waits for `rows` rows of evaluations.csv and `delay_ms`
  // more, sends `sig`; returns how the run ended.
  ChildExit interrupt(const std::string& out, bool resume, int rows, int delay_ms, int sig) {
    return pistonopt_test::interrupt_after_rows(
        args(out, resume), dir_ / (out + ".stdout"), dir_ / (out + ".stderr"),
        dir_ / out / "evaluations.csv", rows, delay_ms, sig, 120);
  }
};

TEST_F(ParetoFaultSlow, KilledAndInterruptedRunsResumeToTheUninterruptedFront) {
  // The uninterrupted run.
  const ChildExit ref = run_to_end("ref", false);
  ASSERT_TRUE(ref.exited && ref.code == 0) << read(dir_ / "ref.stderr");
  const auto ref_designs = designs(dir_ / "ref/evaluations.csv");
  const auto ref_front = front_of(read(dir_ / "ref/pareto.json"));
  const int n = static_cast<int>(ref_designs.size());
  ASSERT_GE(n, 40);
  ASSERT_GE(ref_front.size(), 2u);

  const unsigned seed = std::random_device{}();
  SCOPED_TRACE("random seed " + std::to_string(seed));
  std::mt19937 random(seed);
  const auto delay_ms = [&random] { return std::uniform_int_distribution<int>(0, 25)(random); };

  // SIGKILL: every complete row is a design of the uninterrupted run, bit for bit.
  const int first = std::uniform_int_distribution<int>(2, n / 3)(random);
  ChildExit exit = interrupt("run", false, first, delay_ms(), SIGKILL);
  ASSERT_FALSE(exit.exited) << "the run ended before it was killed";
  EXPECT_EQ(exit.signal, SIGKILL);
  std::map<std::vector<double>, double> recorded;
  ASSERT_NO_THROW(recorded = designs(dir_ / "run/evaluations.csv"));
  EXPECT_GE(static_cast<int>(recorded.size()), first);
  for (const auto& [x, objective] : recorded) {
    ASSERT_EQ(ref_designs.count(x), 1u) << "a design the uninterrupted run does not have";
    EXPECT_EQ(ref_designs.at(x), objective);
  }
  EXPECT_FALSE(fs::exists(dir_ / "run/pareto.json"));  // nothing but the history yet

  // SIGINT during the resumed run: a clean stop with what was found.
  const int second =
      std::uniform_int_distribution<int>(static_cast<int>(recorded.size()) + 1, 2 * n / 3)(random);
  exit = interrupt("run", true, second, delay_ms(), SIGINT);
  ASSERT_TRUE(exit.exited) << "SIGINT did not stop the run cleanly (signal " << exit.signal
                           << ", timed out " << exit.timed_out << ")";
  EXPECT_TRUE(exit.code == 0 || exit.code == 3) << read(dir_ / "run.stderr");
  const nlohmann::json stopped = nlohmann::json::parse(read(dir_ / "run/pareto.json"));
  EXPECT_TRUE(stopped.at("stopped").get<bool>());
  const int after_stop = static_cast<int>(designs(dir_ / "run/evaluations.csv").size());
  EXPECT_EQ(stopped.at("evaluations").get<int>(), after_stop);

  // Resumed to the end: the uninterrupted front, bitwise, without simulating a
  // recorded design again.
  exit = run_to_end("run", true);
  ASSERT_TRUE(exit.exited && exit.code == 0) << read(dir_ / "run.stderr");
  const nlohmann::json done = nlohmann::json::parse(read(dir_ / "run/pareto.json"));
  EXPECT_EQ(front_of(read(dir_ / "run/pareto.json")), ref_front);
  EXPECT_EQ(done.at("preloaded").get<int>(), after_stop);
  EXPECT_EQ(done.at("evaluations").get<int>(), n);
  EXPECT_EQ(done.at("simulations").get<int>(), n - after_stop)
      << "recorded designs were simulated again";
  EXPECT_FALSE(done.at("stopped").get<bool>());
  for (const auto& entry : fs::directory_iterator(dir_ / "run")) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos) << entry.path();
  }
}

}  // namespace
