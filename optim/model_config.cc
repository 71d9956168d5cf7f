#include "optim/model_config.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <numbers>
#include <optional>

#include "model/cylinder_pressure.h"
#include "model/field_relations.h"
#include "model/kinematics.h"
#include "model/lubricant.h"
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
  bool given(const std::string& key) const { return config_.find(key) != nullptr; }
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

// The keys of the oil's data sheet, read with lubricant.temperature_C.
constexpr const char* kSheet[] = {"lubricant.grade", "lubricant.viscosity_40C_mm2_s",
                                  "lubricant.viscosity_100C_mm2_s", "lubricant.density_15C_kg_m3"};

// Whether the viscosity follows from the oil temperature and its data sheet.
// The later layer wins: a temperature given by an override (--set, a point's
// or a study's set) replaces the file's viscosity, and the other way round;
// both in the same layer contradict each other and are an error.
bool viscosity_from_temperature(const Reader& r) {
  const bool temperature = r.given("lubricant.temperature_C");
  const bool viscosity = r.given("lubricant.viscosity_Pa_s");
  if (temperature && viscosity &&
      r.from_override("lubricant.temperature_C") == r.from_override("lubricant.viscosity_Pa_s")) {
    r.fail("lubricant.viscosity_Pa_s",
           "and lubricant.temperature_C are both given in the same layer: give the viscosity "
           "or the temperature with the oil's data sheet, not both");
  }
  return temperature && !(viscosity && r.from_override("lubricant.viscosity_Pa_s"));
}

// Whether the thesis preset fixes the grid at 17 x 11 nodes. Like any value, a
// --set wins over the file: --set numerics.grid=thesis replaces node counts
// from the file, node counts given by --set replace a preset from the file;
// both in the same layer contradict each other and are an error.
bool thesis_grid(const Reader& r) {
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
  return use_preset;
}

void check_piston(const Reader& r, PistonModelOptions& o) {
  for (const char* key :
       {"piston.diameter_mm", "piston.length_mm", "piston.mass_kg", "piston.cm_from_skirt_mm",
        "piston.wristpin_from_skirt_mm", "piston.clearance_um"}) {
    (void)r.required_real(key);
  }
  if (!r.real("piston.inertia_kg_m2")) {
    // Solid cylinder about a transverse axis through its centre: m (3 R^2 + L^2) / 12.
    const double radius_m = 0.5 * o.piston.diameter_m;
    o.piston.inertia_kg_m2 = o.piston.mass_kg *
                             (3.0 * radius_m * radius_m + o.piston.length_m * o.piston.length_m) /
                             12.0;
  }
  if (o.profile.barrel_m > 0.0) {
    (void)r.required_real("profile.barrel_from_skirt_mm", "with profile.barrel_um > 0");
  }
  if (!o.groove.enabled) return;
  for (const char* key : {"groove.edge_from_skirt_mm", "groove.width_mm"}) {
    (void)r.required_real(key, "when groove.enabled = true");
  }
}

// Any thermal key turns thermal growth on, and then every temperature and both
// expansion coefficients must be given.
void check_thermal(const Reader& r, PistonModelOptions& o) {
  static const char* const kRequired[] = {
      "thermal.piston_temperature_C", "thermal.bore_temperature_C",
      "thermal.reference_temperature_C", "thermal.piston_expansion_per_K",
      "thermal.bore_expansion_per_K"};
  std::string given;
  for (const char* key : kRequired) {
    if (r.given(key) && given.empty()) given = key;
  }
  if (given.empty() && r.given("thermal.head_excess_K")) given = "thermal.head_excess_K";
  if (given.empty()) return;
  for (const char* key : kRequired) {
    (void)r.required_real(key, "with " + given +
                                   " (thermal growth needs every temperature and "
                                   "both expansion coefficients)");
  }
  o.thermal.enabled = true;
}

void check_crank(const Reader& r, PistonModelOptions& o) {
  for (const char* key : {"crank.speed_rpm", "crank.radius_mm", "crank.rod_mass_kg",
                          "crank.offset_mm", "crank.rod_length_mm"}) {
    (void)r.required_real(key);
  }
  if (!r.real("crank.rod_cm_from_big_end_mm")) {
    o.crank.rod_cm_from_big_end_m = o.crank.rod_length_m / 3.0;
  }
}

