#include "model/cylinder_pressure.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace pistonopt {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kPaPerBar = 1.0e5;

// A table may be closed by repeating its first point at a0 + 360 deg: the angle must match
// to kEndpointAngleTolDeg and the pressure to kEndpointRelTol (relative).
constexpr double kEndpointAngleTolDeg = 1e-9;
constexpr double kEndpointRelTol = 1e-9;

// Knot spacing of the ideal-cycle table [deg]; the valve events are added as knots.
constexpr double kIdealCycleStepDeg = 0.1;

std::string format_double(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

[[noreturn]] void throw_ideal_field(const char* field, double value, const std::string& allowed) {
  throw std::invalid_argument("IdealCycleOptions." + std::string(field) + " = " +
                              format_double(value) + " is invalid: must be " + allowed);
}

bool is_closing_endpoint(double a0_deg, double p0, double a_deg, double p) {
  return std::abs(a_deg - (a0_deg + 360.0)) <= kEndpointAngleTolDeg &&
         std::abs(p - p0) <= kEndpointRelTol * std::abs(p0);
}

// Periodic wrap of alpha into [a0, a0 + 2 pi).
double wrap_from(double alpha_rad, double a0_rad) {
  double u = std::fmod(alpha_rad - a0_rad, kTwoPi);
  if (u < 0.0) u += kTwoPi;
  if (u >= kTwoPi) u = 0.0;
  return a0_rad + u;
}

std::string_view trim(std::string_view text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t\r\n");
  return text.substr(first, last - first + 1);
}

std::optional<double> parse_double(std::string_view field) {
  field = trim(field);
  if (field.empty()) return std::nullopt;
  if (field.front() == '+') field.remove_prefix(1);  // from_chars rejects a leading '+'
  double value = 0.0;
  const auto [end, error] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (error != std::errc() || end != field.data() + field.size()) return std::nullopt;
  return value;
}

// Fields separated by commas, or by blanks when the line has no comma.
std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  if (line.find(',') != std::string_view::npos) {
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = line.find(',', start);
      fields.push_back(trim(line.substr(start, comma - start)));
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
  } else {
    std::size_t pos = 0;
    while (pos < line.size()) {
      const std::size_t begin = line.find_first_not_of(" \t", pos);
      if (begin == std::string_view::npos) break;
      const std::size_t end = std::min(line.find_first_of(" \t", begin), line.size());
      fields.push_back(line.substr(begin, end - begin));
      pos = end;
    }
  }
  return fields;
}

// Slopes of the periodic monotone piecewise cubic: zero at local extrema, otherwise the
// weighted harmonic mean of the adjacent secants (Fritsch & Butland 1984, as in Moler's
// pchip), which satisfies the monotonicity conditions of Fritsch & Carlson (1980) "Monotone
// piecewise cubic interpolation", SIAM J. Numer. Anal. 17:238-246.
std::vector<double> periodic_monotone_slopes(const std::vector<double>& x,
                                             const std::vector<double>& y) {
  const std::size_t n = x.size();
  std::vector<double> h(n), d(n), m(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t next = (k + 1) % n;
    h[k] = (k + 1 < n ? x[k + 1] : x[0] + kTwoPi) - x[k];
    d[k] = (y[next] - y[k]) / h[k];
  }
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t prev = (k + n - 1) % n;
    if (d[prev] * d[k] <= 0.0) {
      m[k] = 0.0;
    } else {
      const double w1 = 2.0 * h[k] + h[prev];
      const double w2 = h[k] + 2.0 * h[prev];
      m[k] = (w1 + w2) / (w1 / d[prev] + w2 / d[k]);
    }
  }
  return m;
}

}  // namespace

