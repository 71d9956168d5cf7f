// Faults during a run, with the real executable as a child
// process. An optimisation killed with SIGKILL at random moments leaves a valid
// history (every complete row parses and is the row an uninterrupted run
// writes); --resume continues without simulating the recorded designs again and
// ends with the uninterrupted run's optimum and history. SIGTERM stops cleanly
// after writing what is done. A simulation that does not converge is a status
// with its reason, never a NaN in an output file.
//
// The problem is configs/optimise.toml's on a coarse grid (9 x 5 nodes, 2 deg
// steps: ~3 ms per design, 30 designs), so each run takes under a second
// (10-20 s under the sanitizers).
#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "app/history.h"
#include "tests/child_process.h"
#include "tests/cli_fixture.h"
#include "tests/csv_rows.h"

namespace {

namespace fs = std::filesystem;

using pistonopt_test::ChildExit;
using pistonopt_test::ChildProcess;
using pistonopt_test::kSourceDir;
using pistonopt_test::read;

const std::vector<std::string> kKeys = {"groove.edge_from_skirt_mm", "groove.width_mm",
                                        "piston.wristpin_from_skirt_mm"};

std::string optimise_text() {
  return "base = \"" + (kSourceDir / "configs/base.toml").string() +
         "\"\n"
         "set = [\"numerics.axial_nodes = 9\", \"numerics.circumferential_nodes = 5\", "
         "\"numerics.step_deg = 2\"]\n"
         "[[variable]]\nkey = \"groove.edge_from_skirt_mm\"\nlower = 2.0\nupper = 12.0\n"
         "[[variable]]\nkey = \"groove.width_mm\"\nlower = 1.0\nupper = 8.0\n"
         "[[variable]]\nkey = \"piston.wristpin_from_skirt_mm\"\nlower = 3.0\nupper = 13.0\n"
         "[objective]\nfigure = \"power_total_W\"\n"
         "[[constraint]]\nfigure = \"min_film_um\"\nmin = 1.5\nreason = \"film\"\n"
         "[lands]\nskirt_min_mm = 2.0\nhead_min_mm = 2.0\nreason = \"lands\"\n"
         "[driver]\nmax_evaluations = 30\n";
}

std::vector<std::string> complete_rows(const fs::path& path) {
  return pistonopt_test::csv_rows(path);
}

class CliFault : public pistonopt_test::CliFixture {
 protected:
  // The uninterrupted run, once per test process, for the tests that need it
  // (ctest runs each test in a process of its own).
  static void TearDownTestSuite() {
    if (ref_dir_ == nullptr) return;
    std::error_code ignored;
    fs::remove_all(*ref_dir_, ignored);
    delete ref_dir_;
    ref_dir_ = nullptr;
  }

  void SetUp() override {
    CliFixture::SetUp();
    std::ofstream(dir_ / "o.toml") << optimise_text();
  }

  // Runs the reference (uninterrupted) optimisation if not done yet.
  void reference() {
    if (ref_dir_ == nullptr) {
      ref_dir_ = new fs::path(fs::temp_directory_path() /
                              ("pistonopt_CliFault_ref_" + std::to_string(::getpid())));
      fs::create_directories(*ref_dir_);
      std::ofstream(*ref_dir_ / "o.toml") << optimise_text();
      ChildProcess child({"optimise", (*ref_dir_ / "o.toml").string(), "--out",
                          (*ref_dir_ / "out").string(), "--json"},
                         *ref_dir_ / "stdout", *ref_dir_ / "stderr");
      ref_exit_ = child.wait(300);
    }
    ASSERT_TRUE(ref_exit_.exited) << read(*ref_dir_ / "stderr");
    ASSERT_EQ(ref_exit_.code, 0) << read(*ref_dir_ / "stderr");
    ref_rows_ = complete_rows(*ref_dir_ / "out/history.csv");
    ASSERT_GE(ref_rows_.size(), 20u) << "too few evaluations for the kill test";
  }

  std::vector<std::string> args(bool resume, bool json = false) const {
    std::vector<std::string> a = {"optimise", (dir_ / "o.toml").string(), "--out",
                                  (dir_ / "out").string()};
    if (resume) a.push_back("--resume");
    if (json) a.push_back("--json");
    return a;
  }

