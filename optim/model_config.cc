#include "optim/model_config.h"

#include <cmath>
#include <cstdint>
#include <numbers>
#include <optional>

#include "model/cylinder_pressure.h"
#include "model/kinematics.h"
#include "model/number_format.h"
#include "optim/names.h"

namespace pistonopt {
namespace {

// A pressure table must cover the whole cycle: no gap between neighbouring
// points (the last point to the first + 360 deg included) wider than this.
constexpr double kMaxTableGapDeg = 90.0;

// The widest gap between the crank angles of a table, as "from X to Y deg" if
// it exceeds kMaxTableGapDeg, else empty.
std::string pressure_table_gap(const std::vector<double>& angles) {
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
  return "no point from " + ten_digits(from) + " to " + ten_digits(from + widest) + " deg (" +
         ten_digits(widest) + " deg)";
}

// Typed access to the given values for the checks across keys.
class Reader {
 public:
  explicit Reader(const ModelConfig& config) : config_(config) {}

  std::optional<double> real(const std::string& key) const {
    const GivenValue* v = config_.find(key);
    if (v == nullptr) return std::nullopt;
    return std::get<double>(v->value);
  }
  std::optional<std::int64_t> integer(const std::string& key) const {
    const GivenValue* v = config_.find(key);
    if (v == nullptr) return std::nullopt;
    return std::get<std::int64_t>(v->value);
  }
  std::optional<std::string> text(const std::string& key) const {
    const GivenValue* v = config_.find(key);
    if (v == nullptr) return std::nullopt;
    return std::get<std::string>(v->value);
  }
  bool from_override(const std::string& key) const {
    const GivenValue* v = config_.find(key);
    return v != nullptr && v->from_override;
  }

  double required_real(const std::string& key, const std::string& condition = {}) const {
    const auto v = real(key);
    if (!v) missing(key, condition);
    return *v;
  }
  std::string required_text(const std::string& key, const std::string& condition = {}) const {
    const auto v = text(key);
    if (!v) missing(key, condition);
    return *v;
  }

  // Throws unless ok: "<origin>: KEY = VALUE is out of range: must be ALLOWED".
  void check(const std::string& key, bool ok, const std::string& allowed) const {
    if (!ok) fail(key, "is out of range: must be " + allowed);
  }

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    const GivenValue* v = config_.find(key);
    const std::string where = v != nullptr ? v->origin : config_.source();
    const std::string value = v != nullptr ? " = " + to_text(v->value) : " (default)";
    throw ConfigError(where + ": " + key + value + " " + what, key);
  }

  const std::string& source() const { return config_.source(); }

 private:
  [[noreturn]] void missing(const std::string& key, const std::string& condition) const {
    std::string message = config_.source() + ": missing required key " + key;
    if (!condition.empty()) {
      message += " (required " + condition + ")";
    } else {
      message += " (it describes the specific machine, so it has no default)";
    }
    if (const KeySpec* spec = find_key(key)) {
      message += "; " + key + ": " + spec->doc + " [" + spec->unit + "], " + spec->allowed();
    }
    throw ConfigError(message, key);
  }