void IdealCycleOptions::validate() const {
  if (!std::isfinite(suction_Pa) || !(suction_Pa > 0.0)) {
    throw_ideal_field("suction_Pa", suction_Pa, "finite and > 0");
  }
  if (!std::isfinite(discharge_Pa) || !(discharge_Pa > suction_Pa)) {
    throw_ideal_field("discharge_Pa", discharge_Pa,
                      "finite and > suction_Pa = " + format_double(suction_Pa));
  }
  // Between isothermal (n = 1) and the isentropic exponent of a monatomic gas (5/3).
  if (!std::isfinite(polytropic_exponent) || !(polytropic_exponent >= 1.0) ||
      !(polytropic_exponent <= 5.0 / 3.0)) {
    throw_ideal_field("polytropic_exponent", polytropic_exponent, "in [1, 5/3]");
  }
  if (!std::isfinite(clearance_volume_fraction) || !(clearance_volume_fraction > 0.0) ||
      !(clearance_volume_fraction < 1.0)) {
    throw_ideal_field("clearance_volume_fraction", clearance_volume_fraction, "in (0, 1)");
  }
  if (!std::isfinite(suction_valve_drop_Pa) || !(suction_valve_drop_Pa >= 0.0) ||
      !(suction_valve_drop_Pa < suction_Pa)) {
    throw_ideal_field("suction_valve_drop_Pa", suction_valve_drop_Pa,
                      "finite, >= 0 and < suction_Pa = " + format_double(suction_Pa));
  }
  if (!std::isfinite(discharge_valve_overpressure_Pa) ||
      !(discharge_valve_overpressure_Pa >= 0.0)) {
    throw_ideal_field("discharge_valve_overpressure_Pa", discharge_valve_overpressure_Pa,
                      "finite and >= 0");
  }
}

CylinderPressure CylinderPressure::from_table(const std::vector<double>& angle_deg,
                                              const std::vector<double>& pressure_Pa,
                                              PressureInterpolation interpolation) {
  if (angle_deg.size() != pressure_Pa.size()) {
    throw std::invalid_argument("cylinder pressure table: " + std::to_string(angle_deg.size()) +
                                " angles but " + std::to_string(pressure_Pa.size()) + " pressures");
  }
  std::size_t n = angle_deg.size();
  for (std::size_t i = 0; i < n; ++i) {
    const std::string where = "cylinder pressure table point " + std::to_string(i) + ": ";
    if (!std::isfinite(angle_deg[i])) {
      throw std::invalid_argument(where + "angle " + format_double(angle_deg[i]) +
                                  " deg is not finite");
    }
    if (!std::isfinite(pressure_Pa[i]) || !(pressure_Pa[i] > 0.0)) {
      throw std::invalid_argument(where + "pressure " + format_double(pressure_Pa[i]) +
                                  " Pa must be finite and > 0 (absolute)");
    }
    if (i > 0 && !(angle_deg[i] > angle_deg[i - 1])) {
      throw std::invalid_argument(where + "angle " + format_double(angle_deg[i]) +
                                  " deg does not increase (previous " +
                                  format_double(angle_deg[i - 1]) + " deg)");
    }
  }
  if (n >= 2 && angle_deg[n - 1] - angle_deg[0] >= 360.0 - kEndpointAngleTolDeg) {
    if (is_closing_endpoint(angle_deg[0], pressure_Pa[0], angle_deg[n - 1], pressure_Pa[n - 1])) {
      --n;  // periodic duplicate of the first point
    } else {
      throw std::invalid_argument(
          "cylinder pressure table spans " + format_double(angle_deg[n - 1] - angle_deg[0]) +
          " deg >= 360 deg; only a closing point at first angle + 360 deg with the first "
          "pressure is allowed");
    }
  }
  if (n < 3) {
    throw std::invalid_argument("cylinder pressure table has " + std::to_string(n) +
                                " distinct points; at least 3 are needed");
  }

  CylinderPressure table;
  table.interpolation_ = interpolation;
  table.angle_rad_.resize(n);
  table.value_Pa_.assign(pressure_Pa.begin(), pressure_Pa.begin() + static_cast<std::ptrdiff_t>(n));
  for (std::size_t i = 0; i < n; ++i) table.angle_rad_[i] = angle_deg[i] * kDegToRad;
  if (interpolation == PressureInterpolation::monotone_cubic) {
    table.slope_ = periodic_monotone_slopes(table.angle_rad_, table.value_Pa_);
  }
  return table;
}

