#include "app/config.h"

#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <sstream>
#include <string_view>
#include <utility>

#include "model/cylinder_pressure.h"
#include "model/kinematics.h"
#include "app/text_file.h"
#include "model/number_format.h"

namespace pistonopt {
namespace {

namespace fs = std::filesystem;

constexpr double kMm = 1e-3;                          // mm -> m
constexpr double kUm = 1e-6;                          // um -> m
constexpr double kBar = 1e5;                          // bar -> Pa
constexpr double kDeg = std::numbers::pi / 180.0;     // deg -> rad
constexpr double kRpm = 2.0 * std::numbers::pi / 60;  // rpm -> rad/s

constexpr const char* kAlways = "always";

// A pressure table must cover the whole cycle: no gap between neighbouring
// points (the last point to the first + 360 deg included) wider than this.
constexpr double kMaxTableGapDeg = 90.0;

// The widest gap between the crank angles of a pressure table that
// CylinderPressure::from_csv has accepted (so every data line is "angle,
// pressure" or "angle pressure", angles increasing), as "from X to Y deg" if
// it exceeds kMaxTableGapDeg, else empty.
std::string pressure_table_gap(const fs::path& path) {
  std::ifstream in(path);
  std::vector<double> angles;
  std::string line;
  while (std::getline(in, line)) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const auto comma = line.find(',', first);
    const auto end = comma != std::string::npos ? comma : line.find_first_of(" \t\r", first);
    std::string field = line.substr(first, end == std::string::npos ? end : end - first);
    while (!field.empty() && (field.back() == ' ' || field.back() == '\t')) field.pop_back();
    if (!field.empty() && field.front() == '+') field.erase(0, 1);
    double angle = 0.0;
    const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), angle);
    if (ec != std::errc() || ptr != field.data() + field.size()) continue;  // the header line
    angles.push_back(angle);
  }
  if (angles.empty()) return {};
  double widest = angles.front() + 360.0 - angles.back();
  double from = angles.back();
  for (std::size_t i = 1; i < angles.size(); ++i) {
    if (angles[i] - angles[i - 1] > widest) {
      widest = angles[i] - angles[i - 1];
      from = angles[i - 1];
    }
  }
  if (!(widest > kMaxTableGapDeg)) return {};
  char text[160];
  std::snprintf(text, sizeof text, "no point from %.10g to %.10g deg (%.10g deg)", from,
                from + widest, widest);
  return text;
}