  // Starts a run, waits until its history has at least `rows` rows, waits
  // `delay_ms` more and sends `sig`; returns how the run ended.
  ChildExit interrupt(bool resume, int rows, int delay_ms, int sig) {
    return pistonopt_test::interrupt_after_rows(args(resume), dir_ / "stdout", dir_ / "stderr",
                                                dir_ / "out/history.csv", rows, delay_ms, sig, 60);
  }

  // The history on disk is valid and its complete rows are those of the
  // uninterrupted run; returns how many rows it has.
  int check_history_prefix() {
    const fs::path history = dir_ / "out/history.csv";
    pistonopt::HistoryContents contents;
    EXPECT_NO_THROW(contents = pistonopt::read_history(history, kKeys)) << read(history);
    const std::vector<std::string> rows = complete_rows(history);
    EXPECT_LE(rows.size(), ref_rows_.size());
    EXPECT_EQ(contents.evaluations.size() + 1, rows.size());
    for (std::size_t i = 0; i < rows.size() && i < ref_rows_.size(); ++i) {
      EXPECT_EQ(rows[i], ref_rows_[i]) << "history line " << i + 1;
    }
    return static_cast<int>(contents.evaluations.size());
  }

  // No temporary file (".NAME.tmp-PID") left in the output directory.
  void check_no_temporaries() {
    for (const auto& entry : fs::directory_iterator(dir_ / "out")) {
      EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos) << entry.path();
    }
  }

  // Resumes to the end: the uninterrupted run's optimum and history, and only
  // the designs not yet recorded are simulated.
  void check_resume_completes(int recorded) {
    ChildProcess child(args(true, true), dir_ / "stdout", dir_ / "stderr");
    const ChildExit exit = child.wait(300);
    ASSERT_TRUE(exit.exited) << read(dir_ / "stderr");
    EXPECT_EQ(exit.code, ref_exit_.code) << read(dir_ / "stderr");
    // best.toml bitwise, but for its first line (the path of the optimisation file).
    const auto body = [](const std::string& text) { return text.substr(text.find('\n')); };
    EXPECT_EQ(body(read(dir_ / "out/best.toml")), body(read(*ref_dir_ / "out/best.toml")));
    EXPECT_EQ(complete_rows(dir_ / "out/history.csv"), ref_rows_);
    const nlohmann::json json = nlohmann::json::parse(read(dir_ / "stdout"));
    const nlohmann::json ref = nlohmann::json::parse(read(*ref_dir_ / "stdout"));
    EXPECT_EQ(json.at("preloaded").get<int>(), recorded);
    EXPECT_EQ(json.at("designs").get<int>(), ref.at("designs").get<int>());
    EXPECT_EQ(json.at("evaluations").get<int>(), ref.at("designs").get<int>() - recorded)
        << "recorded designs were simulated again";
    EXPECT_EQ(json.at("status").get<std::string>(), ref.at("status").get<std::string>());
    EXPECT_EQ(json.at("best").at("objective").get<double>(),
              ref.at("best").at("objective").get<double>());
    check_no_temporaries();
  }

  static fs::path* ref_dir_;
  static ChildExit ref_exit_;
  std::vector<std::string> ref_rows_;  // with the header, without evaluation_time_s
};

fs::path* CliFault::ref_dir_ = nullptr;
ChildExit CliFault::ref_exit_;

// One run, stopped three times: killed (SIGKILL) after a random number of rows
// and a random delay (often in the middle of a row), resumed and killed again,
// resumed and stopped by SIGTERM (handled as Ctrl-C; pareto_fault_test sends
// SIGINT), and resumed to the end. One test, so that
// the reference run is made once (ctest runs each test in its own process).
// Label slow: four runs of an optimisation, ~20 s under the sanitizers.
class CliFaultSlow : public CliFault {};

