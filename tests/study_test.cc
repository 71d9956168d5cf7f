#include "app/study.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/config.h"
#include "app/output.h"
#include "model/piston_simulation.h"

namespace pistonopt {
namespace {

namespace fs = std::filesystem;

const fs::path kConfigDir = fs::path(PISTONOPT_SOURCE_DIR) / "configs";

// A coarse grid and a 2 degree step: each case takes a few hundredths of a second.
const std::string kHeader = R"(base = "base.toml"
set = ["numerics.axial_nodes = 9", "numerics.circumferential_nodes = 5", "numerics.step_deg = 2"]
)";

// Three cases that converge and two that fail in different ways.
const std::string kSmallStudy = kHeader + R"(
[[group]]
name = "base"
[[group.case]]
name = "base"
description = "base case"

[[group]]
name = "design"
[[group.case]]
name = "groove_2mm_skirt"
description = "groove moved 2 mm to the skirt"
set = ["groove.edge_from_skirt_mm = 5.04"]
[[group.case]]
name = "viscosity_4mPas"
set = ["lubricant.viscosity_Pa_s = 0.004"]

[[group]]
name = "failures"
[[group.case]]
name = "one_cycle"
description = "cycle budget too small for the periodic state"
set = ["numerics.max_cycles = 1"]
[[group.case]]
name = "negative_clearance"
set = ["piston.clearance_um = -1"]
)";

Study small_study() {
  return load_study_string(kSmallStudy, kConfigDir.string(), {}, "small.toml");
}

std::size_t index_of(const Study& study, const std::string& name) {
  for (std::size_t i = 0; i < study.cases.size(); ++i) {
    if (study.cases[i].name == name) return i;
  }
  throw std::logic_error("no case " + name);
}

// The summary as fields, without the wall time (the only number that may differ
// between two runs of the same config).
std::vector<SummaryField> deterministic_fields(const SimulationSummary& summary) {
  std::vector<SummaryField> fields = summary_fields(summary);
  std::erase_if(fields, [](const SummaryField& f) { return f.key == "wall_time_s"; });
  return fields;
}

// Bitwise equality of every summary number (and of the strings, integers, flags).
void expect_bitwise_equal(const SimulationSummary& a, const SimulationSummary& b,
                          const std::string& what) {
  const auto fa = deterministic_fields(a);
  const auto fb = deterministic_fields(b);
  ASSERT_EQ(fa.size(), fb.size());
  for (std::size_t k = 0; k < fa.size(); ++k) {
    ASSERT_EQ(fa[k].key, fb[k].key);
    if (const double* x = std::get_if<double>(&fa[k].value)) {
      const double y = std::get<double>(fb[k].value);
      EXPECT_EQ(std::memcmp(x, &y, sizeof y), 0)
          << what << ": " << fa[k].key << " " << *x << " != " << y;
    } else {
      EXPECT_TRUE(fa[k].value == fb[k].value) << what << ": " << fa[k].key;
    }
  }
}

TEST(StudyTest, LoadsGroupsCasesAndOverrides) {
  const Study study = small_study();
  ASSERT_EQ(study.groups.size(), 3u);
  EXPECT_EQ(study.groups[1].name, "design");
  ASSERT_EQ(study.cases.size(), 5u);
  EXPECT_EQ(study.cases[0].name, "base");
  EXPECT_TRUE(study.cases[0].overrides.empty());
  EXPECT_EQ(study.cases[1].group, 1u);
  EXPECT_EQ(study.cases[1].description, "groove moved 2 mm to the skirt");
  EXPECT_EQ(study.cases[2].description, "");
  EXPECT_EQ(study.cases[4].group, 2u);
  EXPECT_EQ(study.base_config, (kConfigDir / "base.toml").lexically_normal().string());
  EXPECT_EQ(study.overrides.size(), 3u);
  const auto all = study.case_overrides(1);
  ASSERT_EQ(all.size(), 4u);
  EXPECT_EQ(all.back(), "groove.edge_from_skirt_mm = 5.04");
}