const std::vector<ConfigKeyInfo> kKeys = {
    {"piston.diameter_mm", ConfigValueType::real, kAlways, "piston diameter 2R [mm], > 0"},
    {"piston.length_mm", ConfigValueType::real, kAlways, "piston axial length L [mm], > 0"},
    {"piston.mass_kg", ConfigValueType::real, kAlways, "piston mass [kg], > 0"},
    {"piston.inertia_kg_m2", ConfigValueType::real, "",
     "moment of inertia about a transverse axis through the centre of mass [kg m^2], > 0; "
     "default m (3R^2 + L^2) / 12 (solid cylinder)"},
    {"piston.cm_from_skirt_mm", ConfigValueType::real, kAlways,
     "centre of mass from the skirt end [mm], in (0, L)"},
    {"piston.wristpin_from_skirt_mm", ConfigValueType::real, kAlways,
     "wristpin axis from the skirt end [mm], in (0, L)"},
    {"piston.clearance_um", ConfigValueType::real, kAlways, "radial clearance c [um], > 0 and < R"},
    {"groove.enabled", ConfigValueType::boolean, "", "the piston has an oil groove"},
    {"groove.edge_from_skirt_mm", ConfigValueType::real, "when groove.enabled = true",
     "skirt-side edge of the groove from the skirt end [mm], > 0"},
    {"groove.width_mm", ConfigValueType::real, "when groove.enabled = true",
     "groove width [mm], > 0, edge + width < L"},
    {"groove.depth_mm", ConfigValueType::real, "", "groove depth (for its shear only) [mm], > 0"},
    {"crank.speed_rpm", ConfigValueType::real, kAlways, "crank speed [rpm], > 0"},
    {"crank.radius_mm", ConfigValueType::real, kAlways, "crank radius r [mm], > 0"},
    {"crank.rod_length_mm", ConfigValueType::real, kAlways,
     "connecting-rod length l [mm], > r + |s|"},
    {"crank.offset_mm", ConfigValueType::real, kAlways,
     "offset s of the cylinder axis from the crank centre [mm]"},
    {"crank.rod_mass_kg", ConfigValueType::real, kAlways, "connecting-rod mass [kg], >= 0"},
    {"crank.rod_cm_from_big_end_mm", ConfigValueType::real, "",
     "rod centre of mass from the big end [mm], in [0, l]; default l / 3"},
    {"lubricant.viscosity_Pa_s", ConfigValueType::real, kAlways, "dynamic viscosity [Pa s], > 0"},
    {"surface.roughness_um", ConfigValueType::real, "", "combined rms roughness sigma [um], > 0"},
    {"surface.piston_roughness_um", ConfigValueType::real, "",
     "rms roughness of the piston [um], >= 0; give it with surface.bore_roughness_um: then "
     "sigma = sqrt(piston^2 + bore^2) (surface.roughness_um, if also given, must agree); "
     "without both, sigma is split equally"},
    {"surface.bore_roughness_um", ConfigValueType::real, "",
     "rms roughness of the bore [um], >= 0 (see surface.piston_roughness_um)"},
    {"surface.pattern_ratio", ConfigValueType::real, "",
     "Peklenik surface-pattern ratio gamma [-], in [1/9, 9]"},
    {"surface.composite_modulus_Pa", ConfigValueType::real, "",
     "composite elastic modulus E' [Pa], > 0"},
    {"surface.sigma_eta_beta", ConfigValueType::real, "",
     "Greenwood-Tripp roughness parameter sigma eta beta [-], > 0"},
    {"surface.sigma_over_beta", ConfigValueType::real, "",
     "asperity rms height over tip radius sigma / beta [-], > 0"},
    {"surface.boundary_friction", ConfigValueType::real, "",
     "boundary friction coefficient f [-], >= 0"},
    {"surface.wear_coefficient", ConfigValueType::real, "", "Archard wear coefficient k [-], >= 0"},
    {"surface.hardness_Pa", ConfigValueType::real, "", "hardness of the softer surface [Pa], > 0"},
    {"model.reynolds", ConfigValueType::string, "",
     "\"standard\" | \"average\" (Patir-Cheng average flow model)"},
    {"model.cavitation", ConfigValueType::string, "", "\"reynolds\" | \"half_sommerfeld\""},
    {"model.patches", ConfigValueType::string, "", "\"double\" | \"single\""},
    {"model.patch_half_angle_deg", ConfigValueType::real, "",
     "half angle theta_p of each double patch [deg], in (0, 90]"},
    {"model.patch_edge", ConfigValueType::string, "",
     "pressure on the double-patch edges: \"linear\" | \"ambient\""},
    {"model.poiseuille_shear", ConfigValueType::boolean, "",
     "include the Poiseuille part -phi_fp (h/2) dp/dxi of the shear on the piston (default "
     "false: Couette shear only)"},
    {"model.inertia", ConfigValueType::boolean, "",
     "piston inertia in the equations of motion (false: quasi-static)"},
    {"numerics.grid", ConfigValueType::string, "",
     "grid preset: \"custom\" (default: axial_nodes x circumferential_nodes) | \"thesis\" "
     "(17 x 11, the published mesh; do not combine with the node keys)"},
    {"numerics.axial_nodes", ConfigValueType::integer, "",
     "nodes along the whole piston length, groove edges included, in [3, 2001]"},
    {"numerics.circumferential_nodes", ConfigValueType::integer, "",
     "nodes per patch (half domain), in [3, 2001]"},
    {"numerics.skirt_land_intervals", ConfigValueType::integer, "",
     "axial intervals on the skirt land; 0: proportional to the land lengths (an optimiser "
     "fixes it so that no node switches land); in [0, axial_nodes - 3] with a groove"},
    {"numerics.step_deg", ConfigValueType::real, "",
     "crank-angle step [deg], in (0, 10], divides 360"},
    {"numerics.periodic_tolerance", ConfigValueType::real, "",
     "periodic residual max(|dx|/c, |dphi| L/c) to reach [-], > 0"},
    {"numerics.max_cycles", ConfigValueType::integer, "", "cycle budget, >= 1"},
    {"numerics.max_shooting_iterations", ConfigValueType::integer, "",
     "Newton iterations on the periodicity map, >= 0"},
    {"numerics.coarse_start_factor", ConfigValueType::integer, "",
     "two-level start: coarse step = this x step_deg (used when <= 2 deg and it divides the "
     "cycle; a cold start begins at twice that while <= 4 deg), in [1, 8]; 1 = off"},
    {"numerics.film_floor_fraction", ConfigValueType::real, "",
     "smooth floor of the film in Reynolds and shear, as a fraction of c [-], in (0, 0.5]"},
    {"numerics.linear_solver", ConfigValueType::string, "",
     "Reynolds system: \"banded_ldlt\" (default) | \"simplicial_ldlt\""},
    {"numerics.integrator", ConfigValueType::string, "",
     "secondary dynamics: \"bdf2\" (default) | \"backward_euler\""},
    {"numerics.jacobian", ConfigValueType::string, "",
     "film Jacobians: \"analytic\" (default) | \"finite_difference\""},
    {"numerics.periodic_method", ConfigValueType::string, "",
     "route to the periodic state: \"shooting\" (default, propagated monodromy) | "
     "\"shooting_fd_monodromy\" | \"plain\" (cycle repetition)"},
    {"numerics.accept_small_newton_update", ConfigValueType::boolean, "",
     "accept a crank step's first Newton update without another film evaluation when it is "
     "provably small (default true)"},
    {"pressure.shell_bar", ConfigValueType::real, kAlways,
     "shell (= suction) pressure, absolute [bar], > 0"},
    {"pressure.source", ConfigValueType::string, "", "\"ideal\" | \"table\""},
    {"pressure.table", ConfigValueType::string, "when pressure.source = \"table\"",
     "CSV (crank angle deg, absolute pressure bar), relative to the config file"},
    {"pressure.interpolation", ConfigValueType::string, "",
     "table interpolation: \"monotone_cubic\" | \"linear\""},
    {"pressure.discharge_bar", ConfigValueType::real, "when pressure.source = \"ideal\"",
     "ideal cycle: discharge pressure, absolute [bar], > shell_bar"},
    {"pressure.polytropic_exponent", ConfigValueType::real, "",
     "ideal cycle: polytropic exponent n [-], in [1, 5/3]"},
    {"pressure.clearance_volume_fraction", ConfigValueType::real, "",
     "ideal cycle: clearance volume / swept volume [-], in (0, 1)"},
    {"pressure.suction_valve_drop_bar", ConfigValueType::real, "",
     "ideal cycle: pressure drop while the suction valve is open [bar], in [0, shell_bar)"},
    {"pressure.discharge_valve_overpressure_bar", ConfigValueType::real, "",
     "ideal cycle: over-pressure while the discharge valve is open [bar], >= 0"},
};