TEST_F(CliFaultSlow, KilledTwiceAndInterruptedThenResumedGivesTheUninterruptedResult) {
  ASSERT_NO_FATAL_FAILURE(reference());
  const unsigned seed = std::random_device{}();
  SCOPED_TRACE("random seed " + std::to_string(seed));
  std::mt19937 random(seed);
  const int n = static_cast<int>(ref_rows_.size()) - 1;
  // A design takes ~3 ms here: delays of up to 8 ms still stop a run in the
  // middle of a row now and then, and the stops fall in the first half of the
  // run (each at least the row after the last one recorded), so that the
  // SIGINT run always has a dozen designs left when the signal comes.
  const auto delay_ms = [&random] { return std::uniform_int_distribution<int>(0, 8)(random); };
  const auto pick = [&random](int lo, int hi) {
    return std::uniform_int_distribution<int>(lo, std::max(lo, hi))(random);
  };

  // SIGKILL during the first run: the history is valid and a prefix of the
  // uninterrupted one.
  const int first = pick(1, n / 6);
  ChildExit exit = interrupt(false, first, delay_ms(), SIGKILL);
  ASSERT_FALSE(exit.exited) << "the run ended before it was killed";
  EXPECT_EQ(exit.signal, SIGKILL);
  const int recorded_first = check_history_prefix();
  EXPECT_GE(recorded_first, first);

  // SIGKILL during the resumed run.
  const int second = pick(recorded_first + 1, n / 3);
  exit = interrupt(true, second, delay_ms(), SIGKILL);
  ASSERT_FALSE(exit.exited) << "the resumed run ended before it was killed";
  const int recorded_second = check_history_prefix();
  EXPECT_GE(recorded_second, second);

  // SIGTERM during the next resumed run: a clean stop (exit code 0, or 3
  // without a feasible design) with the report of what was done, consistent
  // with the history, and no temporary file left.
  const int third = pick(recorded_second + 1, n / 2);
  exit = interrupt(true, third, delay_ms(), SIGTERM);
  ASSERT_TRUE(exit.exited) << "SIGTERM did not stop the run cleanly (signal " << exit.signal
                           << ", timed out " << exit.timed_out << ")";
  EXPECT_TRUE(exit.code == 0 || exit.code == 3) << read(dir_ / "stderr");
  const int recorded_third = check_history_prefix();
  EXPECT_GE(recorded_third, third);
  EXPECT_LT(recorded_third, n);
  const nlohmann::json json = nlohmann::json::parse(read(dir_ / "out/optimise.json"));
  EXPECT_EQ(json.at("status").get<std::string>(), "forced_stop");
  EXPECT_EQ(json.at("designs").get<int>(), recorded_third);
  EXPECT_NE(read(dir_ / "out/report.md").find("forced_stop"), std::string::npos);
  EXPECT_EQ(fs::exists(dir_ / "out/best.toml"), exit.code == 0);
  check_no_temporaries();

  // To the end: the uninterrupted run's history and optimum, bitwise.
  check_resume_completes(recorded_third);
}

// A run whose cycle does not become periodic within its budget: exit code 3, the
// status and the reason (the residual, the tolerance and the cycle count) in
// the summary, finite numbers or null in every output file, no "nan" or "inf".
TEST_F(CliFault, NonConvergedSimulationIsAStatusWithAReason) {
  const std::vector<std::string> a = {"simulate",
                                      (kSourceDir / "configs/base.toml").string(),
                                      "--set",
                                      "numerics.axial_nodes=9",
                                      "--set",
                                      "numerics.circumferential_nodes=5",
                                      "--set",
                                      "numerics.max_cycles=2",
                                      "--json",
                                      "--out",
                                      (dir_ / "out").string()};
  ChildProcess child(a, dir_ / "stdout", dir_ / "stderr");
  const ChildExit exit = child.wait(60);
  ASSERT_TRUE(exit.exited) << "signal " << exit.signal;
  EXPECT_EQ(exit.code, 3) << read(dir_ / "stderr");
  const nlohmann::json json = nlohmann::json::parse(read(dir_ / "stdout"));
  EXPECT_EQ(json.at("status").get<std::string>(), "not_converged");
  EXPECT_FALSE(json.at("converged").get<bool>());
  const std::string message = json.at("message").get<std::string>();
  EXPECT_NE(message.find("residual"), std::string::npos) << message;
  EXPECT_NE(message.find("tolerance 1e-05"), std::string::npos) << message;
  EXPECT_NE(message.find(" cycles"), std::string::npos) << message;
  EXPECT_EQ(read(dir_ / "out/summary.json"), read(dir_ / "stdout"));
  for (const char* file : {"summary.json", "cycle.csv"}) {
    const std::string text = read(dir_ / "out" / file);
    EXPECT_FALSE(text.empty()) << file;
    EXPECT_EQ(text.find("nan"), std::string::npos) << file;
    EXPECT_EQ(text.find("inf"), std::string::npos) << file;
  }
  EXPECT_NE(read(dir_ / "stderr").find("not_converged"), std::string::npos);
}

