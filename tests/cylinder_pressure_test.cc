#include "model/cylinder_pressure.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/kinematics.h"

namespace pistonopt {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// A non-uniform table with a plateau, a steep rise and a fall (like a cylinder pressure).
const std::vector<double> kAngles = {0.0, 30.0, 75.0, 120.0, 170.0, 200.0, 250.0, 290.0, 330.0};
const std::vector<double> kValues = {7.6e5, 2.0e5, 0.6e5, 0.6e5, 0.6e5, 1.0e5, 3.0e5, 7.6e5, 7.6e5};

class TableInterpolation : public ::testing::TestWithParam<PressureInterpolation> {};

TEST_P(TableInterpolation, ReproducesKnotsAndIsPeriodic) {
  const CylinderPressure p = CylinderPressure::from_table(kAngles, kValues, GetParam());
  for (std::size_t i = 0; i < kAngles.size(); ++i) {
    // Knots are hit to rounding of the angle conversion (the slope times ~1e-16 rad).
    EXPECT_NEAR(p.absolute_Pa(kAngles[i] * kDeg), kValues[i], 1e-9 * kValues[i]) << i;
  }
  EXPECT_DOUBLE_EQ(p.max_Pa(), 7.6e5);
  EXPECT_DOUBLE_EQ(p.min_Pa(), 0.6e5);
  // Periodic: alpha, alpha + 2 pi k agree up to the rounding of the shifted argument
  // (|dp/dalpha| ~ 1e6 Pa/rad times a few 1e-15 rad).
  for (double alpha = -7.0; alpha < 14.0; alpha += 0.37) {
    const double value = p.absolute_Pa(alpha);
    EXPECT_NEAR(p.absolute_Pa(alpha + 2.0 * kPi), value, 1e-7) << alpha;
    EXPECT_NEAR(p.absolute_Pa(alpha - 4.0 * kPi), value, 1e-7) << alpha;
  }
  // The closing interval (330 deg -> 360 deg) is flat at 7.6 bar and joins the first knot.
  EXPECT_NEAR(p.absolute_Pa(345.0 * kDeg), 7.6e5, 1e-9 * 7.6e5);
  EXPECT_NEAR(p.absolute_Pa(2.0 * kPi - 1e-12), 7.6e5, 1e-3);
}

TEST_P(TableInterpolation, StaysMonotoneBetweenMonotoneData) {
  const CylinderPressure p = CylinderPressure::from_table(kAngles, kValues, GetParam());
  // On every interval the interpolant must stay within the two knot values and move
  // monotonically (Fritsch & Carlson 1980): no overshoot above 7.6 bar, none below 0.6 bar.
  for (std::size_t i = 0; i < kAngles.size(); ++i) {
    const double a0 = kAngles[i];
    const double a1 = i + 1 < kAngles.size() ? kAngles[i + 1] : kAngles[0] + 360.0;
    const double y0 = kValues[i];
    const double y1 = kValues[(i + 1) % kValues.size()];
    const double lo = std::min(y0, y1);
    const double hi = std::max(y0, y1);
    const double direction = y1 > y0 ? 1.0 : (y1 < y0 ? -1.0 : 0.0);
    double previous = y0;
    for (int j = 1; j <= 200; ++j) {
      const double value = p.absolute_Pa((a0 + (a1 - a0) * j / 200.0) * kDeg);
      EXPECT_GE(value, lo - 1e-9 * hi) << "interval " << i << ", j " << j;
      EXPECT_LE(value, hi + 1e-9 * hi) << "interval " << i << ", j " << j;
      EXPECT_GE(direction * (value - previous), -1e-9 * hi) << "interval " << i << ", j " << j;
      if (direction == 0.0) {
        EXPECT_NEAR(value, y0, 1e-9 * hi);
      }
      previous = value;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Interpolations, TableInterpolation,
                         ::testing::Values(PressureInterpolation::monotone_cubic,
                                           PressureInterpolation::linear),
                         [](const ::testing::TestParamInfo<PressureInterpolation>& param_info) {
                           return param_info.param == PressureInterpolation::linear
                                      ? std::string("linear")
                                      : std::string("monotone_cubic");
                         });

TEST(CylinderPressureTable, LinearIsPiecewiseLinear) {
  const CylinderPressure p =
      CylinderPressure::from_table(kAngles, kValues, PressureInterpolation::linear);
  EXPECT_NEAR(p.absolute_Pa(15.0 * kDeg), 0.5 * (7.6e5 + 2.0e5), 1e-6);
  EXPECT_NEAR(p.absolute_Pa(210.0 * kDeg), 1.0e5 + 0.2 * 2.0e5, 1e-6);
}

// The cubic converges with at least second order on smooth data (third order away from
// extrema, where Fritsch-Carlson sets the slope to zero and the local error is O(h^2)).
TEST(CylinderPressureTable, MonotoneCubicConvergesOnSmoothData) {
  const auto exact = [](double a) { return 3.0e5 + 2.0e5 * std::sin(a) + 0.5e5 * std::cos(2 * a); };
  std::vector<double> errors;
  for (int n : {36, 72, 144, 288}) {
    std::vector<double> angles, values;
    for (int i = 0; i < n; ++i) {
      angles.push_back(360.0 * i / n);
      values.push_back(exact(angles.back() * kDeg));
    }
    const CylinderPressure p = CylinderPressure::from_table(angles, values);
    double error = 0.0;
    for (int j = 0; j < 3600; ++j) {
      const double a = (j + 0.5) * 0.1 * kDeg;
      error = std::max(error, std::abs(p.absolute_Pa(a) - exact(a)));
    }
    errors.push_back(error);
  }
  for (std::size_t k = 1; k < errors.size(); ++k) {
    const double order = std::log2(errors[k - 1] / errors[k]);
    EXPECT_GT(order, 1.9) << "refinement " << k << ": errors " << errors[k - 1] << " -> "
                          << errors[k];
  }
}

void expect_invalid_table(const std::vector<double>& angles, const std::vector<double>& values,
                          const std::string& fragment) {
  try {
    CylinderPressure::from_table(angles, values);
    FAIL() << "accepted a table that should fail with '" << fragment << "'";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find(fragment), std::string::npos) << error.what();
  }
}

TEST(CylinderPressureTable, ClosingEndpointIsDroppedOnlyIfItRepeatsTheFirst) {
  std::vector<double> angles = kAngles;
  std::vector<double> values = kValues;
  angles.push_back(360.0);
  values.push_back(kValues.front());
  const CylinderPressure closed = CylinderPressure::from_table(angles, values);
  const CylinderPressure open = CylinderPressure::from_table(kAngles, kValues);
  for (double a = 0.0; a < 7.0; a += 0.1)
    EXPECT_DOUBLE_EQ(closed.absolute_Pa(a), open.absolute_Pa(a));

  values.back() = kValues.front() * (1.0 + 1e-6);
  expect_invalid_table(angles, values, "closing point");
  angles.back() = 361.0;
  values.back() = kValues.front();
  expect_invalid_table(angles, values, "spans");
}

TEST(CylinderPressureTable, RejectsMalformedTables) {
  expect_invalid_table({0.0, 90.0}, {1e5, 2e5}, "at least 3");
  expect_invalid_table({0.0, 90.0, 90.0}, {1e5, 2e5, 3e5}, "does not increase");
  expect_invalid_table({0.0, 90.0, 80.0}, {1e5, 2e5, 3e5}, "does not increase");
  expect_invalid_table({0.0, 90.0, 180.0}, {1e5, 0.0, 3e5}, "pressure");
  expect_invalid_table({0.0, 90.0, 180.0}, {1e5, 2e5}, "pressures");
  expect_invalid_table({0.0, std::nan(""), 180.0}, {1e5, 2e5, 3e5}, "not finite");
  expect_invalid_table({0.0, 360.0, 400.0}, {1e5, 1e5, 3e5}, "spans");
}

struct CycleCase {
  double offset_m;
  double suction_drop_Pa;
  double discharge_over_Pa;
};

void PrintTo(const CycleCase& c, std::ostream* os) {
  *os << "{offset " << c.offset_m << " m, suction drop " << c.suction_drop_Pa
      << " Pa, discharge over-pressure " << c.discharge_over_Pa << " Pa}";
}

class IdealCycle : public ::testing::TestWithParam<CycleCase> {};

TEST_P(IdealCycle, FollowsTheIdealCompressorCycle) {
  SliderCrankOptions crank_options;
  crank_options.offset_m = GetParam().offset_m;
  const SliderCrank crank(crank_options);
  IdealCycleOptions o;
  o.suction_valve_drop_Pa = GetParam().suction_drop_Pa;
  o.discharge_valve_overpressure_Pa = GetParam().discharge_over_Pa;
  const double bore_area = kPi * 0.25 * 25.4e-3 * 25.4e-3;
  const CylinderPressure p = CylinderPressure::ideal_cycle(o, crank, bore_area);

  const double p_high = o.discharge_Pa + o.discharge_valve_overpressure_Pa;
  const double p_low = o.suction_Pa - o.suction_valve_drop_Pa;
  const double n = o.polytropic_exponent;
  EXPECT_DOUBLE_EQ(p.max_Pa(), p_high);
  EXPECT_DOUBLE_EQ(p.min_Pa(), p_low);

  // Volume from the kinematics (independent of the implementation's own lambda).
  const double stroke = crank.z_top_m() - crank.z_bottom_m();
  const double v_c = o.clearance_volume_fraction * bore_area * stroke;
  const double v_bdc = v_c + bore_area * stroke;
  const auto volume = [&](double a) {
    return v_c + bore_area * (crank.z_top_m() - crank.evaluate(a).z_m);
  };

  const double a_top = crank.alpha_top_rad();
  double a_bdc = crank.alpha_bottom_rad();
  if (a_bdc < a_top) a_bdc += 2.0 * kPi;
  EXPECT_NEAR(p.absolute_Pa(a_top), p_high, 1e-9 * p_high);
  EXPECT_NEAR(p.absolute_Pa(a_top + 2.0 * kPi), p_high, 1e-9 * p_high);
  EXPECT_NEAR(p.absolute_Pa(a_bdc), p_low, 1e-9 * p_low);

  // Linear interpolation between 0.1 deg knots: |p - p_exact| <= (da^2 / 8) |p''| with
  // p'' <= n (n + 1) p (V'/V)^2 and |V'/V| <= 3.5 /rad on the polytropic branches, so
  // <= 3.8e-7 * 2.31 * 12 ~ 1e-5 relative. Asserted: 3e-5 relative.
  constexpr double kInterpTol = 3e-5;
  int compression_points = 0;
  int expansion_points = 0;
  double previous = p.absolute_Pa(a_top);
  double max_jump = 0.0;
  const int samples = 36000;  // 0.01 deg
  for (int i = 1; i <= samples; ++i) {
    const double a = a_top + 2.0 * kPi * i / samples;
    const double value = p.absolute_Pa(a);
    max_jump = std::max(max_jump, std::abs(value - previous));
    previous = value;
    EXPECT_LE(value, p_high * (1.0 + 1e-12));
    EXPECT_GE(value, p_low * (1.0 - 1e-12));
    const double v = volume(a);
    if (a < a_bdc) {
      const double v_open = v_c * std::pow(p_high / p_low, 1.0 / n);
      if (v < 0.99 * v_open) {  // re-expansion: p V^n = p_high V_c^n
        EXPECT_NEAR(value * std::pow(v / v_c, n) / p_high, 1.0, kInterpTol) << a / kDeg;
        ++expansion_points;
      } else if (v > 1.01 * v_open) {  // suction
        EXPECT_NEAR(value, p_low, 1e-9 * p_low) << a / kDeg;
      }
    } else {
      const double v_open = v_bdc * std::pow(p_low / p_high, 1.0 / n);
      if (v > 1.01 * v_open) {  // compression: p V^n = p_low V_bdc^n
        EXPECT_NEAR(value * std::pow(v / v_bdc, n) / p_low, 1.0, kInterpTol) << a / kDeg;
        ++compression_points;
      } else if (v < 0.99 * v_open) {  // discharge
        EXPECT_NEAR(value, p_high, 1e-9 * p_high) << a / kDeg;
      }
    }
  }
  EXPECT_GT(compression_points, 10000);  // most of the upstroke
  EXPECT_GT(expansion_points, 1000);
  // Continuity: |dp/dalpha| <= n p |V'/V| ~ 1.1 * 8e5 * 3.5 Pa/rad, so one 0.01 deg step
  // moves p by < 600 Pa. A jump at a valve event (e.g. compression starting from the
  // wrong pressure) would be at least the valve drop or the cycle's pressure range.
  EXPECT_LT(max_jump, 600.0);
}

INSTANTIATE_TEST_SUITE_P(Cases, IdealCycle,
                         ::testing::Values(CycleCase{0.0, 0.0, 0.0}, CycleCase{2.7e-3, 0.0, 0.0},
                                           CycleCase{2.7e-3, 0.05e5, 0.4e5},
                                           CycleCase{-2.7e-3, 0.05e5, 0.4e5}));

void expect_invalid_cycle(const IdealCycleOptions& options, const std::string& field) {
  try {
    options.validate();
    FAIL() << "validate() accepted an invalid " << field;
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find(field), std::string::npos) << error.what();
  }
}

TEST(IdealCycleOptions, ValidationNamesTheField) {
  EXPECT_NO_THROW(IdealCycleOptions{}.validate());
  IdealCycleOptions o;
  o.suction_Pa = 0.0;
  expect_invalid_cycle(o, "suction_Pa");
  o = {};
  o.discharge_Pa = o.suction_Pa;
  expect_invalid_cycle(o, "discharge_Pa");
  o = {};
  o.polytropic_exponent = 0.9;
  expect_invalid_cycle(o, "polytropic_exponent");
  o = {};
  o.clearance_volume_fraction = 0.0;
  expect_invalid_cycle(o, "clearance_volume_fraction");
  o = {};
  o.suction_valve_drop_Pa = o.suction_Pa;
  expect_invalid_cycle(o, "suction_valve_drop_Pa");
  o = {};
  o.discharge_valve_overpressure_Pa = -1.0;
  expect_invalid_cycle(o, "discharge_valve_overpressure_Pa");
}

TEST(IdealCycleOptions, RejectsACycleWithoutSuction) {
  // 0.5 * (7.6 / 0.624)^(1 / 1.1) ~ 4.9 > 1.5: the clearance gas never falls to suction.
  IdealCycleOptions o;
  o.clearance_volume_fraction = 0.5;
  const SliderCrank crank{SliderCrankOptions{}};
  EXPECT_THROW(CylinderPressure::ideal_cycle(o, crank, 5e-4), std::invalid_argument);
  EXPECT_THROW(CylinderPressure::ideal_cycle(IdealCycleOptions{}, crank, 0.0),
               std::invalid_argument);
}

// The indicated work of the ideal cycle in closed form: -closed integral of p dV
// over re-expansion (p V^n = p_high V_c^n down to V_4), suction at p_low,
// compression (p V^n = p_low V_bdc^n up to V_2) and discharge at p_high.
double ideal_indicated_work_J(const IdealCycleOptions& o, double v_c, double v_bdc) {
  const double p_high = o.discharge_Pa + o.discharge_valve_overpressure_Pa;
  const double p_low = o.suction_Pa - o.suction_valve_drop_Pa;
  const double n = o.polytropic_exponent;
  const double v_4 = v_c * std::pow(p_high / p_low, 1.0 / n);
  const double v_2 = v_bdc * std::pow(p_low / p_high, 1.0 / n);
  const double expansion = (p_high * v_c - p_low * v_4) / (n - 1.0);
  const double suction = p_low * (v_bdc - v_4);
  const double compression = (p_low * v_bdc - p_high * v_2) / (n - 1.0);
  const double discharge = p_high * (v_c - v_2);
  return -(expansion + suction + compression + discharge);
}

TEST(IndicatedPower, IsTheClosedFormWorkOfTheIdealCycleAtSecondOrder) {
  const SliderCrank crank(SliderCrankOptions{});
  IdealCycleOptions o;
  o.suction_valve_drop_Pa = 0.05e5;
  o.discharge_valve_overpressure_Pa = 0.4e5;
  const double area = kPi * 0.25 * 25.4e-3 * 25.4e-3;
  const double omega = SliderCrankOptions{}.speed_rad_s;
  const CylinderPressure p = CylinderPressure::ideal_cycle(o, crank, area);
  const double stroke = crank.z_top_m() - crank.z_bottom_m();
  const double v_c = o.clearance_volume_fraction * area * stroke;
  const double exact = ideal_indicated_work_J(o, v_c, v_c + area * stroke) * omega / (2.0 * kPi);
  ASSERT_GT(exact, 0.0);
  // The default resolution: within the 1e-5 of the table's own interpolation.
  EXPECT_NEAR(indicated_power_W(p, crank, area, omega), exact, 1e-5 * exact);
  // At least second order: with the valve events' kinks falling anywhere in
  // an interval the error does not fall smoothly, but it stays below the
  // coarsest one's times (45 / intervals)^2 (with a factor 2 of margin) and
  // the coarsest one is not already tiny.
  const double coarsest = std::abs(indicated_power_W(p, crank, area, omega, 45) - exact);
  EXPECT_GT(coarsest, 1e-4 * exact);
  for (const int intervals : {90, 180, 360, 720}) {
    const double error = std::abs(indicated_power_W(p, crank, area, omega, intervals) - exact);
    const double ratio = 45.0 / intervals;
    std::printf("%5d intervals: error %.2e (coarsest x ratio^2: %.2e)\n", intervals, error / exact,
                coarsest * ratio * ratio / exact);
    EXPECT_LT(error, 2.0 * coarsest * ratio * ratio) << intervals << " intervals";
  }
}

TEST(IndicatedPower, IsZeroForAConstantPressureAndScalesWithSpeedAndArea) {
  const SliderCrank crank(SliderCrankOptions{});
  const CylinderPressure flat = CylinderPressure::from_table({0.0, 120.0, 240.0}, {5e5, 5e5, 5e5});
  const double area = 5e-4, omega = 300.0;
  // p A stroke omega / (2 pi): the scale of the work of one stroke.
  const double scale = 5e5 * area * (crank.z_top_m() - crank.z_bottom_m()) * omega / (2.0 * kPi);
  EXPECT_LT(std::abs(indicated_power_W(flat, crank, area, omega)), 1e-13 * scale);

  const CylinderPressure p = CylinderPressure::ideal_cycle(IdealCycleOptions{}, crank, area);
  const double base = indicated_power_W(p, crank, area, omega);
  EXPECT_NEAR(indicated_power_W(p, crank, area, 2.0 * omega), 2.0 * base, 1e-12 * base);
  EXPECT_NEAR(indicated_power_W(p, crank, 3.0 * area, omega), 3.0 * base, 1e-12 * base);
  EXPECT_THROW((void)indicated_power_W(p, crank, area, omega, 2), std::invalid_argument);
}

}  // namespace
}  // namespace pistonopt