// The viscosity: given, or from the oil's temperature and data sheet (ASTM D341).
void check_lubricant(const Reader& r, PistonModelOptions& o) {
  if (!viscosity_from_temperature(r)) {
    for (const char* key : kSheet) {
      if (!r.given("lubricant.temperature_C") && r.given(key)) {
        r.fail(key, "needs lubricant.temperature_C (the oil temperature)");
      }
    }
    (void)r.required_real("lubricant.viscosity_Pa_s", "unless lubricant.temperature_C is given");
    return;
  }
  LubricantOptions& oil = o.lubricant;
  if (const auto grade = r.integer("lubricant.grade")) {
    r.check("lubricant.grade",
            std::find(std::begin(kIsoGrades), std::end(kIsoGrades), *grade) != std::end(kIsoGrades),
            find_key("lubricant.grade")->range.describe());
    const double nominal = static_cast<double>(*grade) * 1e-6;
    if (!r.given("lubricant.viscosity_40C_mm2_s")) {
      oil.viscosity_40C_m2_s = nominal;
    } else if (std::abs(oil.viscosity_40C_m2_s / nominal - 1.0) > 0.1) {
      r.fail("lubricant.viscosity_40C_mm2_s",
             "is outside its grade's +-10 % (ISO 3448) around lubricant.grade = " +
                 std::to_string(*grade));
    }
  } else {
    (void)r.required_real("lubricant.viscosity_40C_mm2_s",
                          "with lubricant.temperature_C unless lubricant.grade is given");
  }
  (void)r.required_real("lubricant.viscosity_100C_mm2_s", "with lubricant.temperature_C");
  (void)r.required_real("lubricant.density_15C_kg_m3", "with lubricant.temperature_C");
  if (!(oil.viscosity_100C_m2_s >= kWaltherMinViscosity_m2_s &&
        oil.viscosity_100C_m2_s < oil.viscosity_40C_m2_s)) {
    r.fail("lubricant.viscosity_100C_mm2_s",
           "must be at least " + shortest(kWaltherMinViscosity_m2_s * 1e6) +
               " (ASTM D341's form) and below the viscosity at 40 degC (" +
               shortest(oil.viscosity_40C_m2_s * 1e6) + " mm^2/s)");
  }
  const double nu =
      walther_viscosity_m2_s(oil.viscosity_40C_m2_s, oil.viscosity_100C_m2_s, oil.temperature_C);
  if (!(nu >= kWaltherMinViscosity_m2_s)) {
    r.fail("lubricant.temperature_C", "gives the oil " + shortest(nu * 1e6) +
                                          " mm^2/s, below the " +
                                          shortest(kWaltherMinViscosity_m2_s * 1e6) +
                                          " mm^2/s down to which ASTM D341's form holds");
  }
  oil.viscosity_Pa_s = nu * oil_density_kg_m3(oil.density_15C_kg_m3, oil.temperature_C);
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
  // The combined value: surface.roughness_um when given (the relations check
  // that it agrees), else from the two.
  const auto given = r.real("surface.roughness_um");
  o.surface.roughness_m = (given ? *given : combined) * 1e-6;
}

void check_numerics(const Reader& r, PistonModelOptions& o) {
  if (thesis_grid(r)) {
    o.numerics.axial_nodes = 17;
    o.numerics.circumferential_nodes = 11;
  }
}

void check_pressure(const Reader& r, const ModelConfig& config, PistonModelOptions& o) {
  (void)r.required_real("pressure.shell_bar");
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
  (void)r.required_real("pressure.discharge_bar", "when pressure.source = \"ideal\"");
}