// A crank step whose Newton iteration fails, even in substeps (an absurdly
// thin oil, 10^-8 Pa s, on 10 degree steps and without the piston's inertia:
// the piston is thrown into contact at once): exit code 3,
// status numerical_failure with the crank angle and the residual, and no figure
// at all — null in JSON, empty in the history — since no cycle was completed.
const std::vector<std::string> kFailing = {
    "--set", "numerics.axial_nodes=9",       "--set", "numerics.circumferential_nodes=5",
    "--set", "numerics.step_deg=10",         "--set", "model.inertia=false",
    "--set", "lubricant.viscosity_Pa_s=1e-8"};

TEST_F(CliFault, NumericalFailureIsAStatusWithTheCrankAngleAndNoFigures) {
  std::vector<std::string> a = {"simulate", (kSourceDir / "configs/base.toml").string(), "--json",
                                "--out", (dir_ / "out").string()};
  a.insert(a.end(), kFailing.begin(), kFailing.end());
  ChildProcess child(a, dir_ / "stdout", dir_ / "stderr");
  const ChildExit exit = child.wait(60);
  ASSERT_TRUE(exit.exited) << "signal " << exit.signal;
  EXPECT_EQ(exit.code, 3) << read(dir_ / "stderr");
  const nlohmann::json json = nlohmann::json::parse(read(dir_ / "stdout"));
  EXPECT_EQ(json.at("status").get<std::string>(), "numerical_failure");
  const std::string message = json.at("message").get<std::string>();
  EXPECT_NE(message.find("at crank angle "), std::string::npos) << message;
  EXPECT_NE(message.find("residual"), std::string::npos) << message;
  for (const char* figure : {"power_total_W", "min_film_um", "min_film_crank_deg",
                             "wear_rate_m3_per_s", "contact_fraction", "periodic_residual"}) {
    EXPECT_TRUE(json.at(figure).is_null()) << figure;
  }
  EXPECT_GE(json.at("cycles").get<int>(), 1);
  for (const char* file : {"summary.json", "cycle.csv"}) {
    const std::string text = read(dir_ / "out" / file);
    EXPECT_FALSE(text.empty()) << file;
    EXPECT_EQ(text.find("nan"), std::string::npos) << file;
  }

  // The text summary prints no figure either.
  a.erase(a.begin() + 2, a.begin() + 5);  // --json --out DIR
  ChildProcess text_run(a, dir_ / "stdout", dir_ / "stderr");
  EXPECT_EQ(text_run.wait(60).code, 3);
  const std::string text = read(dir_ / "stdout");
  EXPECT_NE(text.find("no cycle was completed"), std::string::npos) << text;
  EXPECT_EQ(text.find("total power"), std::string::npos) << text;

  // As the baseline of an optimisation: a history row with its status and
  // reason, its figures empty, no NaN.
  std::ofstream(dir_ / "v.toml")
      << "base = \"" << (kSourceDir / "configs/base.toml").string() << "\"\n"
      << "[[variable]]\nkey = \"lubricant.viscosity_Pa_s\"\nlower = 1e-8\nupper = 0.004\n"
      << "initial = 1e-8\n[objective]\nfigure = \"power_total_W\"\n"
      << "[driver]\nmax_evaluations = 3\n";
  std::vector<std::string> o = {"optimise", (dir_ / "v.toml").string(), "--out",
                                (dir_ / "opt").string()};
  o.insert(o.end(), kFailing.begin(), kFailing.end() - 2);
  ChildProcess optimise(o, dir_ / "stdout", dir_ / "stderr");
  const ChildExit optimised = optimise.wait(60);
  ASSERT_TRUE(optimised.exited);
  EXPECT_TRUE(optimised.code == 0 || optimised.code == 3) << read(dir_ / "stderr");
  const std::vector<std::string> rows = complete_rows(dir_ / "opt/history.csv");
  ASSERT_GE(rows.size(), 2u);
  EXPECT_NE(rows[1].find(",false,false,numerical_failure,\"Newton did not converge at crank angle"),
            std::string::npos)
      << rows[1];
  EXPECT_NE(rows[1].find("1e-08,,,,"), std::string::npos) << rows[1];
  EXPECT_EQ(read(dir_ / "opt/history.csv").find("nan"), std::string::npos);
}

}  // namespace