// The study's set, then the caller's (command line), then the case's own: a later
// value of a key replaces an earlier one.
TEST(StudyTest, OverridesApplyInOrderStudyThenCallerThenCase) {
  const std::string text = R"(base = "base.toml"
set = ["lubricant.viscosity_Pa_s = 0.003", "numerics.step_deg = 2"]
[[group]]
name = "g"
[[group.case]]
name = "plain"
[[group.case]]
name = "own"
set = ["lubricant.viscosity_Pa_s = 0.005"]
)";
  const Study study =
      load_study_string(text, kConfigDir.string(), {"lubricant.viscosity_Pa_s=0.004"}, "s.toml");
  const PistonModelOptions plain = load_config(study.base_config, study.case_overrides(0));
  const PistonModelOptions own = load_config(study.base_config, study.case_overrides(1));
  EXPECT_DOUBLE_EQ(plain.lubricant.viscosity_Pa_s, 0.004);
  EXPECT_DOUBLE_EQ(own.lubricant.viscosity_Pa_s, 0.005);
  EXPECT_DOUBLE_EQ(own.numerics.step_rad, 2.0 * 3.14159265358979323846 / 180.0);
}

TEST(StudyTest, ResultsEqualSeparateSimulateRuns) {
  const Study study = small_study();
  const StudyResult result = run_study(study, 2);
  ASSERT_EQ(result.cases.size(), study.cases.size());
  for (const char* name : {"base", "groove_2mm_skirt", "viscosity_4mPas", "one_cycle"}) {
    const std::size_t i = index_of(study, name);
    const StudyCaseResult& r = result.cases[i];
    ASSERT_TRUE(r.simulated()) << name << ": " << to_string(r.status) << " " << r.message;
    const SimulationResult alone =
        simulate(load_config(study.base_config, study.case_overrides(i)));
    expect_bitwise_equal(r.simulation.summary, alone.summary, name);
    EXPECT_EQ(cycle_csv(r.simulation.steps), cycle_csv(alone.steps)) << name;
    EXPECT_FALSE(r.simulation.steps.empty()) << name;
  }
  // The cases really differ (the overrides reached the model).
  const auto& base = result.cases[index_of(study, "base")].simulation.summary;
  const auto& viscous = result.cases[index_of(study, "viscosity_4mPas")].simulation.summary;
  EXPECT_GT(viscous.power_hydrodynamic_W, 1.5 * base.power_hydrodynamic_W);
}

TEST(StudyTest, FailingCasesAreRowsWithStatusAndReasonAndTheOthersFinish) {
  const Study study = small_study();
  const StudyResult result = run_study(study, 2);
  EXPECT_FALSE(result.all_converged());

  const StudyCaseResult& short_run = result.cases[index_of(study, "one_cycle")];
  EXPECT_EQ(short_run.status, CaseStatus::not_converged);
  EXPECT_EQ(short_run.simulation.summary.status, SimulationStatus::not_converged);
  EXPECT_FALSE(short_run.message.empty());
  EXPECT_EQ(short_run.message, short_run.simulation.summary.message);

  const StudyCaseResult& invalid = result.cases[index_of(study, "negative_clearance")];
  EXPECT_EQ(invalid.status, CaseStatus::invalid_config);
  EXPECT_FALSE(invalid.simulated());
  EXPECT_NE(invalid.message.find("piston.clearance_um = -1"), std::string::npos) << invalid.message;
  EXPECT_TRUE(invalid.simulation.steps.empty());

  for (const char* name : {"base", "groove_2mm_skirt", "viscosity_4mPas"}) {
    const StudyCaseResult& r = result.cases[index_of(study, name)];
    EXPECT_EQ(r.status, CaseStatus::converged) << name << ": " << r.message;
    EXPECT_TRUE(r.message.empty()) << name;
  }
}

