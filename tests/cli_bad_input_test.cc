// Bad input to every command of the real executable. Each case
// must exit with code 2 within a time limit (no crash, no hang), print
// "error: ..." naming the key (or the file and line), the value and what is
// allowed, print nothing on stdout and leave no file behind (no --out directory,
// no temporary file next to the inputs).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "tests/cli_fixture.h"

namespace {

namespace fs = std::filesystem;

using pistonopt_test::kSourceDir;
using pistonopt_test::quote;
using pistonopt_test::read;

// A bad input: the files to create in the test's directory, the arguments
// ("@D" stands for that directory, "@S" for the source tree; --out @D/out is
// appended unless the arguments name --out themselves) and the substrings the
// error message must contain.
struct BadInput {
  const char* name;
  std::vector<std::pair<std::string, std::string>> files;
  std::string args;
  std::vector<std::string> expected;
};

std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

// configs/base.toml with one piece of text replaced (which must be there).
// Called while the case table below is initialised, which clang with the
// precompiled header does before it initialises kSourceDir (an inline variable
// of cli_fixture.h): the path from the macro.
std::string base_with(const std::string& from, const std::string& to) {
  const std::string text = read(fs::path(PISTONOPT_SOURCE_DIR) / "configs/base.toml");
  const auto at = text.find(from);
  if (at == std::string::npos) return "missing text in base.toml: " + from;
  return text.substr(0, at) + to + text.substr(at + from.size());
}

// A small optimisation problem over configs/base.toml; `variable` and `rest` are
// spliced in as they are.
std::string optimise_file(const std::string& variable, const std::string& rest = "") {
  return "base = \"@S/configs/base.toml\"\n"
         "set = [\"numerics.axial_nodes = 9\", \"numerics.circumferential_nodes = 5\"]\n"
         "[[variable]]\n" +
         variable +
         "\n"
         "[objective]\nfigure = \"power_total_W\"\n" +
         rest;
}

const std::string kEdgeVariable = "key = \"groove.edge_from_skirt_mm\"\nlower = 2.0\nupper = 12.0";

// A study of the base config with one case; `extra` is appended.
std::string study_file(const std::string& head, const std::string& extra = "") {
  return head +
         "\n[[group]]\nname = \"g\"\n[[group.case]]\nname = \"c1\"\n"
         "set = [\"numerics.axial_nodes = 9\"]\n" +
         extra;
}

// gtest prints a failing parameter by its name.
void PrintTo(const BadInput& c, std::ostream* os) { *os << c.name; }

const std::string kSim = "simulate @S/configs/base.toml ";
const std::string kTable = kSim + "--set pressure.source=table --set pressure.table=@D/p.csv";

const std::vector<BadInput> kBadInputs = {
    // --- simulate: keys, types, values ---------------------------------------------
    {"unknown key (--set)",
     {},
     kSim + "--set piston.clearence_um=3",
     {"piston.clearence_um", "unknown key", "did you mean piston.clearance_um"}},
    {"unknown key in the file",
     {{"c.toml", base_with("clearance_um = 3.0", "clearence_um = 3.0")}},
     "simulate @D/c.toml",
     {"c.toml:", "unknown key piston.clearence_um", "did you mean piston.clearance_um"}},
    {"unknown section",
     {{"c.toml", base_with("[lubricant]", "[lubricants]")}},
     "simulate @D/c.toml",
     {"c.toml:", "lubricants", "did you mean lubricant"}},
    {"string for a float",
     {},
     kSim + "--set 'piston.clearance_um=\"three\"'",
     {"piston.clearance_um", "\"three\"", "expected float"}},
    {"integer for a boolean",
     {},
     kSim + "--set groove.enabled=1",
     {"groove.enabled", "got integer 1", "expected boolean"}},
    {"float for an integer",
     {},
     kSim + "--set numerics.axial_nodes=12.5",
     {"numerics.axial_nodes", "12.5", "expected integer"}},
    {"array for a float",
     {{"c.toml", base_with("mass_kg = 0.031", "mass_kg = [0.031]")}},
     "simulate @D/c.toml",
     {"c.toml:", "piston.mass_kg", "got array", "expected float"}},
    {"negative clearance",
     {},
     kSim + "--set piston.clearance_um=-1",
     {"piston.clearance_um = -1", "out of range", "inside (0, piston.diameter_mm / 2 = 12700 um)"}},
    {"clearance larger than the radius",
     {},
     kSim + "--set piston.clearance_um=20000",
     {"piston.clearance_um = 20000", "less than the piston radius"}},
    {"nan viscosity",
     {},
     kSim + "--set lubricant.viscosity_Pa_s=nan",
     {"lubricant.viscosity_Pa_s", "nan", "finite"}},
    {"infinite speed",
     {},
     kSim + "--set crank.speed_rpm=inf",
     {"crank.speed_rpm", "inf", "finite"}},
    {"step that does not divide 360",
     {},
     kSim + "--set numerics.step_deg=0.7",
     {"numerics.step_deg = 0.7", "divisor of 360"}},
    {"too few axial nodes",
     {},
     kSim + "--set numerics.axial_nodes=3",
     {"numerics.axial_nodes = 3", "[4, 2001]"}},
    {"unknown choice",
     {},
     kSim + "--set model.cavitation=jfo",
     {"model.cavitation", "jfo", "\"reynolds\"", "\"half_sommerfeld\""}},
    {"rod shorter than the crank",
     {},
     kSim + "--set crank.rod_length_mm=5",
     {"crank.rod_length_mm = 5", "crank.radius_mm"}},
    {"--set without a value",
     {},
     kSim + "--set piston.clearance_um",
     {"piston.clearance_um", "KEY=VALUE"}},
    // --- simulate: geometry --------------------------------------------------------
    {"groove past the head end",
     {},
     kSim + "--set groove.width_mm=12",
     {"groove.width_mm", "piston.length_mm = 16.57"}},
    {"no skirt land (groove at the skirt end)",
     {},
     kSim + "--set groove.edge_from_skirt_mm=0",
     {"groove.edge_from_skirt_mm = 0", "inside (0, piston.length_mm = 16.57)"}},
    {"no head land (groove at the head end)",
     {},
     kSim + "--set groove.edge_from_skirt_mm=13.75",
     {"groove.width_mm",
      "groove.edge_from_skirt_mm + groove.width_mm = 16.57 must be < piston.length_mm = 16.57"}},
    {"wristpin outside the piston",
     {},
     kSim + "--set piston.wristpin_from_skirt_mm=20",
     {"piston.wristpin_from_skirt_mm = 20", "(0, "}},
    {"centre of mass outside the piston",
     {},
     kSim + "--set piston.cm_from_skirt_mm=-2",
     {"piston.cm_from_skirt_mm = -2", "(0, "}},
    // --- simulate: pressure tables -------------------------------------------------
    {"missing pressure table",
     {},
     kSim + "--set pressure.source=table --set pressure.table=@D/none.csv",
     {"pressure.table", "none.csv", "no such file"}},
    {"empty pressure table", {{"p.csv", ""}}, kTable, {"pressure.table", "p.csv", "at least 3"}},
    {"pressure table of comments only",
     {{"p.csv", "# angle, bar\n# nothing\n"}},
     kTable,
     {"pressure.table", "p.csv", "at least 3"}},
    {"garbled (binary) pressure table",
     {{"p.csv", std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR\xff\xfe", 18)}},
     kTable,
     {"pressure.table", "p.csv:", "expected 2 columns"}},
    {"text in a number",
     {{"p.csv", "crank_deg,p_bar\n0,1.0\n90,abc\n180,2.0\n270,1.5\n"}},
     kTable,
     {"pressure.table", "p.csv:3", "non-numeric pressure 'abc'"}},
    {"non-monotone angles",
     {{"p.csv", "0,1.0\n90,2.0\n80,3.0\n180,2.0\n270,1.5\n"}},
     kTable,
     {"pressure.table", "p.csv:3", "does not increase"}},
    {"negative pressure",
     {{"p.csv", "0,1.0\n90,-2.0\n180,2.0\n270,1.5\n"}},
     kTable,
     {"pressure.table", "p.csv:2", "-2.0", "absolute pressure"}},
    {"three columns",
     {{"p.csv", "0,1.0,3\n90,2.0,3\n180,2.0,3\n"}},
     kTable,
     {"pressure.table", "p.csv:1", "expected 2 columns"}},
    {"table spanning more than 360 deg",
     {{"p.csv", "0,1.0\n120,2.0\n240,3.0\n400,1.5\n"}},
     kTable,
     {"pressure.table", "p.csv:4", ">= 360 deg"}},
    {"table missing half of the cycle",
     {{"p.csv", "0,7.0\n45,3.0\n90,1.0\n135,0.7\n180,0.6\n"}},
     kTable,
     {"pressure.table", "p.csv", "no point from 180 to 360 deg", "at most 90 deg apart"}},
    // --- simulate: files and the command line --------------------------------------
    {"missing config file", {}, "simulate @D/none.toml", {"none.toml", "no such file"}},
    {"config is a directory", {}, "simulate @S/configs", {"configs", "no such file"}},
    {"empty config file",
     {{"c.toml", ""}},
     "simulate @D/c.toml",
     {"c.toml", "missing required key"}},
    {"binary (non-TOML) config file",
     {{"c.toml", std::string("\x7f"
                             "ELF\x02\x01\x01\0\0\0\xff\xfe\x01",
                             13)}},
     "simulate @D/c.toml",
     {"c.toml:1"}},
    {"TOML syntax error",
     {{"c.toml", base_with("clearance_um = 3.0", "clearance_um = 3.0.0")}},
     "simulate @D/c.toml",
     {"c.toml:16:19", "TOML syntax error"}},
    {"--out is a file",
     {{"file", "x"}},
     kSim + "--out @D/file",
     {"--out", "file", "not a directory"}},
    {"--out below a file (not writable)",
     {{"file", "x"}},
     kSim + "--out @D/file/out",
     {"--out", "file/out", "cannot"}},
    {"--out in a file system that takes no directory",
     {},
     kSim + "--out /proc/pistonopt-out",
     {"--out", "/proc/pistonopt-out", "cannot be created"}},
    {"a grid too large for memory",
     {},
     kSim + "--set numerics.axial_nodes=2001 --set numerics.circumferential_nodes=2001",
     {"numerics.axial_nodes = 2001", "2001 x 2001", "GiB", "at most 8 GiB"}},
    {"a step whose steps per cycle overflow",
     {},
     kSim + "--set numerics.step_deg=8.381903171539307e-08",
     {"numerics.step_deg = 8.381903171539307e-08", "out of range", "[0.0036, 10]"}},
    {"--pressure-at nan",
     {},
     kSim + "--out @D/out --pressure-at nan",
     {"--pressure-at", "nan", "finite"}},
    {"--plot without --out", {}, kSim + "--plot --out ''", {"--plot", "--out"}},
    {"--map-at out of range", {}, kSim + "--plot --map-at 400", {"--map-at", "400", "[0, 360]"}},
    {"--map-at without --plot", {}, kSim + "--map-at 90", {"--map-at", "--plot"}},
    {"--vtk without --out", {}, kSim + "--vtk --out ''", {"--vtk", "--out"}},
    {"--vtk-stride without --vtk", {}, kSim + "--vtk-stride 2", {"--vtk-stride", "--vtk"}},
    {"--vtk-stride 0",
     {},
     kSim + "--vtk --vtk-stride 0",
     {"--vtk-stride 0", "out of range", "from 1 to the cycle's 720"}},
    {"--vtk-stride beyond the cycle",
     {},
     kSim + "--vtk --vtk-stride 721",
     {"--vtk-stride 721", "from 1 to the cycle's 720"}},
    {"--vtk-stride not a whole number",
     {},
     kSim + "--vtk --vtk-stride 1.5",
     {"--vtk-stride", "1.5"}},
    {"unknown option", {}, kSim + "--sett x=1", {"--sett"}},
    // --- study ----------------------------------------------------------------------
    {"study: unknown key",
     {{"s.toml", study_file("base = \"@S/configs/base.toml\"\nbasis = 1\n")}},
     "study @D/s.toml",
     {"s.toml:2", "unknown key basis", "allowed"}},
    {"study: missing base config",
     {{"s.toml", study_file("base = \"none.toml\"")}},
     "study @D/s.toml",
     {"s.toml:1", "none.toml"}},
    {"study: duplicate case",
     {{"s.toml", study_file("base = \"@S/configs/base.toml\"", "[[group.case]]\nname = \"c1\"\n")}},
     "study @D/s.toml",
     {"s.toml:", "c1", "duplicate"}},
    {"study: set entry without '='",
     {{"s.toml", study_file("base = \"@S/configs/base.toml\"\nset = [\"numerics.step_deg\"]")}},
     "study @D/s.toml",
     {"s.toml:2", "\"numerics.step_deg\"", "KEY=VALUE"}},
    {"study: bad shared override",
     {{"s.toml", study_file("base = \"@S/configs/base.toml\"")}},
     "study @D/s.toml --set piston.clearance_um=0",
     {"piston.clearance_um = 0", "inside (0, "}},
    {"study: --jobs 0",
     {{"s.toml", study_file("base = \"@S/configs/base.toml\"")}},
     "study @D/s.toml --jobs 0",
     {"--jobs", "0", "not in range 1 to 4096"}},
    {"study: --out below a file",
     {{"s.toml", study_file("base = \"@S/configs/base.toml\"")}, {"file", "x"}},
     "study @D/s.toml --out @D/file/out",
     {"--out", "file/out", "cannot"}},
    // --- optimise -------------------------------------------------------------------
    {"optimise: variable on a non-numeric key",
     {{"o.toml", optimise_file("key = \"model.cavitation\"\nlower = 0\nupper = 1")}},
     "optimise @D/o.toml",
     {"o.toml:", "model.cavitation", "not a float config key"}},
    {"optimise: variable on an unknown key",
     {{"o.toml", optimise_file("key = \"groove.edge_mm\"\nlower = 2\nupper = 12")}},
     "optimise @D/o.toml",
     {"o.toml:4", "groove.edge_mm", "not a config key", "did you mean"}},
    {"optimise: bounds min = max",
     {{"o.toml", optimise_file("key = \"groove.width_mm\"\nlower = 5.0\nupper = 5.0")}},
     "optimise @D/o.toml",
     {"o.toml:", "groove.width_mm", "lower", "upper"}},
    {"optimise: bounds min > max",
     {{"o.toml", optimise_file("key = \"groove.width_mm\"\nlower = 6.0\nupper = 1.0")}},
     "optimise @D/o.toml",
     {"o.toml:", "groove.width_mm", "lower", "upper"}},
    {"optimise: initial point outside its bounds",
     {{"o.toml", optimise_file(kEdgeVariable + "\ninitial = 13.0")}},
     "optimise @D/o.toml",
     {"o.toml:", "groove.edge_from_skirt_mm", "13", "[2, 12]"}},
    {"optimise: base value outside the bounds",
     {{"o.toml", optimise_file("key = \"groove.edge_from_skirt_mm\"\nlower = 8.0\nupper = 12.0")}},
     "optimise @D/o.toml",
     {"o.toml:", "groove.edge_from_skirt_mm", "7.04", "[8, 12]"}},
    {"optimise: nan bound",
     {{"o.toml", optimise_file("key = \"groove.width_mm\"\nlower = nan\nupper = 6.0")}},
     "optimise @D/o.toml",
     {"o.toml:", "lower", "nan", "finite"}},
    {"optimise: unknown objective figure",
     {{"o.toml", "base = \"@S/configs/base.toml\"\n[[variable]]\n" + kEdgeVariable +
                     "\n[objective]\nfigure = \"power_W\"\n"}},
     "optimise @D/o.toml",
     {"o.toml:7", "\"power_W\"", "one of: power_hydrodynamic_W"}},
    {"optimise: constraint with min and max",
     {{"o.toml", optimise_file(kEdgeVariable,
                               "[[constraint]]\nfigure = \"min_film_um\"\nmin = 1.0\n"
                               "max = 2.0\nreason = \"x\"\n")}},
     "optimise @D/o.toml",
     {"o.toml:", "min", "max", "exactly one"}},
    {"optimise: land limit not > 0",
     {{"o.toml", optimise_file(kEdgeVariable, "[lands]\nhead_min_mm = 0\nreason = \"seal\"\n")}},
     "optimise @D/o.toml",
     {"o.toml:", "head_min_mm", "0", "> 0"}},
    {"optimise: driver budget 0",
     {{"o.toml", optimise_file(kEdgeVariable, "[driver]\nmax_evaluations = 0\n")}},
     "optimise @D/o.toml",
     {"o.toml:", "max_evaluations = 0", "in [1, "}},
    {"optimise: unknown driver",
     {{"o.toml", optimise_file(kEdgeVariable, "[driver]\nalgorithm = \"LN_FAST\"\n")}},
     "optimise @D/o.toml",
     {"o.toml:", "LN_FAST", "LN_COBYLA"}},
    {"optimise: not a TOML file",
     {{"o.toml", "key: value\n- list\n"}},
     "optimise @D/o.toml",
     {"o.toml:1"}},
    {"optimise: missing file", {}, "optimise @D/none.toml", {"none.toml", "no such file"}},
    {"optimise: --resume without a history",
     {{"o.toml", optimise_file(kEdgeVariable)}},
     "optimise @D/o.toml --resume --out @D/out",
     {"--resume", "history.csv"}},
    {"optimise: --resume without --out",
     {{"o.toml", optimise_file(kEdgeVariable)}},
     "optimise @D/o.toml --resume NO_OUT",
     {"--resume", "--out"}},
    {"optimise: --out below a file",
     {{"o.toml", optimise_file(kEdgeVariable)}, {"file", "x"}},
     "optimise @D/o.toml --out @D/file/out",
     {"--out", "file/out", "cannot"}},
    // --- pareto ---------------------------------------------------------------------
    {"pareto: no [pareto] table",
     {{"o.toml", optimise_file(kEdgeVariable)}},
     "pareto @D/o.toml",
     {"o.toml", "no [pareto] table"}},
    {"pareto: unknown second figure",
     {{"o.toml", optimise_file(kEdgeVariable, "[pareto]\nfigure = \"wear\"\n")}},
     "pareto @D/o.toml",
     {"o.toml:", "\"wear\"", "one of: power_hydrodynamic_W"}},
    {"pareto: second figure is the objective",
     {{"o.toml", optimise_file(kEdgeVariable, "[pareto]\nfigure = \"power_total_W\"\n")}},
     "pareto @D/o.toml",
     {"o.toml:", "power_total_W", "second one"}},
    {"pareto: unknown method",
     {{"o.toml", optimise_file(kEdgeVariable, "[pareto]\nfigure = \"wear_rate_m3_per_s\"\n")}},
     "pareto @D/o.toml --method bogus",
     {"--method", "bogus", "epsilon", "nsga2"}},
    {"pareto: --resume without a history",
     {{"o.toml", optimise_file(kEdgeVariable, "[pareto]\nfigure = \"wear_rate_m3_per_s\"\n")}},
     "pareto @D/o.toml --resume --out @D/out",
     {"--resume", "evaluations.csv"}},
    {"pareto: --out below a file",
     {{"o.toml", optimise_file(kEdgeVariable, "[pareto]\nfigure = \"wear_rate_m3_per_s\"\n")},
      {"file", "x"}},
     "pareto @D/o.toml --out @D/file/out",
     {"--out", "file/out", "cannot"}},
};

// The history --resume reads, for the cases below (they need a directory with a
// history in it, which the table above cannot express).
const std::string kHistoryHeader =
    "index,groove.edge_from_skirt_mm,power_total_W,objective,ok,feasible,status,reason,"
    "evaluation_time_s\n";

class CliBadInput : public pistonopt_test::CliFixture,
                    public ::testing::WithParamInterface<BadInput> {
 protected:
  // Runs the command with a time limit; returns the exit code (-1: killed by a
  // signal, 124: timed out).
  int run_limited(const std::string& args) { return run(args, "timeout -k 5 60 "); }

  std::set<std::string> files() const {
    std::set<std::string> names;
    for (const auto& entry : fs::recursive_directory_iterator(dir_)) {
      names.insert(fs::relative(entry.path(), dir_).string());
    }
    return names;
  }
};

TEST_P(CliBadInput, ExitsWithCode2NamingTheProblemAndWritesNothing) {
  const BadInput& c = GetParam();
  for (const auto& [name, content] : c.files) {
    std::ofstream(dir_ / name, std::ios::binary)
        << replace_all(replace_all(content, "@D", dir_.string()), "@S", kSourceDir.string());
  }
  std::string args = replace_all(replace_all(c.args, "@D", quote(dir_.string())), "@S",
                                 quote(kSourceDir.string()));
  if (const auto at = args.find(" NO_OUT"); at != std::string::npos) {
    args.erase(at);
  } else if (args.find("--out") == std::string::npos) {
    args += " --out " + quote((dir_ / "out").string());
  }
  const std::set<std::string> before = files();

  const int code = run_limited(args);
  EXPECT_EQ(code, 2) << "pistonopt " << args << "\nstderr:\n" << stderr_;
  EXPECT_EQ(stderr_.find("error"), 0u) << stderr_;
  for (const auto& text : c.expected) {
    EXPECT_NE(stderr_.find(text), std::string::npos)
        << "the message does not contain \"" << text << "\":\n"
        << stderr_;
  }
  EXPECT_EQ(stdout_, "");
  std::set<std::string> after = files();
  after.erase("stdout");
  after.erase("stderr");
  EXPECT_EQ(after, before) << "files were written or left behind";
}

std::string test_name(const ::testing::TestParamInfo<BadInput>& info) {
  std::string name = std::to_string(info.index) + "_";
  for (const char c : std::string(info.param.name)) {
    name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  }
  return name;
}

INSTANTIATE_TEST_SUITE_P(AllCommands, CliBadInput, ::testing::ValuesIn(kBadInputs), test_name);

// There are at least 30 distinct bad inputs, and each names what it expects.
TEST(CliBadInputTable, HasAtLeastThirtyCases) {
  EXPECT_GE(kBadInputs.size(), 30u);
  std::set<std::string> names;
  for (const auto& c : kBadInputs) {
    EXPECT_TRUE(names.insert(c.name).second) << "duplicate case " << c.name;
    EXPECT_FALSE(c.expected.empty()) << c.name;
  }
}

// --resume of a history that does not fit: exit 2 naming the file and line, the
// history left untouched and nothing else written.
class CliBadHistory : public pistonopt_test::CliFixture {
 protected:
  void check_resume_rejected(const std::string& history, const std::vector<std::string>& expected) {
    std::ofstream(dir_ / "o.toml")
        << replace_all(optimise_file(kEdgeVariable), "@S", kSourceDir.string());
    fs::create_directories(dir_ / "out");
    std::ofstream(dir_ / "out" / "history.csv", std::ios::binary) << history;
    const int code = run("optimise " + quote((dir_ / "o.toml").string()) + " --resume --out " +
                         quote((dir_ / "out").string()));
    EXPECT_EQ(code, 2) << stderr_;
    for (const auto& text : expected) {
      EXPECT_NE(stderr_.find(text), std::string::npos) << text << " in\n" << stderr_;
    }
    EXPECT_EQ(read(dir_ / "out" / "history.csv"), history);
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_ / "out")) {
      names.push_back(entry.path().filename().string());
    }
    EXPECT_EQ(names, std::vector<std::string>{"history.csv"});
  }
};

TEST_F(CliBadHistory, OtherVariables) {
  check_resume_rejected(
      "index,groove.width_mm,objective,ok,feasible,status,reason,"
      "evaluation_time_s\n",
      {"history.csv:1", "groove.width_mm", "groove.edge_from_skirt_mm"});
}

TEST_F(CliBadHistory, TextInANumber) {
  check_resume_rejected(kHistoryHeader + "1,7.04,2.5,2.5,true,true,converged,,0.1\n" +
                            "2,abc,2.5,2.5,true,true,converged,,0.1\n" +
                            "3,7.5,2.5,2.5,true,true,converged,,0.1\n",
                        {"history.csv:3", "groove.edge_from_skirt_mm", "abc", "not a number"});
}

TEST_F(CliBadHistory, UnknownStatus) {
  check_resume_rejected(kHistoryHeader + "1,7.04,2.5,2.5,true,true,converged,,0.1\n" +
                            "2,7.5,2.5,2.5,true,true,done,,0.1\n",
                        {"history.csv:3", "status = \"done\" is not known", "converged"});
}

TEST_F(CliBadHistory, MissingFields) {
  check_resume_rejected(kHistoryHeader + "1,7.04,2.5\n",
                        {"history.csv:2", "3 fields", "header has 9"});
}

TEST_F(CliBadHistory, NotAHistory) {
  check_resume_rejected("\x89PNG\r\n\x1a\n", {"history.csv:1", "not a pistonopt optimise history"});
}

}  // namespace