  const ModelConfig& config_;
};

void check_piston(const Reader& r, PistonModelOptions& o) {
  for (const char* key : {"piston.diameter_mm", "piston.length_mm", "piston.mass_kg"}) {
    (void)r.required_real(key);
  }
  const double diameter = r.required_real("piston.diameter_mm");
  const double length = r.required_real("piston.length_mm");
  const std::string inside_piston = "inside (0, piston.length_mm = " + shortest(length) + ")";
  const double cm = r.required_real("piston.cm_from_skirt_mm");
  r.check("piston.cm_from_skirt_mm", cm > 0 && cm < length, inside_piston);
  const double pin = r.required_real("piston.wristpin_from_skirt_mm");
  r.check("piston.wristpin_from_skirt_mm", pin > 0 && pin < length, inside_piston);
  const double clearance = r.required_real("piston.clearance_um");
  r.check("piston.clearance_um", clearance > 0 && clearance < 500.0 * diameter,
          "> 0 and < the piston radius (" + ten_digits(500.0 * diameter) + " um)");
  if (!r.real("piston.inertia_kg_m2")) {
    // Solid cylinder about a transverse axis through its centre: m (3 R^2 + L^2) / 12.
    const double radius_m = 0.5 * o.piston.diameter_m;
    o.piston.inertia_kg_m2 = o.piston.mass_kg *
                             (3.0 * radius_m * radius_m + o.piston.length_m * o.piston.length_m) /
                             12.0;
  }
  if (!o.groove.enabled) return;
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
}

void check_crank(const Reader& r, PistonModelOptions& o) {
  for (const char* key : {"crank.speed_rpm", "crank.radius_mm", "crank.rod_mass_kg"}) {
    (void)r.required_real(key);
  }
  const double radius = r.required_real("crank.radius_mm");
  const double offset = r.required_real("crank.offset_mm");
  const double rod_length = r.required_real("crank.rod_length_mm");
  r.check("crank.rod_length_mm", rod_length > radius + std::abs(offset),
          "> crank.radius_mm + |crank.offset_mm| = " + ten_digits(radius + std::abs(offset)) +
              " (the crank must turn through 360 deg)");
  if (const auto rod_cm = r.real("crank.rod_cm_from_big_end_mm")) {
    r.check("crank.rod_cm_from_big_end_mm", *rod_cm >= 0 && *rod_cm <= rod_length,
            "in [0, crank.rod_length_mm = " + shortest(rod_length) + "]");
  } else {
    o.crank.rod_cm_from_big_end_m = o.crank.rod_length_m / 3.0;
  }
  (void)r.required_real("lubricant.viscosity_Pa_s");
}

void check_surface(const Reader& r, PistonModelOptions& o) {
  const auto sp = r.real("surface.piston_roughness_um");
  const auto sb = r.real("surface.bore_roughness_um");
  if (sp.has_value() != sb.has_value()) {
    r.fail(sp ? "surface.piston_roughness_um" : "surface.bore_roughness_um",
           "needs its partner: give both surface.piston_roughness_um and "
           "surface.bore_roughness_um (or neither: sigma split equally)");
  }
  if (!sp) return;
  const double combined = std::sqrt(*sp * *sp + *sb * *sb);
  r.check("surface.bore_roughness_um", combined > 0,
          "> 0 when surface.piston_roughness_um = 0 (the combined roughness must be > 0)");
  const auto given = r.real("surface.roughness_um");
  if (given) {
    r.check("surface.roughness_um", std::abs(*given - combined) <= 1e-3 * combined,
            "sqrt(piston_roughness_um^2 + bore_roughness_um^2) = " + shortest(combined) +
                " within 0.1 % (or leave it out)");
  }
  // The combined value: surface.roughness_um when given (it agrees), else from the two.
  o.surface.roughness_m = (given ? *given : combined) * 1e-6;
}

void check_numerics(const Reader& r, PistonModelOptions& o) {
  // The thesis preset fixes 17 x 11 nodes. Like any value, a --set wins over the
  // file: --set numerics.grid=thesis replaces node counts from the file, node
  // counts given by --set replace a preset from the file; both in the same layer
  // contradict each other and are an error.
  const auto preset = r.text("numerics.grid");
  bool use_preset = preset && *preset == "thesis";
  for (const char* key : {"numerics.axial_nodes", "numerics.circumferential_nodes"}) {
    if (!use_preset || !r.integer(key)) continue;
    if (r.from_override(key) == r.from_override("numerics.grid")) {
      r.fail("numerics.grid", std::string("fixes the grid at 17 x 11 nodes and contradicts ") +
                                  key + " given alongside it; use numerics.grid = \"custom\"");
    }
    if (r.from_override(key)) use_preset = false;
  }
  if (use_preset) {
    o.numerics.axial_nodes = 17;
    o.numerics.circumferential_nodes = 11;
  }
  if (const auto v = use_preset ? std::nullopt : r.integer("numerics.axial_nodes")) {
    const std::string most = std::to_string(ModelLimits::kMaxNodes);
    if (o.groove.enabled && *v == 3) {
      r.fail("numerics.axial_nodes", "is out of range: must be in [4, " + most +
                                         "] with a groove (both piston ends and both groove "
                                         "edges are nodes)");
    }
    r.check("numerics.axial_nodes", *v >= 3 && *v <= ModelLimits::kMaxNodes,
            "in [3, " + most + "]");
  }
  if (const auto v = r.integer("numerics.skirt_land_intervals")) {
    // With a groove: 1 axial interval spans it, at least one is left for the head land.
    const std::int64_t upper =
        o.groove.enabled ? o.numerics.axial_nodes - 3 : std::int64_t{ModelLimits::kMaxNodes};
    r.check("numerics.skirt_land_intervals", *v >= 0 && *v <= upper,
            "in [0, " + std::to_string(upper) + "]");
  }
  // The memory of the grid, estimated before anything is allocated.
  constexpr double kGiB = 1024.0 * 1024.0 * 1024.0;
  const double bytes = simulation_memory_bytes(o);
  if (!(bytes <= ModelLimits::kMaxSimulationBytes)) {
    const std::string key = r.integer("numerics.axial_nodes") ? "numerics.axial_nodes"
                                                              : "numerics.circumferential_nodes";
    r.fail(key, "gives a grid of " + std::to_string(o.numerics.axial_nodes) + " x " +
                    std::to_string(o.numerics.circumferential_nodes) + " nodes that needs about " +
                    shortest(std::round(10 * bytes / kGiB) / 10) + " GiB: at most " +
                    shortest(ModelLimits::kMaxSimulationBytes / kGiB) +
                    " GiB are allowed (e.g. 513 x 321 nodes need about 2 GiB)");
  }
  if (const auto v = r.real("numerics.step_deg")) {
    const double steps = 360.0 / *v;
    r.check("numerics.step_deg", std::abs(steps - std::round(steps)) <= 1e-9 * steps,
            "a divisor of 360 (360 / step_deg = " + shortest(steps) +
                " is not an integer; e.g. 0.25, 0.5, 1, 2)");
  }
}

void check_pressure(const Reader& r, const ModelConfig& config, PistonModelOptions& o) {
  const double shell = r.required_real("pressure.shell_bar");
  r.check("pressure.shell_bar", shell > 0, "> 0 (absolute pressure)");
  o.pressure.ideal.suction_Pa = o.pressure.shell_Pa;
  if (o.pressure.source == PressureSource::table) {
    const std::string table = r.required_text("pressure.table", "when pressure.source = \"table\"");
    r.check("pressure.table", !table.empty(), "a non-empty path");
    const std::string& shown = config.pressure_table_path;
    try {
      (void)CylinderPressure::from_table(config.pressure_table.crank_deg,
                                         config.pressure_table.absolute_Pa,
                                         o.pressure.interpolation);
    } catch (const std::exception& e) {
      r.fail("pressure.table", "is not a valid pressure table (" + shown + "): " + e.what());
    }
    if (const std::string gap = pressure_table_gap(config.pressure_table.crank_deg); !gap.empty()) {
      r.fail("pressure.table", "does not cover the whole cycle (" + shown + "): " + gap +
                                   "; the points must be at most " + shortest(kMaxTableGapDeg) +
                                   " deg apart, the last to the first + 360 deg included");
    }
    o.pressure.table = config.pressure_table;
    o.pressure.table_path = shown;
    return;
  }
  const double discharge =
      r.required_real("pressure.discharge_bar", "when pressure.source = \"ideal\"");
  r.check("pressure.discharge_bar", discharge > shell, "> pressure.shell_bar = " + shortest(shell));
  if (const auto v = r.real("pressure.suction_valve_drop_bar")) {
    r.check("pressure.suction_valve_drop_bar", *v >= 0 && *v < shell,
            "in [0, pressure.shell_bar = " + shortest(shell) + ")");
  }
  // The cycle itself must exist (e.g. the clearance volume must not re-expand past
  // bottom dead centre): build it once now rather than fail inside the run.
  try {
    const SliderCrank crank(o.crank);
    const double bore_area_m2 = std::numbers::pi * 0.25 * o.piston.diameter_m * o.piston.diameter_m;
    (void)CylinderPressure::ideal_cycle(o.pressure.ideal, crank, bore_area_m2);
  } catch (const std::exception& e) {
    throw ConfigError(r.source() +
                          ": the ideal pressure cycle (pressure.shell_bar, discharge_bar, "
                          "polytropic_exponent, clearance_volume_fraction, valve terms) is "
                          "not feasible: " +
                          e.what(),
                      "pressure.discharge_bar");
  }
}

}  // namespace

