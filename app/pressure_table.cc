#include "app/pressure_table.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "model/cylinder_pressure.h"
#include "model/number_format.h"

namespace pistonopt {
namespace {

constexpr double kPaPerBar = 1.0e5;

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

}  // namespace

PressureSamples read_pressure_table(const std::string& path) {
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
      fail("crank angle " + shortest(*angle) + " deg does not increase (previous " +
           shortest(angles.back()) + " deg)");
    }
    const double p_Pa = *bar * kPaPerBar;
    if (!angles.empty() && reaches_full_cycle(angles.front(), *angle)) {
      if (is_closing_point(angles.front(), pressures.front(), *angle, p_Pa)) {
        closed = true;
        closing_line = line_number;
        continue;  // periodic duplicate of the first point: dropped
      }
      fail("crank angle " + shortest(*angle) + " deg makes the table span >= 360 deg; " +
           "only a closing point at " + shortest(angles.front() + 360.0) +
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
    (void)CylinderPressure::from_table(angles, pressures);
  } catch (const std::invalid_argument& error) {
    throw std::runtime_error(path + ": " + error.what());
  }
  return {std::move(angles), std::move(pressures)};
}

}  // namespace pistonopt