CylinderPressure CylinderPressure::from_csv(const std::string& path,
                                            PressureInterpolation interpolation) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open cylinder pressure table '" + path + "'");

  std::vector<double> angles;
  std::vector<double> pressures;
  bool header_seen = false;
  bool closed = false;  // the closing point a0 + 360 deg has been read
  std::size_t closing_line = 0;
  std::size_t line_number = 0;
  std::string line;
  while (std::getline(in, line)) {
    ++line_number;
    const auto fail = [&](const std::string& problem) {
      throw std::runtime_error(path + ":" + std::to_string(line_number) + ": " + problem);
    };
    const std::string_view text = trim(line);
    if (text.empty() || text.front() == '#') continue;

    const std::vector<std::string_view> fields = split_fields(text);
    if (fields.size() != 2) {
      fail("expected 2 columns (crank angle [deg], absolute pressure [bar]), found " +
           std::to_string(fields.size()) + " in '" + std::string(text) + "'");
    }
    const std::optional<double> angle = parse_double(fields[0]);
    const std::optional<double> bar = parse_double(fields[1]);
    if (!angle && !bar && !header_seen && angles.empty()) {
      header_seen = true;  // the one optional header line
      continue;
    }
    if (!angle) fail("non-numeric crank angle '" + std::string(fields[0]) + "'");
    if (!bar) fail("non-numeric pressure '" + std::string(fields[1]) + "'");
    if (!std::isfinite(*angle)) fail("crank angle " + std::string(fields[0]) + " is not finite");
    if (!std::isfinite(*bar) || !(*bar > 0.0)) {
      fail("non-positive or non-finite absolute pressure " + std::string(fields[1]) + " bar");
    }
    if (closed) {
      fail("data after the closing point (first angle + 360 deg) on line " +
           std::to_string(closing_line));
    }
    if (!angles.empty() && !(*angle > angles.back())) {
      fail("crank angle " + format_double(*angle) + " deg does not increase (previous " +
           format_double(angles.back()) + " deg)");
    }
    const double p_Pa = *bar * kPaPerBar;
    if (!angles.empty() && *angle - angles.front() >= 360.0 - kEndpointAngleTolDeg) {
      if (is_closing_endpoint(angles.front(), pressures.front(), *angle, p_Pa)) {
        closed = true;
        closing_line = line_number;
        continue;  // periodic duplicate of the first point: dropped
      }
      fail("crank angle " + format_double(*angle) + " deg makes the table span >= 360 deg; " +
           "only a closing point at " + format_double(angles.front() + 360.0) +
           " deg repeating the first pressure is allowed");
    }
    angles.push_back(*angle);
    pressures.push_back(p_Pa);
  }
  if (in.bad()) throw std::runtime_error(path + ": read error");
  if (angles.size() < 3) {
    throw std::runtime_error(path + ": " + std::to_string(angles.size()) +
                             " distinct data points, at least 3 are needed");
  }
  try {
    return from_table(angles, pressures, interpolation);
  } catch (const std::invalid_argument& error) {
    throw std::runtime_error(path + ": " + error.what());
  }
}

