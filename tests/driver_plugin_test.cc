// The drivers plug-in (optim/driver_library.h), with the real executable as a
// child process: a simulation never loads it (PISTONOPT_DRIVERS_PLUGIN pointing
// nowhere does not matter to it), nor does an NLopt optimisation; a run that
// needs Ceres or pagmo2 without it is an error, before its first design, naming
// where it looked and how to point at it; a file that is not
// the plug-in is refused with the loader's reason; --version names the one it
// loaded.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/cli_fixture.h"

namespace {

namespace fs = std::filesystem;
using pistonopt_test::kSourceDir;
using pistonopt_test::quote;

const std::string kMissing = "/nonexistent/libpistonopt_drivers.so";

const std::string kCoarse =
    " --set numerics.grid=custom --set numerics.axial_nodes=9"
    " --set numerics.circumferential_nodes=5 --set numerics.step_deg=4";

class DriverPlugin : public pistonopt_test::CliFixture {
 protected:
  // A two-variable optimisation file on a coarse grid with the given [driver]
  // algorithm.
  std::string optimisation_file(const std::string& algorithm) {
    const fs::path path = dir_ / "optimise.toml";
    std::ofstream(path)
        << "base = \"" << (kSourceDir / "configs/base.toml").string() << "\"\n"
        << "set = [\"numerics.axial_nodes = 9\", \"numerics.circumferential_nodes = 5\", "
           "\"numerics.step_deg = 4\"]\n"
           "[[variable]]\nkey = \"groove.edge_from_skirt_mm\"\nlower = 2.0\nupper = 12.0\n"
           "[[variable]]\nkey = \"groove.width_mm\"\nlower = 1.0\nupper = 8.0\n"
           "[objective]\nfigure = \"power_total_W\"\n"
           "[driver]\nalgorithm = \""
        << algorithm << "\"\nmax_evaluations = 6\n";
    return quote(path.string());
  }
  // "optimise FILE -o DIR" for optimisation_file(algorithm).
  std::string optimise(const std::string& algorithm) {
    std::string command = "optimise ";
    command += optimisation_file(algorithm);
    command += " -o ";
    command += quote((dir_ / "out").string());
    return command;
  }
  static std::string with_plugin(const std::string& path) {
    return "PISTONOPT_DRIVERS_PLUGIN=" + quote(path) + " ";
  }
};

TEST_F(DriverPlugin, ASimulationDoesNotLoadIt) {
  EXPECT_EQ(run("simulate " + quote((kSourceDir / "configs/base.toml").string()) + kCoarse +
                    " -o " + quote((dir_ / "out").string()),
                with_plugin(kMissing)),
            0)
      << stderr_;
  EXPECT_EQ(stderr_.find("plug-in"), std::string::npos) << stderr_;
}

TEST_F(DriverPlugin, CeresWithoutItNamesWhereItLookedAndHowToPointAtIt) {
  EXPECT_NE(run(optimise("ceres"), with_plugin(kMissing)), 0);
  EXPECT_NE(stderr_.find("looked for " + kMissing), std::string::npos) << stderr_;
  EXPECT_NE(stderr_.find("PISTONOPT_DRIVERS_PLUGIN"), std::string::npos) << stderr_;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "history.csv")) << "it stops before the first design";
}

TEST_F(DriverPlugin, AParetoFrontWithoutItStopsBeforeItsFirstDesign) {
  EXPECT_NE(run("pareto " + quote((kSourceDir / "configs/pareto.toml").string()) + " -o " +
                    quote((dir_ / "out").string()),
                with_plugin(kMissing)),
            0);
  EXPECT_NE(stderr_.find("looked for " + kMissing), std::string::npos) << stderr_;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "history.csv"));
}

TEST_F(DriverPlugin, NloptRunsWithoutIt) {
  EXPECT_EQ(run(optimise("LN_COBYLA"), with_plugin(kMissing)), 0) << stderr_;
}

TEST_F(DriverPlugin, AFileThatIsNotThePluginIsRefusedWithTheLoadersReason) {
  const fs::path fake = dir_ / "libpistonopt_drivers.so";
  std::ofstream(fake) << "not a shared library\n";
  EXPECT_NE(run(optimise("ceres"), with_plugin(fake.string())), 0);
  EXPECT_NE(stderr_.find("cannot load the plug-in " + fake.string()), std::string::npos) << stderr_;
}

TEST_F(DriverPlugin, VersionNamesTheLoadedPluginAndItsLibraries) {
  ASSERT_EQ(run("--version"), 0) << stderr_;
  EXPECT_NE(stdout_.find("libpistonopt_drivers.so\n"), std::string::npos) << stdout_;
  EXPECT_NE(stdout_.find("\nCeres 2."), std::string::npos) << stdout_;
  EXPECT_NE(stdout_.find("\npagmo2 2."), std::string::npos) << stdout_;
  ASSERT_EQ(run("--version", with_plugin(kMissing)), 0) << stderr_;
  EXPECT_NE(stdout_.find("Ceres unknown (no drivers plug-in)"), std::string::npos) << stdout_;
  EXPECT_NE(stdout_.find("drivers plug-in: not found"), std::string::npos) << stdout_;
}

}  // namespace