TEST(StudyTest, ResultsAreIdenticalForOneAndSeveralJobs) {
  const Study study = small_study();
  const StudyResult serial = run_study(study, 1);
  const StudyResult parallel = run_study(study, 2);
  const StudyResult oversubscribed = run_study(study, 7);
  EXPECT_EQ(serial.jobs, 1);
  EXPECT_EQ(parallel.jobs, 2);
  EXPECT_EQ(oversubscribed.jobs, 4) << "no more threads than cases to simulate";
  for (const StudyResult* other : {&parallel, &oversubscribed}) {
    ASSERT_EQ(other->cases.size(), serial.cases.size());
    for (std::size_t i = 0; i < serial.cases.size(); ++i) {
      const std::string& name = study.cases[i].name;
      EXPECT_EQ(other->cases[i].status, serial.cases[i].status) << name;
      EXPECT_EQ(other->cases[i].message, serial.cases[i].message) << name;
      expect_bitwise_equal(other->cases[i].simulation.summary, serial.cases[i].simulation.summary,
                           name);
      EXPECT_EQ(cycle_csv(other->cases[i].simulation.steps),
                cycle_csv(serial.cases[i].simulation.steps))
          << name;
    }
  }
}

TEST(StudyTest, ProgressIsReportedOncePerCase) {
  const Study study = small_study();
  std::vector<std::size_t> finished;
  std::set<std::size_t> indices;
  const StudyResult result = run_study(study, 2, [&](const StudyProgress& p) {
    EXPECT_EQ(p.total, study.cases.size());
    EXPECT_EQ(p.study_case, &study.cases[p.index]);
    EXPECT_NE(p.result->status, CaseStatus::not_run);
    finished.push_back(p.finished);
    indices.insert(p.index);
  });
  ASSERT_EQ(finished.size(), study.cases.size());
  for (std::size_t k = 0; k < finished.size(); ++k) EXPECT_EQ(finished[k], k + 1);
  EXPECT_EQ(indices.size(), study.cases.size());
  // The invalid config is known before anything runs, so it is reported first.
  EXPECT_EQ(result.cases[index_of(study, "negative_clearance")].status, CaseStatus::invalid_config);
}

TEST(StudyTest, AnExceptionInTheProgressCallbackIsRethrown) {
  const Study study = small_study();
  EXPECT_THROW(run_study(study, 2, [](const StudyProgress&) { throw std::runtime_error("stop"); }),
               std::runtime_error);
}

// A relative pressure.table in the study file is relative to the study file,
// whatever the current directory.
TEST(StudyTest, RelativePressureTableIsResolvedAgainstTheStudyFile) {
  const std::string text = R"(base = "base.toml"
[[group]]
name = "g"
[[group.case]]
name = "table"
set = ["pressure.source = table", "pressure.table = pressure_r600a_lbp.csv"]
[[group.case]]
name = "quoted"
set = ["pressure.source = table", 'pressure.table = "pressure_r600a_lbp.csv"']
)";
  const Study study = load_study_string(text, kConfigDir.string(), {}, "s.toml");
  for (std::size_t i = 0; i < study.cases.size(); ++i) {
    const PistonModelOptions options = load_config(study.base_config, study.case_overrides(i));
    EXPECT_TRUE(fs::path(options.pressure.table_path).is_absolute()) << i;
    EXPECT_TRUE(fs::equivalent(options.pressure.table_path, kConfigDir / "pressure_r600a_lbp.csv"))
        << options.pressure.table_path;
  }
}

TEST(StudyTest, ReadsTheShippedStudyOfModelSection7) {
  const Study study = load_study((kConfigDir / "study.toml").string());
  EXPECT_EQ(study.cases.size(), 21u);
  EXPECT_EQ(study.groups.size(), 7u);
  EXPECT_EQ(study.cases.front().name, "base");
  EXPECT_TRUE(study.cases.front().overrides.empty());
  EXPECT_EQ(study.reference, "base");
  for (std::size_t i = 0; i < study.cases.size(); ++i) {
    EXPECT_FALSE(study.cases[i].description.empty()) << study.cases[i].name;
    // Every case loads.
    EXPECT_NO_THROW((void)load_config(study.base_config, study.case_overrides(i)))
        << study.cases[i].name;
  }
}