const ConfigKeyInfo* find_key(std::string_view key) {
  for (const auto& info : kKeys) {
    if (key == info.key) return &info;
  }
  return nullptr;
}

bool known_section(std::string_view section) {
  for (const auto& info : kKeys) {
    const std::string_view key = info.key;
    if (key.substr(0, key.find('.')) == section) return true;
  }
  return false;
}

std::vector<std::string> all_key_names() {
  std::vector<std::string> names;
  for (const auto& info : kKeys) names.emplace_back(info.key);
  return names;
}

std::vector<std::string> all_section_names() {
  std::vector<std::string> names;
  for (const auto& info : kKeys) {
    const std::string_view key = info.key;
    std::string section(key.substr(0, key.find('.')));
    if (std::find(names.begin(), names.end(), section) == names.end()) names.push_back(section);
  }
  return names;
}

const char* type_name(ConfigValueType type) {
  switch (type) {
    case ConfigValueType::real:
      return "float";
    case ConfigValueType::integer:
      return "integer";
    case ConfigValueType::boolean:
      return "boolean";
    case ConfigValueType::string:
      return "string";
  }
  return "?";
}

const char* type_name(toml::node_type type) {
  switch (type) {
    case toml::node_type::none:
      return "nothing";
    case toml::node_type::table:
      return "table";
    case toml::node_type::array:
      return "array";
    case toml::node_type::string:
      return "string";
    case toml::node_type::integer:
      return "integer";
    case toml::node_type::floating_point:
      return "float";
    case toml::node_type::boolean:
      return "boolean";
    case toml::node_type::date:
      return "date";
    case toml::node_type::time:
      return "time";
    case toml::node_type::date_time:
      return "date-time";
  }
  return "?";
}

// One value as given in the file or by --set, before its type is checked.
struct RawValue {
  toml::node_type type = toml::node_type::none;
  double real = 0.0;
  std::int64_t integer = 0;
  bool boolean = false;
  std::string text;
  std::string origin;  // "file.toml:12" or "--set KEY=VALUE"
  bool from_override = false;
};

RawValue raw_value(const toml::node& node) {
  RawValue value;
  value.type = node.type();
  if (auto v = node.as_floating_point()) value.real = v->get();
  if (auto v = node.as_integer()) value.integer = v->get();
  if (auto v = node.as_boolean()) value.boolean = v->get();
  if (auto v = node.as_string()) value.text = v->get();
  return value;
}

std::string describe(const RawValue& value) {
  switch (value.type) {
    case toml::node_type::floating_point:
      return shortest(value.real);
    case toml::node_type::integer:
      return std::to_string(value.integer);
    case toml::node_type::boolean:
      return value.boolean ? "true" : "false";
    case toml::node_type::string:
      return "\"" + value.text + "\"";
    default:
      return std::string("<") + type_name(value.type) + ">";
  }
}

std::string origin_of(const std::string& source, const toml::node& node) {
  const auto line = node.source().begin.line;
  if (line == 0) return source;
  return source + ":" + std::to_string(line);
}

using ValueMap = std::map<std::string, RawValue>;

void flatten(const toml::table& root, const std::string& source, ValueMap& values) {
  for (auto&& [name, node] : root) {
    const std::string section(name.str());
    const std::string where = origin_of(source, node);
    if (!known_section(section)) {
      if (node.is_table()) {
        throw ConfigError(
            where + ": unknown table [" + section + "]" + suggestion(section, all_section_names()),
            section);
      }
      throw ConfigError(where + ": unknown key " + section + suggestion(section, all_key_names()) +
                            " (every key belongs to a table such as [piston])",
                        section);
    }
    const toml::table* table = node.as_table();
    if (table == nullptr) {
      throw ConfigError(where + ": " + section + " must be a table ([" + section + "]), got " +
                            type_name(node.type()),
                        section);
    }
    for (auto&& [key, value] : *table) {
      const std::string full = section + "." + std::string(key.str());
      const std::string value_where = origin_of(source, value);
      if (find_key(full) == nullptr) {
        throw ConfigError(value_where + ": unknown key " + full + suggestion(full, all_key_names()),
                          full);
      }
      RawValue raw = raw_value(value);
      raw.origin = value_where;
      values[full] = std::move(raw);
    }
  }
}