// The ideal cycle itself must exist (e.g. the clearance volume must not
// re-expand past bottom dead centre): build it once now rather than fail
// inside the run.
void check_ideal_cycle(const Reader& r, const PistonModelOptions& o) {
  if (o.pressure.source != PressureSource::ideal) return;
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

// A violated relation of the options (model/field_relations.h) in the config's
// terms: each field named by the key that writes it, the values in the unit of
// the key of the constrained field (with that unit when a bound comes from a
// key of another unit), reported against that key, or against the key of
// another field of the relation when only that one was given.
[[noreturn]] void fail_relation(const Reader& r, const FieldRelationError& e) {
  const KeySpec* own = find_key_of_field(e.field());
  std::string key = own != nullptr ? own->name : e.field();
  if (!r.given(key)) {
    for (const std::string& path : e.relation().paths()) {
      const KeySpec* spec = find_key_of_field(path);
      if (spec != nullptr && r.given(spec->name)) {
        key = spec->name;
        break;
      }
    }
  }
  const double scale = own != nullptr ? own->si_scale : 1.0;
  RelationWording wording;
  wording.name = [](const std::string& path) {
    const KeySpec* spec = find_key_of_field(path);
    return spec != nullptr ? spec->name : path;
  };
  wording.number = [own, scale](const FieldSum& quantity, double value) {
    std::string text = ten_digits(value / scale);
    for (const std::string& path : quantity.paths()) {
      const KeySpec* spec = find_key_of_field(path);
      if (own != nullptr && spec != nullptr && spec->unit != own->unit) {
        return text + " " + own->unit;
      }
    }
    return text;
  };
  r.fail(key, "is out of range: " + e.compared(wording) + "must be " + e.allowed(wording));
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
  check_thermal(r, o);
  check_crank(r, o);
  check_lubricant(r, o);
  check_surface(r, o);
  check_numerics(r, o);
  check_pressure(r, config, o);
  // The model's checks: a violated relation between fields is worded in the
  // keys; anything else they catch that the checks above did not is reported
  // against the config as a whole.
  try {
    o.validate();
  } catch (const FieldRelationError& e) {
    fail_relation(r, e);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(r.source() + ": " + e.what());
  }
  check_ideal_cycle(r, o);
  return o;
}

namespace {

// The keys of a config that its run does not read because a later layer
// replaced them, and pressure.table unless the pressure source is a table.
std::vector<std::string> overridden_keys(const ModelConfig& config) {
  const Reader r(config);
  std::vector<std::string> keys;
  if (thesis_grid(r)) {
    keys = {"numerics.axial_nodes", "numerics.circumferential_nodes"};
  } else if (r.text("numerics.grid") == "thesis") {
    keys.emplace_back("numerics.grid");
  }
  if (r.given("lubricant.temperature_C")) {
    if (viscosity_from_temperature(r)) {
      keys.emplace_back("lubricant.viscosity_Pa_s");
    } else {
      keys.emplace_back("lubricant.temperature_C");
      keys.insert(keys.end(), std::begin(kSheet), std::end(kSheet));
    }
  }
  if (r.text("pressure.source") != "table") keys.emplace_back("pressure.table");
  return keys;
}

// Whether a value the options hold is one the key could be given: a number in
// the key's own range, a non-empty text (zero or empty stand for "none").
bool is_key_value(const KeySpec& spec, const KeyValue& value) {
  if (const auto* text = std::get_if<std::string>(&value)) return !text->empty();
  double number = 0.0;
  if (const auto* real = std::get_if<double>(&value)) number = *real;
  if (const auto* integer = std::get_if<std::int64_t>(&value)) {
    number = static_cast<double>(*integer);
  }
  if (std::holds_alternative<bool>(value)) return true;
  return !spec.range.alone || spec.range.contains(number);
}

}  // namespace

ModelConfig effective_config(const ModelConfig& config) {
  const std::vector<std::string> dropped = overridden_keys(config);
  ModelConfig one(config.source());
  one.pressure_table = config.pressure_table;
  one.pressure_table_path = config.pressure_table_path;
  one.pressure_table_read_for = config.pressure_table_read_for;
  one.source_dir = config.source_dir;
  for (const auto& [key, given] : config.values()) {
    if (std::find(dropped.begin(), dropped.end(), key) != dropped.end()) continue;
    KeyValue value = given.value;
    if (key == "pressure.table" && !config.pressure_table_path.empty()) {
      value = std::filesystem::absolute(config.pressure_table_path).lexically_normal().string();
    }
    one.set(key, std::move(value), given.origin);
  }
  return one;
}

std::vector<ResolvedKey> resolved_keys(const ModelConfig& config) {
  const PistonModelOptions options = build_options(config);
  const ModelConfig one = effective_config(config);
  std::vector<ResolvedKey> keys;
  for (const KeySpec& spec : key_registry()) {
    ResolvedKey key{&spec, std::nullopt, false};
    if (const GivenValue* given = one.find(spec.name)) {
      key.value = given->value;
      key.given = true;
    } else if (spec.required.empty() && !spec.default_text.starts_with("none")) {
      KeyValue value = spec.read(options);
      if (is_key_value(spec, value)) key.value = std::move(value);
    }
    keys.push_back(std::move(key));
  }
  return keys;
}

}  // namespace pistonopt