// Each bad study file throws StudyError, with a message naming the problem.
TEST(StudyTest, MalformedStudyFilesThrow) {
  const std::string group = "[[group]]\nname = \"g\"\n";
  const struct {
    std::string text;
    std::string message;
  } cases[] = {
      {kHeader + group + "[[group.case]]\nname = \"a\"\n[[group.case]]\nname = \"a\"\n",
       "duplicate case name \"a\""},
      {kHeader + group +
           "[[group.case]]\nname = \"a\"\n[[group]]\nname = \"h\"\n"
           "[[group.case]]\nname = \"a\"\n",
       "duplicate case name \"a\""},
      {kHeader + "bases = 1\n" + group + "[[group.case]]\nname = \"a\"\n", "unknown key bases"},
      {kHeader + group + "[[group.case]]\nname = \"a\"\ndescripton = \"x\"\n",
       "unknown key descripton"},
      {kHeader + "[[group]]\nname = \"g\"\ntitle = \"x\"\n[[group.case]]\nname = \"a\"\n",
       "unknown key title"},
      {kHeader + group + "[[group.case]]\nname = \"\"\n", "case name \"\""},
      {kHeader + group + "[[group.case]]\ndescription = \"x\"\n", "has no name"},
      {kHeader + group + "[[group.case]]\nname = \"a/b\"\n", "case name \"a/b\""},
      {kHeader + group + "[[group.case]]\nname = \"a\"\nset = [\"numerics.max_cycles\"]\n",
       "KEY=VALUE"},
      {kHeader + group + "[[group.case]]\nname = \"a\"\nset = \"numerics.max_cycles=1\"\n",
       "set must be an array"},
      {kHeader + group + "[[group.case]]\nname = \"a\"\nset = [\n", "TOML syntax error"},
      {kHeader, "no [[group]]"},
      {kHeader + group, "has no [[group.case]]"},
      {kHeader + group +
           "[[group.case]]\nname = \"a\"\n[[group]]\nname = \"G\"\n"
           "[[group.case]]\nname = \"b\"\n",
       "duplicate group name"},
      {"[[group]]\nname = \"g\"\n[[group.case]]\nname = \"a\"\n", "has no base"},
      {"base = \"missing.toml\"\n" + group + "[[group.case]]\nname = \"a\"\n", "not found"},
      {"base = \"base.toml\"\nreference = \"b\"\n" + group + "[[group.case]]\nname = \"a\"\n",
       "reference \"b\" names no case"},
      {"base = \"base.toml\"\nset = [\"piston.clearence_um = 3\"]\n" + group +
           "[[group.case]]\nname = \"a\"\n",
       "unknown key piston.clearence_um"},
  };
  for (const auto& c : cases) {
    try {
      (void)load_study_string(c.text, kConfigDir.string(), {}, "bad.toml");
      ADD_FAILURE() << "no error for:\n" << c.text;
    } catch (const StudyError& e) {
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos)
          << e.what() << "\nexpected: " << c.message;
      EXPECT_EQ(std::string(e.what()).rfind("bad.toml", 0), 0u) << e.what();
    }
  }
  // A bad --set shared by every case is an error of the study, not 1 row per case.
  const std::string good = kHeader + group + "[[group.case]]\nname = \"a\"\n";
  EXPECT_THROW(load_study_string(good, kConfigDir.string(), {"numerics.step_deg=0.7"}, "s.toml"),
               StudyError);
  EXPECT_THROW(load_study((kConfigDir / "no_such_study.toml").string()), StudyError);
}

}  // namespace
}  // namespace pistonopt