void ModelConfig::set(const std::string& key, KeyValue value, const std::string& origin,
                      bool from_override) {
  const KeySpec* spec = find_key(key);
  if (spec == nullptr) {
    throw ConfigError(origin + ": unknown key " + key + suggestion(key, key_names()), key);
  }
  const auto fail = [&](const std::string& what) {
    throw ConfigError(origin + ": " + key + " = " + to_text(value) + " " + what, key);
  };
  bool type_ok = false;
  switch (spec->type) {
    case KeyType::real:
      if (const auto* integer = std::get_if<std::int64_t>(&value)) {
        value = static_cast<double>(*integer);
      }
      type_ok = std::holds_alternative<double>(value);
      break;
    case KeyType::integer:
      type_ok = std::holds_alternative<std::int64_t>(value);
      break;
    case KeyType::boolean:
      type_ok = std::holds_alternative<bool>(value);
      break;
    case KeyType::text:
      type_ok = std::holds_alternative<std::string>(value);
      break;
  }
  if (!type_ok) {
    std::string expected = to_string(spec->type);
    if (spec->type == KeyType::real) expected += " (or integer)";
    throw ConfigError(origin + ": wrong type for " + key + ": got " + to_string(type_of(value)) +
                          " " + to_text(value) + ", expected " + expected,
                      key);
  }
  if (const double* real = std::get_if<double>(&value)) {
    if (!std::isfinite(*real)) fail("is not allowed: must be a finite number");
    if (spec->range.alone && !spec->range.contains(*real)) {
      fail("is out of range: must be " + spec->range.describe());
    }
  }
  if (const auto* integer = std::get_if<std::int64_t>(&value)) {
    if (spec->range.alone && !spec->range.contains(static_cast<double>(*integer))) {
      fail("is out of range: must be " + spec->range.describe());
    }
  }
  if (const auto* text = std::get_if<std::string>(&value); text && !spec->choices.empty()) {
    bool known = false;
    for (const auto& c : spec->choices) known = known || c == *text;
    if (!known) fail("is not allowed: must be one of " + spec->allowed());
  }
  values_[key] = GivenValue{std::move(value), origin, from_override};
}

const GivenValue* ModelConfig::find(const std::string& key) const {
  const auto it = values_.find(key);
  return it == values_.end() ? nullptr : &it->second;
}

PistonModelOptions build_options(const ModelConfig& config) {
  PistonModelOptions o;  // the defaults
  for (const KeySpec& spec : key_registry()) {
    if (const GivenValue* v = config.find(spec.name)) spec.write(o, v->value);
  }
  const Reader r(config);
  check_piston(r, o);
  check_crank(r, o);
  check_surface(r, o);
  check_numerics(r, o);
  check_pressure(r, config, o);
  // The model's own checks (field names, SI) as a last line: anything they catch
  // that the checks above did not is reported against the config as a whole.
  try {
    o.validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(r.source() + ": " + e.what());
  }
  return o;
}

}  // namespace pistonopt
