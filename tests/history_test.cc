#include "app/history.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "app/optimise_config.h"

namespace pistonopt {
namespace {

namespace fs = std::filesystem;

class HistoryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("pistonopt_history_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }
  std::string text(const fs::path& path) const {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  fs::path dir_;
};

const std::vector<DesignVariable> kVariables = {
    {"groove.edge_from_skirt_mm", "mm", 2.0, 12.0, 7.04},
    {"groove.width_mm", "mm", 1.0, 8.0, 2.82},
};

std::vector<std::string> keys() { return {"groove.edge_from_skirt_mm", "groove.width_mm"}; }

// A converged design with awkward numbers, a failed one with a reason that needs
// quoting, and one that never produced figures.
std::vector<Evaluation> sample() {
  Evaluation ok;
  ok.index = 1;
  ok.x = {7.04, 0.1 + 0.2};  // 0.30000000000000004 must come back bitwise
  ok.result.ok = true;
  ok.result.status = DesignStatus::converged;
  ok.result.figures = {{"power_total_W", 2.6803799437255504},
                       {"min_film_um", 1.0 / 3.0},
                       {"wear_rate_m3_per_s", 1.6091164859056757e-25},
                       {"cycles", 5.0}};
  ok.objective = 2.6803799437255504;
  ok.feasible = true;
  ok.wall_time_s = 0.345;

  Evaluation failed;
  failed.index = 2;
  failed.x = {8.04, std::nextafter(2.82, 3.0)};
  failed.result.status = DesignStatus::not_converged;
  failed.result.reason = "cycle budget spent, residual \"3e-3\",\nafter 60 cycles";
  failed.result.figures = {{"power_total_W", 2.7}, {"min_film_um", -0.0}};
  failed.objective = std::numeric_limits<double>::infinity();
  failed.wall_time_s = 1.5;

  Evaluation invalid;
  invalid.index = 3;
  invalid.x = {12.0, 8.0};
  invalid.result.status = DesignStatus::invalid_design;
  invalid.result.reason = "--set groove.width_mm = 8: groove.width_mm = 8 puts the head-side edge";
  invalid.objective = std::numeric_limits<double>::infinity();
  return {ok, failed, invalid};
}

TEST_F(HistoryTest, RowsReadBackBitwise) {
  const fs::path path = dir_ / "history.csv";
  {
    HistoryWriter writer(path, history_layout(kVariables));
    for (const auto& e : sample()) writer.append(e);
  }
  const HistoryContents read = read_history(path, keys());
  EXPECT_TRUE(read.note.empty());
  EXPECT_EQ(read.valid_bytes, fs::file_size(path));
  const auto expected = sample();
  ASSERT_EQ(read.evaluations.size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) {
    const Evaluation& a = expected[k];
    const Evaluation& b = read.evaluations[k];
    EXPECT_EQ(b.index, a.index);
    EXPECT_EQ(b.x, a.x);  // exact
    EXPECT_EQ(b.result.ok, a.result.ok);
    EXPECT_EQ(b.feasible, a.feasible);
    EXPECT_EQ(b.result.status, a.result.status);
    EXPECT_EQ(b.result.figures, a.result.figures);  // exact; absent figures stay absent
    EXPECT_EQ(b.objective, a.objective);
    EXPECT_EQ(b.wall_time_s, a.wall_time_s);
  }
  EXPECT_TRUE(std::signbit(read.evaluations[1].result.figures.at("min_film_um")));
  // A reason stays on its row: the newline becomes a space, quotes and commas survive.
  EXPECT_EQ(read.evaluations[1].result.reason,
            "cycle budget spent, residual \"3e-3\", after 60 cycles");
  EXPECT_EQ(read.evaluations[2].result.reason, expected[2].result.reason);
}

TEST_F(HistoryTest, HeaderNamesEveryVariableAndEverySummaryFigure) {
  const HistoryLayout layout = history_layout(kVariables);
  const std::string header = layout.header();
  EXPECT_EQ(header.rfind("index,groove.edge_from_skirt_mm,groove.width_mm,", 0), 0u);
  for (const auto& figure : summary_figure_names()) {
    EXPECT_NE(header.find("," + figure + ","), std::string::npos) << figure;
  }
  for (const char* column : {"objective", "ok", "feasible", "status", "reason"}) {
    EXPECT_NE(header.find(std::string(",") + column + ","), std::string::npos) << column;
  }
  EXPECT_EQ(header.substr(header.size() - 19), ",evaluation_time_s\n");
}

TEST_F(HistoryTest, EachRowIsOnDiskAsSoonAsItIsAppended) {
  const fs::path path = dir_ / "history.csv";
  HistoryWriter writer(path, history_layout(kVariables));
  const auto rows = sample();
  writer.append(rows[0]);
  EXPECT_EQ(read_history(path, keys()).evaluations.size(), 1u);  // while the writer is open
  writer.append(rows[1]);
  EXPECT_EQ(read_history(path, keys()).evaluations.size(), 2u);
}

TEST_F(HistoryTest, ATruncatedLastLineIsIgnoredWithANote) {
  const fs::path path = dir_ / "history.csv";
  {
    HistoryWriter writer(path, history_layout(kVariables));
    for (const auto& e : sample()) writer.append(e);
  }
  const std::string full = text(path);
  const std::size_t last_row = full.rfind('\n', full.size() - 2) + 1;
  for (const std::size_t cut : {last_row + 1, last_row + 20, full.size() - 1}) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << full.substr(0, cut);
    const HistoryContents read = read_history(path, keys());
    EXPECT_EQ(read.evaluations.size(), 2u) << "cut at " << cut;
    EXPECT_NE(read.note.find("truncated"), std::string::npos);
    EXPECT_EQ(read.valid_bytes, last_row);
  }
  // Resuming: drop the partial row, append a complete one.
  fs::resize_file(path, last_row);
  {
    HistoryWriter writer(path, history_layout(kVariables), true);
    writer.append(sample()[2]);
  }
  EXPECT_EQ(text(path), full);
}

TEST_F(HistoryTest, OtherVariablesAreRefused) {
  const fs::path path = dir_ / "history.csv";
  {
    HistoryWriter writer(path, history_layout(kVariables));
    writer.append(sample()[0]);
  }
  try {
    (void)read_history(path, {"groove.edge_from_skirt_mm", "piston.wristpin_from_skirt_mm"});
    FAIL() << "expected HistoryError";
  } catch (const HistoryError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("[groove.edge_from_skirt_mm, groove.width_mm]"), std::string::npos) << what;
    EXPECT_NE(what.find("piston.wristpin_from_skirt_mm"), std::string::npos) << what;
  }
  EXPECT_THROW((void)read_history(path, {"groove.width_mm", "groove.edge_from_skirt_mm"}),
               HistoryError);  // the order matters too
  EXPECT_THROW((void)read_history(path, {"groove.edge_from_skirt_mm"}), HistoryError);
}

TEST_F(HistoryTest, MalformedFilesAreErrorsNamingTheLine) {
  const fs::path path = dir_ / "history.csv";
  const std::string header = history_layout(kVariables).header();
  const std::string row = history_layout(kVariables).row(sample()[0]);
  const auto expect_error = [&](const std::string& content, const std::string& fragment) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << content;
    try {
      (void)read_history(path, keys());
      ADD_FAILURE() << "no error for: " << content;
    } catch (const HistoryError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  expect_error("", "empty");
  expect_error("a,b,c\n", "not a pistonopt optimise history");
  expect_error(header + "1,2,3\n" + row, ":2: 3 fields");
  expect_error(header + row + "x" + row.substr(1), ":3: index");
  std::string bad_flag = row;
  bad_flag.replace(bad_flag.find(",true,"), 6, ",yes,");
  expect_error(header + bad_flag, "is not true or false");
  std::string bad_status = row;
  bad_status.replace(bad_status.find(",converged,"), 11, ",finished,");
  expect_error(header + row + bad_status,
               ":3: status = \"finished\" is not known; one of: not_run, converged,");
  EXPECT_THROW((void)read_history(dir_ / "missing.csv", keys()), HistoryError);
}

}  // namespace
}  // namespace pistonopt