CylinderPressure CylinderPressure::ideal_cycle(const IdealCycleOptions& options,
                                               const SliderCrank& kinematics, double bore_area_m2) {
  options.validate();
  if (!std::isfinite(bore_area_m2) || !(bore_area_m2 > 0.0)) {
    throw std::invalid_argument("ideal cycle: bore_area_m2 = " + format_double(bore_area_m2) +
                                " is invalid: must be finite and > 0");
  }
  const double n_poly = options.polytropic_exponent;
  const double p_high = options.discharge_Pa + options.discharge_valve_overpressure_Pa;
  const double p_low = options.suction_Pa - options.suction_valve_drop_Pa;

  const double z_top = kinematics.z_top_m();
  const double stroke = z_top - kinematics.z_bottom_m();
  const double v_clear = options.clearance_volume_fraction * bore_area_m2 * stroke;
  const double v_bdc = v_clear + bore_area_m2 * stroke;
  const auto volume = [&](double alpha) {
    const double v = v_clear + bore_area_m2 * (z_top - kinematics.evaluate(alpha).z_m);
    return std::clamp(v, v_clear, v_bdc);  // rounding near the dead centres
  };

  // Volumes at which the suction valve opens (end of re-expansion) and the discharge valve
  // opens (end of compression).
  const double v_suction_open = v_clear * std::pow(p_high / p_low, 1.0 / n_poly);
  const double v_discharge_open = v_bdc * std::pow(p_low / p_high, 1.0 / n_poly);
  if (!(v_suction_open < v_bdc)) {
    throw std::invalid_argument(
        "ideal cycle: the clearance volume re-expands past bottom dead centre (no suction); "
        "reduce IdealCycleOptions.clearance_volume_fraction = " +
        format_double(options.clearance_volume_fraction) +
        " or the pressure ratio discharge_Pa / suction_Pa");
  }

  const double a_top = kinematics.alpha_top_rad();
  double a_bdc = kinematics.alpha_bottom_rad();
  if (a_bdc <= a_top) a_bdc += kTwoPi;
  const double a_end = a_top + kTwoPi;

  // The volume is monotone between the dead centres; find V(alpha) = target by bisection.
  const auto solve_volume = [&](double lo, double hi, double target) {
    const bool increasing = volume(hi) > volume(lo);
    for (int it = 0; it < 200 && hi - lo > 1e-15 * a_end; ++it) {
      const double mid = 0.5 * (lo + hi);
      if ((volume(mid) < target) == increasing) {
        lo = mid;
      } else {
        hi = mid;
      }
    }
    return 0.5 * (lo + hi);
  };
  const double a_suction_open = solve_volume(a_top, a_bdc, v_suction_open);
  const double a_discharge_open = solve_volume(a_bdc, a_end, v_discharge_open);

  const auto pressure = [&](double alpha) {
    const double v = volume(alpha);
    if (alpha <= a_bdc) {  // expansion stroke
      return v < v_suction_open ? p_high * std::pow(v_clear / v, n_poly) : p_low;
    }
    return v > v_discharge_open ? p_low * std::pow(v_bdc / v, n_poly) : p_high;
  };

  std::vector<double> knots;
  const auto add_segment = [&](double from, double to) {
    const auto steps =
        static_cast<std::size_t>(std::ceil((to - from) / (kIdealCycleStepDeg * kDegToRad)));
    for (std::size_t i = 0; i < steps; ++i) {
      knots.push_back(from + (to - from) * static_cast<double>(i) / static_cast<double>(steps));
    }
  };
  add_segment(a_top, a_bdc);
  add_segment(a_bdc, a_end);
  knots.push_back(a_suction_open);
  knots.push_back(a_discharge_open);
  std::sort(knots.begin(), knots.end());
  knots.erase(std::unique(knots.begin(), knots.end(),
                          [](double a, double b) { return std::abs(b - a) < 1e-9; }),
              knots.end());

  CylinderPressure cycle;
  cycle.interpolation_ = PressureInterpolation::linear;  // the cycle has kinks
  cycle.angle_rad_ = std::move(knots);
  cycle.value_Pa_.reserve(cycle.angle_rad_.size());
  for (const double alpha : cycle.angle_rad_) cycle.value_Pa_.push_back(pressure(alpha));
  return cycle;
}

double CylinderPressure::absolute_Pa(double alpha_rad) const {
  const std::size_t n = angle_rad_.size();
  if (n == 0) throw std::logic_error("CylinderPressure::absolute_Pa on an empty table");
  const double t = wrap_from(alpha_rad, angle_rad_.front());
  const auto upper = std::upper_bound(angle_rad_.begin(), angle_rad_.end(), t);
  const std::size_t k = static_cast<std::size_t>(upper - angle_rad_.begin()) - 1;
  const std::size_t next = k + 1 < n ? k + 1 : 0;
  const double x0 = angle_rad_[k];
  const double h = (k + 1 < n ? angle_rad_[k + 1] : angle_rad_.front() + kTwoPi) - x0;
  const double y0 = value_Pa_[k];
  const double y1 = value_Pa_[next];
  const double u = std::clamp((t - x0) / h, 0.0, 1.0);
  if (interpolation_ == PressureInterpolation::linear) return y0 + u * (y1 - y0);

  // Cubic Hermite basis on [x0, x0 + h].
  const double u2 = u * u;
  const double u3 = u2 * u;
  const double h00 = 2.0 * u3 - 3.0 * u2 + 1.0;
  const double h10 = u3 - 2.0 * u2 + u;
  const double h01 = -2.0 * u3 + 3.0 * u2;
  const double h11 = u3 - u2;
  return h00 * y0 + h10 * h * slope_[k] + h01 * y1 + h11 * h * slope_[next];
}

double CylinderPressure::max_Pa() const {
  // Both interpolants stay within the values of the knots they join.
  if (value_Pa_.empty()) throw std::logic_error("CylinderPressure::max_Pa on an empty table");
  return *std::max_element(value_Pa_.begin(), value_Pa_.end());
}

double CylinderPressure::min_Pa() const {
  if (value_Pa_.empty()) throw std::logic_error("CylinderPressure::min_Pa on an empty table");
  return *std::min_element(value_Pa_.begin(), value_Pa_.end());
}

}  // namespace pistonopt