void apply_override(const std::string& assignment, ValueMap& values) {
  const auto equals = assignment.find('=');
  if (equals == std::string::npos) {
    throw ConfigError("--set " + assignment + ": expected KEY=VALUE");
  }
  const std::string key = trim_text(std::string_view(assignment).substr(0, equals));
  const std::string text = trim_text(std::string_view(assignment).substr(equals + 1));
  if (find_key(key) == nullptr) {
    throw ConfigError(
        "--set " + assignment + ": unknown key " + key + suggestion(key, all_key_names()), key);
  }
  RawValue value;
  bool parsed = false;
  try {
    const toml::table table = toml::parse("x = " + text);
    if (table.size() == 1 && table.contains("x")) {
      value = raw_value(*table.get("x"));
      parsed = true;
    }
  } catch (const toml::parse_error&) {
    // Not a TOML value: a bare word, taken as a string.
  }
  if (!parsed) {
    value = RawValue{};
    value.type = toml::node_type::string;
    value.text = text;
  }
  value.origin = "--set " + assignment;
  value.from_override = true;
  values[key] = std::move(value);
}

// Typed, range-checked access to the flattened values.
class Reader {
 public:
  Reader(ValueMap values, std::string source)
      : values_(std::move(values)), source_(std::move(source)) {
    for (auto& [key, value] : values_) check_type(key, value);
  }

  std::optional<double> real(const std::string& key) const {
    const RawValue* v = find(key);
    if (v == nullptr) return std::nullopt;
    return v->real;
  }
  std::optional<std::int64_t> integer(const std::string& key) const {
    const RawValue* v = find(key);
    if (v == nullptr) return std::nullopt;
    return v->integer;
  }
  std::optional<bool> boolean(const std::string& key) const {
    const RawValue* v = find(key);
    if (v == nullptr) return std::nullopt;
    return v->boolean;
  }
  std::optional<std::string> text(const std::string& key) const {
    const RawValue* v = find(key);
    if (v == nullptr) return std::nullopt;
    return v->text;
  }
  bool from_override(const std::string& key) const {
    const RawValue* v = find(key);
    return v != nullptr && v->from_override;
  }

  double required_real(const std::string& key, const std::string& condition = {}) const {
    const auto v = real(key);
    if (!v) missing(key, condition);
    return *v;
  }
  std::string required_string(const std::string& key, const std::string& condition = {}) const {
    const auto v = text(key);
    if (!v) missing(key, condition);
    return *v;
  }

  template <typename Enum>
  std::optional<Enum> choice(const std::string& key,
                             std::initializer_list<std::pair<const char*, Enum>> options) const {
    const auto v = text(key);
    if (!v) return std::nullopt;
    std::string allowed;
    for (const auto& [name, value] : options) {
      if (*v == name) return value;
      if (!allowed.empty()) allowed += ", ";
      allowed += std::string("\"") + name + "\"";
    }
    fail(key, "is not allowed: must be one of " + allowed);
  }

  // Throws unless ok: "<origin>: KEY = VALUE is out of range: must be ALLOWED".
  void check(const std::string& key, bool ok, const std::string& allowed) const {
    if (!ok) fail(key, "is out of range: must be " + allowed);
  }

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    const RawValue* v = find(key);
    const std::string where = v != nullptr ? v->origin : source_;
    const std::string value = v != nullptr ? " = " + describe(*v) : " (default)";
    throw ConfigError(where + ": " + key + value + " " + what, key);
  }

  const std::string& source() const { return source_; }

 private:
  const RawValue* find(const std::string& key) const {
    const auto it = values_.find(key);
    return it == values_.end() ? nullptr : &it->second;
  }

  [[noreturn]] void missing(const std::string& key, const std::string& condition) const {
    const ConfigKeyInfo* info = find_key(key);
    std::string message = source_ + ": missing required key " + key;
    if (!condition.empty()) {
      message += " (required " + condition + ")";
    } else {
      message += " (it describes the specific machine, so it has no default)";
    }
    if (info != nullptr) message += "; " + key + ": " + info->description;
    throw ConfigError(message, key);
  }

  void check_type(const std::string& key, RawValue& value) const {
    const ConfigKeyInfo* info = find_key(key);
    const ConfigValueType expected = info->type;
    bool ok = false;
    switch (expected) {
      case ConfigValueType::real:
        if (value.type == toml::node_type::integer) {
          value.real = static_cast<double>(value.integer);
          ok = true;
        } else {
          ok = value.type == toml::node_type::floating_point;
        }
        if (ok && !std::isfinite(value.real)) {
          throw ConfigError(value.origin + ": " + key + " = " + describe(value) +
                                " is not allowed: must be a finite number",
                            key);
        }
        break;
      case ConfigValueType::integer:
        ok = value.type == toml::node_type::integer;
        break;
      case ConfigValueType::boolean:
        ok = value.type == toml::node_type::boolean;
        break;
      case ConfigValueType::string:
        ok = value.type == toml::node_type::string;
        break;
    }
    if (!ok) {
      std::string expected_name = type_name(expected);
      if (expected == ConfigValueType::real) expected_name += " (or integer)";
      throw ConfigError(value.origin + ": wrong type for " + key + ": got " +
                            type_name(value.type) + " " + describe(value) + ", expected " +
                            expected_name,
                        key);
    }
  }

  ValueMap values_;
  std::string source_;
};

