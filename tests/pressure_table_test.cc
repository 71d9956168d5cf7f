// The pressure-table reader: degrees and bar in, the samples CylinderPressure
// interpolates out; malformed files rejected naming file and line.
#include "app/pressure_table.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/cylinder_pressure.h"
#include "model/kinematics.h"

namespace pistonopt {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

const std::vector<double> kAngles = {0.0, 30.0, 75.0, 120.0, 170.0, 200.0, 250.0, 290.0, 330.0};
const std::vector<double> kValues = {7.6e5, 2.0e5, 0.6e5, 0.6e5, 0.6e5, 1.0e5, 3.0e5, 7.6e5, 7.6e5};

CylinderPressure from_csv(const std::string& path, PressureInterpolation interpolation =
                                                       PressureInterpolation::monotone_cubic) {
  const PressureSamples samples = read_pressure_table(path);
  return CylinderPressure::from_table(samples.crank_deg, samples.absolute_Pa, interpolation);
}

class TempFile {
 public:
  TempFile(const std::string& name, const std::string& contents)
      : path_(::testing::TempDir() + "pistonopt_" + name) {
    std::ofstream(path_) << contents;
  }
  ~TempFile() { std::remove(path_.c_str()); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

TEST(PressureTable, ReadsDegreesAndBar) {
  const TempFile file("good.csv",
                      "# generated for a test\n"
                      "crank_angle_deg,pressure_bar\n"
                      "0, 7.6\n"
                      "\n"
                      "30,2.0\r\n"
                      "# a comment inside\n"
                      "75,0.6\n120,0.6\n170,0.6\n200,1.0\n250,3.0\n290,7.6\n330,7.6\n"
                      "360,7.6\n");
  const CylinderPressure csv = from_csv(file.path());
  const CylinderPressure table = CylinderPressure::from_table(kAngles, kValues);
  for (double a = 0.0; a < 2.0 * kPi; a += 0.05) {
    EXPECT_NEAR(csv.absolute_Pa(a), table.absolute_Pa(a), 1e-9 * 7.6e5) << a;
  }
}

void expect_bad_csv(const std::string& contents, const std::string& line,
                    const std::string& fragment) {
  const TempFile file("bad.csv", contents);
  try {
    (void)read_pressure_table(file.path());
    FAIL() << "accepted a CSV that should fail with '" << fragment << "'";
  } catch (const std::runtime_error& error) {
    const std::string what = error.what();
    EXPECT_NE(what.find(file.path() + line), std::string::npos) << what;
    EXPECT_NE(what.find(fragment), std::string::npos) << what;
  }
}

TEST(PressureTable, RejectsMalformedFilesNamingFileAndLine) {
  expect_bad_csv("# c\n0,1.0\n90,abc\n180,2.0\n", ":3:", "non-numeric pressure 'abc'");
  expect_bad_csv("angle,bar\n0,1.0\nx,2.0\n180,2.0\n", ":3:", "non-numeric crank angle 'x'");
  expect_bad_csv("0,1.0\n90,2.0\n90,3.0\n", ":3:", "does not increase");
  expect_bad_csv("0,1.0\n90,-2.0\n180,3.0\n", ":2:", "non-positive");
  expect_bad_csv("0,1.0\n90,2.0,5\n180,3.0\n", ":2:", "expected 2 columns");
  expect_bad_csv("0,1.0\n180,2.0\n", ":", "at least 3");
  expect_bad_csv("0,1.0\n90,2.0\n180,3.0\n360,1.5\n", ":4:", "span >= 360 deg");
  expect_bad_csv("0,1.0\n90,2.0\n180,3.0\n360,1.0\n370,1.0\n", ":5:", "closing point");
  EXPECT_THROW((void)read_pressure_table(::testing::TempDir() + "does_not_exist.csv"),
               std::runtime_error);
}

// The committed example table was generated from the ideal cycle with the parameters its
// header states; it is printed to 1e-6 bar (0.1 Pa), and its knots are 2 deg apart, so the
// ideal cycle at those angles must match to the printing resolution.
TEST(PressureTable, ExampleTableMatchesItsIdealCycle) {
  const std::string path = PISTONOPT_SOURCE_DIR "/configs/pressure_r600a_lbp.csv";
  const CylinderPressure table = from_csv(path, PressureInterpolation::linear);
  SliderCrankOptions crank_options;  // r = 11.4 mm, l = 47 mm, s = 2.7 mm
  const SliderCrank crank(crank_options);
  IdealCycleOptions o;  // 0.624 bar / 7.6 bar, n = 1.1, clearance 3 %
  o.suction_valve_drop_Pa = 0.05e5;
  o.discharge_valve_overpressure_Pa = 0.4e5;
  const CylinderPressure cycle =
      CylinderPressure::ideal_cycle(o, crank, kPi * 0.25 * 25.4e-3 * 25.4e-3);
  for (int deg = 0; deg < 360; deg += 2) {
    EXPECT_NEAR(table.absolute_Pa(deg * kDeg), cycle.absolute_Pa(deg * kDeg), 0.06) << deg;
  }
}

}  // namespace
}  // namespace pistonopt