int checked_int(const Reader& r, const std::string& key, std::int64_t value, std::int64_t lower,
                std::int64_t upper) {
  r.check(key, value >= lower && value <= upper,
          "in [" + std::to_string(lower) + ", " + std::to_string(upper) + "]");
  return static_cast<int>(value);
}

PistonModelOptions build_options(const Reader& r, const fs::path& base_dir) {
  PistonModelOptions o;  // the defaults

  // Piston: describes the machine, so no defaults except the inertia.
  const double diameter = r.required_real("piston.diameter_mm");
  r.check("piston.diameter_mm", diameter > 0, "> 0");
  const double length = r.required_real("piston.length_mm");
  r.check("piston.length_mm", length > 0, "> 0");
  const double mass = r.required_real("piston.mass_kg");
  r.check("piston.mass_kg", mass > 0, "> 0");
  const double cm = r.required_real("piston.cm_from_skirt_mm");
  const std::string inside_piston = "inside (0, piston.length_mm = " + shortest(length) + ")";
  r.check("piston.cm_from_skirt_mm", cm > 0 && cm < length, inside_piston);
  const double pin = r.required_real("piston.wristpin_from_skirt_mm");
  r.check("piston.wristpin_from_skirt_mm", pin > 0 && pin < length, inside_piston);
  const double clearance = r.required_real("piston.clearance_um");
  r.check("piston.clearance_um", clearance > 0 && clearance < 500.0 * diameter,
          "> 0 and < the piston radius (" + ten_digits(500.0 * diameter) + " um)");
  o.piston.diameter_m = diameter * kMm;
  o.piston.length_m = length * kMm;
  o.piston.mass_kg = mass;
  o.piston.cm_from_skirt_m = cm * kMm;
  o.piston.wristpin_from_skirt_m = pin * kMm;
  o.piston.clearance_m = clearance * kUm;
  if (const auto inertia = r.real("piston.inertia_kg_m2")) {
    r.check("piston.inertia_kg_m2", *inertia > 0, "> 0");
    o.piston.inertia_kg_m2 = *inertia;
  } else {
    // Solid cylinder about a transverse axis through its centre: m (3 R^2 + L^2) / 12.
    const double radius_m = 0.5 * o.piston.diameter_m;
    o.piston.inertia_kg_m2 =
        mass * (3.0 * radius_m * radius_m + o.piston.length_m * o.piston.length_m) / 12.0;
  }

  // Groove.
  if (const auto enabled = r.boolean("groove.enabled")) o.groove.enabled = *enabled;
  if (o.groove.enabled) {
    const std::string when = "when groove.enabled = true";
    const double edge = r.required_real("groove.edge_from_skirt_mm", when);
    const double width = r.required_real("groove.width_mm", when);
    r.check("groove.edge_from_skirt_mm", edge > 0 && edge < length,
            inside_piston + " (the skirt land must have a positive length)");
    r.check("groove.width_mm", width > 0, "> 0");
    if (!(edge + width < length)) {
      r.fail("groove.width_mm",
             "puts the head-side edge of the groove at groove.edge_from_skirt_mm + "
             "groove.width_mm = " +
                 ten_digits(edge + width) + ", which must be < piston.length_mm = " +
                 shortest(length) + " (the groove must not reach the head end)");
    }
    o.groove.edge_from_skirt_m = edge * kMm;
    o.groove.width_m = width * kMm;
    if (const auto depth = r.real("groove.depth_mm")) {
      r.check("groove.depth_mm", *depth > 0, "> 0");
      o.groove.depth_m = *depth * kMm;
    }
  }

  // Crank.
  const double speed = r.required_real("crank.speed_rpm");
  r.check("crank.speed_rpm", speed > 0, "> 0");
  const double radius = r.required_real("crank.radius_mm");
  r.check("crank.radius_mm", radius > 0, "> 0");
  const double offset = r.required_real("crank.offset_mm");
  const double rod_length = r.required_real("crank.rod_length_mm");
  r.check("crank.rod_length_mm", rod_length > radius + std::abs(offset),
          "> crank.radius_mm + |crank.offset_mm| = " + ten_digits(radius + std::abs(offset)) +
              " (the crank must turn through 360 deg)");
  const double rod_mass = r.required_real("crank.rod_mass_kg");
  r.check("crank.rod_mass_kg", rod_mass >= 0, ">= 0");
  o.crank.speed_rad_s = speed * kRpm;
  o.crank.crank_radius_m = radius * kMm;
  o.crank.offset_m = offset * kMm;
  o.crank.rod_length_m = rod_length * kMm;
  o.crank.rod_mass_kg = rod_mass;
  if (const auto rod_cm = r.real("crank.rod_cm_from_big_end_mm")) {
    r.check("crank.rod_cm_from_big_end_mm", *rod_cm >= 0 && *rod_cm <= rod_length,
            "in [0, crank.rod_length_mm = " + shortest(rod_length) + "]");
    o.crank.rod_cm_from_big_end_m = *rod_cm * kMm;
  } else {
    o.crank.rod_cm_from_big_end_m = o.crank.rod_length_m / 3.0;
  }

  // Lubricant.
  const double viscosity = r.required_real("lubricant.viscosity_Pa_s");
  r.check("lubricant.viscosity_Pa_s", viscosity > 0, "> 0");
  o.lubricant.viscosity_Pa_s = viscosity;

  // Surface.
  if (const auto v = r.real("surface.roughness_um")) {
    r.check("surface.roughness_um", *v > 0, "> 0");
    o.surface.roughness_m = *v * kUm;
  }
  {
    const auto sp = r.real("surface.piston_roughness_um");
    const auto sb = r.real("surface.bore_roughness_um");
    if (sp.has_value() != sb.has_value()) {
      r.fail(sp ? "surface.piston_roughness_um" : "surface.bore_roughness_um",
             "needs its partner: give both surface.piston_roughness_um and "
             "surface.bore_roughness_um (or neither: sigma split equally)");
    }
    if (sp) {
      r.check("surface.piston_roughness_um", *sp >= 0, ">= 0");
      r.check("surface.bore_roughness_um", *sb >= 0, ">= 0");
      const double combined = std::sqrt(*sp * *sp + *sb * *sb);
      r.check("surface.bore_roughness_um", combined > 0,
              "> 0 when surface.piston_roughness_um = 0 (the combined roughness must be > 0)");
      if (const auto s_given = r.real("surface.roughness_um")) {
        r.check("surface.roughness_um", std::abs(*s_given - combined) <= 1e-3 * combined,
                "sqrt(piston_roughness_um^2 + bore_roughness_um^2) = " + shortest(combined) +
                    " within 0.1 % (or leave it out)");
      }
      o.surface.piston_roughness_m = *sp * kUm;
      o.surface.bore_roughness_m = *sb * kUm;
      // The combined value: surface.roughness_um when given (it agrees), else from the two.
      o.surface.roughness_m =
          (r.real("surface.roughness_um") ? *r.real("surface.roughness_um") : combined) * kUm;
    }
  }
  if (const auto v = r.real("surface.pattern_ratio")) {
    r.check("surface.pattern_ratio", *v >= 1.0 / 9.0 && *v <= 9.0,
            "in [1/9, 9] (the range of the Patir-Cheng flow-factor tables)");
    o.surface.pattern_ratio = *v;
  }
  const auto positive = [&r](const char* key, double& field) {
    if (const auto v = r.real(key)) {
      r.check(key, *v > 0, "> 0");
      field = *v;
    }
  };
  const auto non_negative = [&r](const char* key, double& field) {
    if (const auto v = r.real(key)) {
      r.check(key, *v >= 0, ">= 0");
      field = *v;
    }
  };
  positive("surface.composite_modulus_Pa", o.surface.composite_modulus_Pa);
  positive("surface.sigma_eta_beta", o.surface.sigma_eta_beta);
  positive("surface.sigma_over_beta", o.surface.sigma_over_beta);
  non_negative("surface.boundary_friction", o.surface.boundary_friction);
  non_negative("surface.wear_coefficient", o.surface.wear_coefficient);
  positive("surface.hardness_Pa", o.surface.hardness_Pa);

  // Model.
  if (const auto v = r.choice<ReynoldsModel>(
          "model.reynolds",
          {{"standard", ReynoldsModel::standard}, {"average", ReynoldsModel::average}})) {
    o.model.reynolds = *v;
  }
  if (const auto v = r.choice<CavitationModel>(
          "model.cavitation", {{"half_sommerfeld", CavitationModel::half_sommerfeld},
                               {"reynolds", CavitationModel::reynolds}})) {
    o.model.cavitation = *v;
  }
  if (const auto v = r.choice<PatchLayout>(
          "model.patches",
          {{"double", PatchLayout::double_patch}, {"single", PatchLayout::single_patch}})) {
    o.model.patches = *v;
  }
  if (const auto v = r.real("model.patch_half_angle_deg")) {
    r.check("model.patch_half_angle_deg", *v > 0 && *v <= 90, "in (0, 90]");
    o.model.patch_half_angle_rad = *v * kDeg;
  }
  if (const auto v = r.choice<PatchEdgeCondition>("model.patch_edge",
                                                  {{"linear", PatchEdgeCondition::linear_head_land},
                                                   {"ambient", PatchEdgeCondition::ambient}})) {
    o.model.patch_edge = *v;
  }
  if (const auto v = r.boolean("model.inertia")) o.model.inertia = *v;
  if (const auto v = r.boolean("model.poiseuille_shear")) o.model.poiseuille_shear = *v;

  // Numerics.
  enum class GridPreset { custom, thesis };
  const auto preset = r.choice<GridPreset>(
      "numerics.grid", {{"custom", GridPreset::custom}, {"thesis", GridPreset::thesis}});
  // The thesis preset fixes 17 x 11 nodes. Like any value, a --set wins over the
  // file: --set numerics.grid=thesis replaces node counts from the file, node
  // counts given by --set replace a preset from the file; both in the same layer
  // contradict each other and are an error.
  bool use_preset = preset && *preset == GridPreset::thesis;
  for (const char* key : {"numerics.axial_nodes", "numerics.circumferential_nodes"}) {
    if (!use_preset || !r.integer(key)) continue;
    if (r.from_override(key) == r.from_override("numerics.grid")) {
      r.fail("numerics.grid", std::string("fixes the grid at 17 x 11 nodes and contradicts ") +
                                  key + " given alongside it; use numerics.grid = \"custom\"");
    }
    if (r.from_override(key)) use_preset = false;
  }
  const bool nodes_from_keys = !use_preset;
  if (use_preset) {
    o.numerics.axial_nodes = 17;
    o.numerics.circumferential_nodes = 11;
  }
  if (const auto v = nodes_from_keys ? r.integer("numerics.axial_nodes") : std::nullopt) {
    if (o.groove.enabled && *v == 3) {
      r.fail("numerics.axial_nodes",
             "is out of range: must be in [4, 2001] with a groove (both piston ends and both "
             "groove edges are nodes)");
    }
    o.numerics.axial_nodes = checked_int(r, "numerics.axial_nodes", *v, 3, 2001);
  }
  if (const auto v = r.integer("numerics.skirt_land_intervals")) {
    // With a groove: 1 axial interval spans it, at least one is left for the head land.
    const std::int64_t upper = o.groove.enabled ? o.numerics.axial_nodes - 3 : 2001;
    o.numerics.skirt_land_intervals = checked_int(r, "numerics.skirt_land_intervals", *v, 0, upper);
  }
  if (const auto v = nodes_from_keys ? r.integer("numerics.circumferential_nodes") : std::nullopt) {
    o.numerics.circumferential_nodes =
        checked_int(r, "numerics.circumferential_nodes", *v, 3, 2001);
  }
  if (const auto v = r.real("numerics.step_deg")) {
    r.check("numerics.step_deg", *v > 0 && *v <= 10, "in (0, 10]");
    const double steps = 360.0 / *v;
    r.check("numerics.step_deg", std::abs(steps - std::round(steps)) <= 1e-9 * steps,
            "a divisor of 360 (360 / step_deg = " + shortest(steps) +
                " is not an integer; e.g. 0.25, 0.5, 1, 2)");
    o.numerics.step_rad = *v * kDeg;
  }
  positive("numerics.periodic_tolerance", o.numerics.periodic_tolerance);
  if (const auto v = r.integer("numerics.max_cycles")) {
    o.numerics.max_cycles = checked_int(r, "numerics.max_cycles", *v, 1, 1000000);
  }
  if (const auto v = r.integer("numerics.max_shooting_iterations")) {
    o.numerics.max_shooting_iterations =
        checked_int(r, "numerics.max_shooting_iterations", *v, 0, 1000000);
  }
  if (const auto v = r.integer("numerics.coarse_start_factor")) {
    o.numerics.coarse_start_factor = checked_int(r, "numerics.coarse_start_factor", *v, 1, 8);
  }
  if (const auto v = r.real("numerics.film_floor_fraction")) {
    r.check("numerics.film_floor_fraction", *v > 0 && *v <= 0.5, "in (0, 0.5]");
    o.numerics.film_floor_fraction = *v;
  }
  if (const auto v = r.choice<LinearSolverKind>(
          "numerics.linear_solver", {{"banded_ldlt", LinearSolverKind::banded_ldlt},
                                     {"simplicial_ldlt", LinearSolverKind::simplicial_ldlt}})) {
    o.numerics.linear_solver = *v;
  }
  if (const auto v = r.choice<IntegratorKind>(
          "numerics.integrator",
          {{"bdf2", IntegratorKind::bdf2}, {"backward_euler", IntegratorKind::backward_euler}})) {
    o.numerics.integrator = *v;
  }
  if (const auto v = r.choice<JacobianKind>(
          "numerics.jacobian", {{"analytic", JacobianKind::analytic},
                                {"finite_difference", JacobianKind::finite_difference}})) {
    o.numerics.jacobian = *v;
  }
  if (const auto v = r.choice<PeriodicMethod>(
          "numerics.periodic_method",
          {{"shooting", PeriodicMethod::shooting},
           {"shooting_fd_monodromy", PeriodicMethod::shooting_fd_monodromy},
           {"plain", PeriodicMethod::plain}})) {
    o.numerics.periodic_method = *v;
  }
  if (const auto v = r.boolean("numerics.accept_small_newton_update")) {
    o.numerics.accept_small_newton_update = *v;
  }

  // Cylinder pressure.
  const double shell = r.required_real("pressure.shell_bar");
  r.check("pressure.shell_bar", shell > 0, "> 0 (absolute pressure)");
  o.pressure.shell_Pa = shell * kBar;
  o.pressure.ideal.suction_Pa = o.pressure.shell_Pa;
  if (const auto v = r.choice<PressureSource>(
          "pressure.source",
          {{"ideal", PressureSource::ideal}, {"table", PressureSource::table}})) {
    o.pressure.source = *v;
  }
  if (const auto v = r.choice<PressureInterpolation>(
          "pressure.interpolation", {{"monotone_cubic", PressureInterpolation::monotone_cubic},
                                     {"linear", PressureInterpolation::linear}})) {
    o.pressure.interpolation = *v;
  }
  if (o.pressure.source == PressureSource::table) {
    const std::string table =
        r.required_string("pressure.table", "when pressure.source = \"table\"");
    r.check("pressure.table", !table.empty(), "a non-empty path");
    const fs::path given(table);
    const fs::path resolved = given.is_absolute()                 ? given
                              : r.from_override("pressure.table") ? fs::absolute(given)
                                                                  : base_dir / given;
    const std::string shown = resolved.lexically_normal().string();
    std::error_code ec;
    if (!fs::is_regular_file(resolved, ec)) {
      r.fail("pressure.table", "cannot be read: no such file " + shown);
    }
    try {
      (void)CylinderPressure::from_csv(resolved.string(), o.pressure.interpolation);
    } catch (const std::exception& e) {
      r.fail("pressure.table", "is not a valid pressure table (" + shown + "): " + e.what());
    }
    if (const std::string gap = pressure_table_gap(resolved); !gap.empty()) {
      r.fail("pressure.table", "does not cover the whole cycle (" + shown + "): " + gap +
                                   "; the points must be at most " +
                                   shortest(kMaxTableGapDeg) +
                                   " deg apart, the last to the first + 360 deg included");
    }
    o.pressure.table_path = shown;
  } else {
    auto& ideal = o.pressure.ideal;
    const double discharge =
        r.required_real("pressure.discharge_bar", "when pressure.source = \"ideal\"");
    r.check("pressure.discharge_bar", discharge > shell,
            "> pressure.shell_bar = " + shortest(shell));
    ideal.discharge_Pa = discharge * kBar;
    if (const auto v = r.real("pressure.polytropic_exponent")) {
      r.check("pressure.polytropic_exponent", *v >= 1 && *v <= 5.0 / 3.0,
              "in [1, 5/3] (isothermal to monatomic isentropic)");
      ideal.polytropic_exponent = *v;
    }
    if (const auto v = r.real("pressure.clearance_volume_fraction")) {
      r.check("pressure.clearance_volume_fraction", *v > 0 && *v < 1, "in (0, 1)");
      ideal.clearance_volume_fraction = *v;
    }
    if (const auto v = r.real("pressure.suction_valve_drop_bar")) {
      r.check("pressure.suction_valve_drop_bar", *v >= 0 && *v < shell,
              "in [0, pressure.shell_bar = " + shortest(shell) + ")");
      ideal.suction_valve_drop_Pa = *v * kBar;
    }
    if (const auto v = r.real("pressure.discharge_valve_overpressure_bar")) {
      r.check("pressure.discharge_valve_overpressure_bar", *v >= 0, ">= 0");
      ideal.discharge_valve_overpressure_Pa = *v * kBar;
    }
    // The cycle itself must exist (e.g. the clearance volume must not re-expand past
    // bottom dead centre): build it once now rather than fail inside the run.
    try {
      const SliderCrank crank(o.crank);
      const double bore_area_m2 =
          std::numbers::pi * 0.25 * o.piston.diameter_m * o.piston.diameter_m;
      (void)CylinderPressure::ideal_cycle(ideal, crank, bore_area_m2);
    } catch (const std::exception& e) {
      throw ConfigError(r.source() +
                            ": the ideal pressure cycle (pressure.shell_bar, discharge_bar, "
                            "polytropic_exponent, clearance_volume_fraction, valve terms) is "
                            "not feasible: " +
                            e.what(),
                        "pressure.discharge_bar");
    }
  }

  // The model's own checks (field names, SI) as a last line: anything they catch
  // that the checks above did not is reported against the config as a whole.
  try {
    o.validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(r.source() + ": " + e.what());
  }
  return o;
}

}  // namespace

const std::vector<ConfigKeyInfo>& config_keys() { return kKeys; }

PistonModelOptions load_config_string(const std::string& toml_text, const std::string& base_dir,
                                      const std::vector<std::string>& overrides,
                                      const std::string& source_name) {
  toml::table root;
  try {
    root = toml::parse(toml_text, std::string_view(source_name));
  } catch (const toml::parse_error& e) {
    const auto& begin = e.source().begin;
    std::ostringstream message;
    message << source_name << ":" << begin.line << ":" << begin.column
            << ": TOML syntax error: " << e.description();
    throw ConfigError(message.str());
  }
  ValueMap values;
  flatten(root, source_name, values);
  for (const auto& assignment : overrides) apply_override(assignment, values);
  const Reader reader(std::move(values), source_name);
  return build_options(reader, fs::path(base_dir.empty() ? "." : base_dir));
}

PistonModelOptions load_config(const std::string& path, const std::vector<std::string>& overrides) {
  const std::string text = read_text_file<ConfigError>(path, "config file");
  const fs::path parent = fs::path(path).parent_path();
  return load_config_string(text, parent.empty() ? "." : parent.string(), overrides, path);
}

}  // namespace pistonopt
