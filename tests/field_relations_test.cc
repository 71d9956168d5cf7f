// The relations between fields of PistonModelOptions (model/field_relations.h):
// each is violated once through a config, which must name the config key and
// the values in config units, and once through the SI options, which must name
// the SI field; every relation of the table is among the cases, every field a
// relation names is written by exactly one config key, and the allowed text of
// each key states the relations on its fields in keys.
#include "model/field_relations.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "model/cylinder_pressure.h"
#include "model/kinematics.h"
#include "model/piston_options.h"
#include "optim/key_registry.h"
#include "optim/model_config.h"

namespace pistonopt {
namespace {

// The required keys of the base case, each on its own line of "case.toml".
ModelConfig minimal_config() {
  const std::vector<std::pair<std::string, KeyValue>> values = {
      {"piston.diameter_mm", 25.40},
      {"piston.length_mm", 16.57},
      {"piston.mass_kg", 0.031},
      {"piston.cm_from_skirt_mm", 8.965},
      {"piston.wristpin_from_skirt_mm", 6.665},
      {"piston.clearance_um", 3.0},
      {"groove.edge_from_skirt_mm", 7.04},
      {"groove.width_mm", 2.82},
      {"crank.speed_rpm", 3000.0},
      {"crank.radius_mm", 11.40},
      {"crank.rod_length_mm", 47.00},
      {"crank.offset_mm", 2.7},
      {"crank.rod_mass_kg", 0.027},
      {"lubricant.viscosity_Pa_s", 0.002},
      {"pressure.shell_bar", 0.624},
      {"pressure.discharge_bar", 7.6},
  };
  ModelConfig config("case.toml");
  int line = 1;
  for (const auto& [key, value] : values) {
    config.set(key, value, "case.toml:" + std::to_string(line++));
  }
  return config;
}

// A relation as text, to tell the relations of the table apart.
std::string signature(const FieldRelation& r) {
  std::ostringstream s;
  s << r.field << " |";
  for (const auto& path : r.value.paths()) s << " " << path;
  for (const auto& bound : r.bounds) {
    s << " | " << static_cast<int>(bound.comparison) << " " << bound.quantity.constant;
    for (const auto& path : bound.quantity.paths()) s << " " << path;
  }
  for (const auto& read : r.reads) s << " | " << read;
  s << " | " << r.condition << " | " << r.note;
  return s.str();
}

struct RelationCase {
  const char* name;
  // Set after the minimal config, as --set KEY=VALUE.
  std::vector<std::pair<std::string, KeyValue>> config_edits;
  std::string key;                       // the ConfigError's key
  std::vector<std::string> config_text;  // substrings of the config message
  std::function<void(PistonModelOptions&)> si_edit;
  std::string field;                 // FieldRelationError::field()
  std::vector<std::string> si_text;  // substrings of validate()'s message
};

const std::vector<RelationCase>& cases() {
  using O = PistonModelOptions;
  constexpr double deg = std::numbers::pi / 180.0;
  static const std::vector<RelationCase> list = {
      {"centre of mass beyond the head end",
       {{"piston.cm_from_skirt_mm", 17.0}},
       "piston.cm_from_skirt_mm",
       {"--set piston.cm_from_skirt_mm=17: piston.cm_from_skirt_mm = 17 is out of range: must be "
        "inside (0, piston.length_mm = 16.57)"},
       [](O& o) { o.piston.cm_from_skirt_m = 17e-3; },
       "piston.cm_from_skirt_m",
       {"PistonModelOptions.piston.cm_from_skirt_m = 0.017 is invalid: must be inside (0, "
        "piston.length_m = 0.01657)"}},
      {"wristpin at the skirt end",
       {{"piston.wristpin_from_skirt_mm", 0.0}},
       "piston.wristpin_from_skirt_mm",
       {"piston.wristpin_from_skirt_mm = 0 is out of range: must be inside (0, piston.length_mm = "
        "16.57)"},
       [](O& o) { o.piston.wristpin_from_skirt_m = 0.0; },
       "piston.wristpin_from_skirt_m",
       {"piston.wristpin_from_skirt_m = 0 is invalid: must be inside (0, piston.length_m = "
        "0.01657)"}},
      {"clearance beyond the radius",
       {{"piston.clearance_um", 13000.0}},
       "piston.clearance_um",
       {"piston.clearance_um = 13000 is out of range: must be inside (0, piston.diameter_mm / 2 = "
        "12700 um) (less than the piston radius)"},
       [](O& o) { o.piston.clearance_m = 13e-3; },
       "piston.clearance_m",
       {"piston.clearance_m = 0.013 is invalid: must be inside (0, piston.diameter_m / 2 = 0.0127)",
        "piston radius"}},
      {"groove beyond the head end",
       {{"groove.edge_from_skirt_mm", 20.0}},
       "groove.edge_from_skirt_mm",
       {"groove.edge_from_skirt_mm = 20 is out of range: must be inside (0, piston.length_mm = "
        "16.57) (the skirt land must have a positive length)"},
       [](O& o) { o.groove.edge_from_skirt_m = 20e-3; },
       "groove.edge_from_skirt_m",
       {"groove.edge_from_skirt_m = 0.02 is invalid: must be inside (0, piston.length_m = "
        "0.01657)"}},
      {"negative groove width",
       {{"groove.width_mm", -1.0}},
       "groove.width_mm",
       {"groove.width_mm = -1 is out of range: must be > 0"},
       [](O& o) { o.groove.width_m = -1e-3; },
       "groove.width_m",
       {"PistonModelOptions.groove.width_m = -0.001 is invalid: must be > 0"}},
      {"groove reaching the head end",
       {{"groove.edge_from_skirt_mm", 15.0}},
       "groove.width_mm",
       {"case.toml:8: groove.width_mm = 2.82 is out of range: groove.edge_from_skirt_mm + "
        "groove.width_mm = 17.82 must be < piston.length_mm = 16.57 (the groove must not reach "
        "the head end)"},
       [](O& o) { o.groove.edge_from_skirt_m = 15e-3; },
       "groove.width_m",
       {"groove.width_m = 0.00282 is invalid: groove.edge_from_skirt_m + groove.width_m = ",
        " must be < piston.length_m = 0.01657"}},
      {"bore shorter than the piston",
       {{"bore.length_mm", 15.0}},
       "bore.length_mm",
       {"bore.length_mm = 15 is out of range: must be >= piston.length_mm = 16.57 when given (the "
        "whole piston is in the bore at top dead centre)"},
       [](O& o) { o.bore.length_m = 15e-3; },
       "bore.length_m",
       {"bore.length_m = 0.015 is invalid: must be >= piston.length_m = 0.01657"}},
      {"bore shorter than the stroke",
       {{"bore.length_mm", 20.0}},
       "bore.length_mm",
       {"bore.length_mm = 20 is out of range: must be longer than the stroke (22.84",
        "part of the piston stays in the bore at bottom dead centre"},
       [](O& o) { o.bore.length_m = 20e-3; },
       "bore.length_m",
       {"bore.length_m = 0.02 is invalid: must be longer than the stroke"}},
      {"combined roughness contradicting the two",
       {{"surface.roughness_um", 0.36},
        {"surface.piston_roughness_um", 0.3},
        {"surface.bore_roughness_um", 0.4}},
       "surface.roughness_um",
       {"surface.roughness_um = 0.36 is out of range: must be "
        "sqrt(surface.piston_roughness_um^2 + surface.bore_roughness_um^2) = 0.5 within 0.1 % "
        "when surface.piston_roughness_um and surface.bore_roughness_um are given"},
       [](O& o) {
         o.surface.piston_roughness_m = 0.3e-6;
         o.surface.bore_roughness_m = 0.4e-6;
       },
       "surface.roughness_m",
       {"surface.roughness_m = 3.6e-07 is invalid: must be sqrt(surface.piston_roughness_m^2 + "
        "surface.bore_roughness_m^2) = ",
        " within 0.1 %"}},
      {"two axial nodes",
       {{"numerics.axial_nodes", std::int64_t{2}}},
       "numerics.axial_nodes",
       {"numerics.axial_nodes = 2 is out of range: must be in [3, 2001]"},
       [](O& o) { o.numerics.axial_nodes = 2; },
       "numerics.axial_nodes",
       {"numerics.axial_nodes = 2 is invalid: must be in [3, 2001]"}},
      {"three axial nodes with a groove",
       {{"numerics.axial_nodes", std::int64_t{3}}},
       "numerics.axial_nodes",
       {"numerics.axial_nodes = 3 is out of range: must be in [4, 2001] with a groove (both piston "
        "ends and both groove edges are nodes)"},
       [](O& o) { o.numerics.axial_nodes = 3; },
       "numerics.axial_nodes",
       {"numerics.axial_nodes = 3 is invalid: must be in [4, 2001] with a groove"}},
      {"skirt land taking every interval",
       {{"numerics.axial_nodes", std::int64_t{9}},
        {"numerics.skirt_land_intervals", std::int64_t{7}}},
       "numerics.skirt_land_intervals",
       {"numerics.skirt_land_intervals = 7 is out of range: must be in [0, numerics.axial_nodes - "
        "3 = 6] with a groove"},
       [](O& o) {
         o.numerics.axial_nodes = 9;
         o.numerics.skirt_land_intervals = 7;
       },
       "numerics.skirt_land_intervals",
       {"numerics.skirt_land_intervals = 7 is invalid: must be in [0, numerics.axial_nodes - 3 = "
        "6] with a groove"}},
      {"negative skirt land intervals without a groove",
       {{"groove.enabled", false}, {"numerics.skirt_land_intervals", std::int64_t{-1}}},
       "numerics.skirt_land_intervals",
       {"numerics.skirt_land_intervals = -1 is out of range: must be >= 0"},
       [](O& o) {
         o.groove.enabled = false;
         o.numerics.skirt_land_intervals = -1;
       },
       "numerics.skirt_land_intervals",
       {"numerics.skirt_land_intervals = -1 is invalid: must be >= 0"}},
      {"a grid too large for memory",
       {{"numerics.axial_nodes", std::int64_t{2001}},
        {"numerics.circumferential_nodes", std::int64_t{2001}}},
       "numerics.axial_nodes",
       {"numerics.axial_nodes = 2001 is out of range: must be small enough for the grid to need at "
        "most 8 GiB (2001 x 2001 nodes need about"},
       [](O& o) {
         o.numerics.axial_nodes = 2001;
         o.numerics.circumferential_nodes = 2001;
       },
       "numerics.axial_nodes",
       {"numerics.axial_nodes = 2001 is invalid: must be small enough for the grid to need at most "
        "8 GiB (2001 x 2001 nodes"}},
      {"step not dividing 360",
       {{"numerics.step_deg", 0.7}},
       "numerics.step_deg",
       {"numerics.step_deg = 0.7 is out of range: must be a divisor of 360 deg (360 deg / step = "
        "514.2857143 is not an integer"},
       [=](O& o) { o.numerics.step_rad = 0.7 * deg; },
       "numerics.step_rad",
       {"PistonModelOptions.numerics.step_rad = ", " is invalid: must be a divisor of 360 deg"}},
      {"rod too short to turn",
       {{"crank.rod_length_mm", 10.0}},
       "crank.rod_length_mm",
       {"crank.rod_length_mm = 10 is out of range: must be > crank.radius_mm + |crank.offset_mm| = "
        "14.1 (the crank must turn through 360 deg)"},
       [](O& o) { o.crank.rod_length_m = 10e-3; },
       "crank.rod_length_m",
       {"PistonModelOptions.crank.rod_length_m = 0.01 is invalid: must be > crank.crank_radius_m + "
        "|crank.offset_m| = "}},
      {"rod centre of mass beyond the rod",
       {{"crank.rod_cm_from_big_end_mm", 50.0}},
       "crank.rod_cm_from_big_end_mm",
       {"crank.rod_cm_from_big_end_mm = 50 is out of range: must be in [0, crank.rod_length_mm = "
        "47]"},
       [](O& o) { o.crank.rod_cm_from_big_end_m = 50e-3; },
       "crank.rod_cm_from_big_end_m",
       {"crank.rod_cm_from_big_end_m = 0.05 is invalid: must be in [0, crank.rod_length_m = "
        "0.047]"}},
      {"discharge below the shell",
       {{"pressure.discharge_bar", 0.5}},
       "pressure.discharge_bar",
       {"pressure.discharge_bar = 0.5 is out of range: must be > pressure.shell_bar = 0.624"},
       [](O& o) { o.pressure.ideal.discharge_Pa = 0.5e5; },
       "pressure.ideal.discharge_Pa",
       {"PistonModelOptions.pressure.ideal.discharge_Pa = 50000 is invalid: must be > "
        "pressure.ideal.suction_Pa = 62400"}},
      {"suction valve drop beyond the shell pressure",
       {{"pressure.suction_valve_drop_bar", 0.7}},
       "pressure.suction_valve_drop_bar",
       {"pressure.suction_valve_drop_bar = 0.7 is out of range: must be in [0, pressure.shell_bar "
        "= 0.624)"},
       [](O& o) { o.pressure.ideal.suction_valve_drop_Pa = 0.7e5; },
       "pressure.ideal.suction_valve_drop_Pa",
       {"pressure.ideal.suction_valve_drop_Pa = 70000 is invalid: must be in [0, "
        "pressure.ideal.suction_Pa = 62400)"}},
      {"barrel crowned beyond the head end",
       {{"profile.barrel_um", 2.0}, {"profile.barrel_from_skirt_mm", 20.0}},
       "profile.barrel_from_skirt_mm",
       {"profile.barrel_from_skirt_mm = 20 is out of range: must be in [0, piston.length_mm = "
        "16.57] when profile.barrel_um > 0"},
       [](O& o) {
         o.profile.barrel_m = 2e-6;
         o.profile.barrel_from_skirt_m = 20e-3;
       },
       "profile.barrel_from_skirt_m",
       {"profile.barrel_from_skirt_m = 0.02 is invalid: must be in [0, piston.length_m = "
        "0.01657]"}},
      {"a piston too hot for its bore",
       {{"thermal.piston_temperature_C", 265.0},
        {"thermal.bore_temperature_C", 60.0},
        {"thermal.reference_temperature_C", 20.0},
        {"thermal.piston_expansion_per_K", 11e-6},
        {"thermal.bore_expansion_per_K", 11e-6}},
       "thermal.piston_temperature_C",
       {"thermal.piston_temperature_C = 265 is out of range: must be low enough for the hot piston "
        "to fit the hot bore (the running clearance is -25.6385 um"},
       [](O& o) { o.thermal = {true, 265.0, 60.0, 20.0, 11e-6, 11e-6, 0.0}; },
       "thermal.piston_temperature_C",
       {"thermal.piston_temperature_C = 265 is invalid: must be low enough for the hot piston to "
        "fit the hot bore",
        "the clearance closes"}},
  };
  return list;
}

TEST(FieldRelations, AConfigViolatingARelationNamesTheKeyInConfigUnits) {
  for (const RelationCase& c : cases()) {
    SCOPED_TRACE(c.name);
    ModelConfig config = minimal_config();
    for (const auto& [key, value] : c.config_edits) {
      config.set(key, value, "--set " + key + "=" + to_text(value), true);
    }
    try {
      (void)build_options(config);
      ADD_FAILURE() << "no ConfigError";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.key(), c.key) << e.what();
      for (const auto& text : c.config_text) {
        EXPECT_NE(std::string(e.what()).find(text), std::string::npos)
            << "message: " << e.what() << "\nexpected to contain: " << text;
      }
    }
  }
}

TEST(FieldRelations, TheSameViolationOfTheOptionsNamesTheSIField) {
  std::set<std::string> violated;
  for (const RelationCase& c : cases()) {
    SCOPED_TRACE(c.name);
    PistonModelOptions o;
    c.si_edit(o);
    try {
      o.validate();
      ADD_FAILURE() << "validate() accepted it";
    } catch (const FieldRelationError& e) {
      EXPECT_EQ(e.owner(), "PistonModelOptions");
      EXPECT_EQ(e.field(), c.field) << e.what();
      for (const auto& text : c.si_text) {
        EXPECT_NE(std::string(e.what()).find(text), std::string::npos)
            << "message: " << e.what() << "\nexpected to contain: " << text;
      }
      violated.insert(signature(e.relation()));
    }
  }
  for (const FieldRelation& relation : piston_model_relations()) {
    EXPECT_TRUE(violated.count(signature(relation)) == 1)
        << "no case violates the relation " << signature(relation);
  }
}

TEST(FieldRelations, EveryFieldOfARelationIsWrittenByExactlyOneKey) {
  for (const FieldRelation& relation : piston_model_relations()) {
    for (const std::string& path : relation.paths()) {
      SCOPED_TRACE(signature(relation) + ": " + path);
      int keys = 0;
      for (const KeySpec& spec : key_registry()) {
        for (const std::string& field : spec.fields) keys += field == path ? 1 : 0;
      }
      EXPECT_EQ(keys, 1);
      ASSERT_NE(find_key_of_field(path), nullptr);
    }
  }
}

TEST(FieldRelations, EveryKeyWhoseRangeDependsOnOtherKeysIsTheFieldOfARelation) {
  const std::vector<FieldRelation> relations = piston_model_relations();
  for (const KeySpec& spec : key_registry()) {
    if (spec.range.alone || spec.type == KeyType::text || spec.type == KeyType::boolean) continue;
    SCOPED_TRACE(spec.name);
    bool found = false;
    for (const FieldRelation& relation : relations) {
      for (const std::string& field : spec.fields) found = found || relation.field == field;
    }
    EXPECT_TRUE(found) << "its range depends on other keys, but no relation constrains it";
  }
}

TEST(FieldRelations, TheErrorCarriesTheFieldsAndValues) {
  PistonModelOptions o;
  o.piston.cm_from_skirt_m = 17e-3;
  try {
    o.validate();
    FAIL() << "validate() accepted it";
  } catch (const std::invalid_argument& plain) {
    const auto* e = dynamic_cast<const FieldRelationError*>(&plain);
    ASSERT_NE(e, nullptr);
    EXPECT_EQ(e->field(), "piston.cm_from_skirt_m");
    EXPECT_EQ(e->field_value(), 17e-3);
    EXPECT_EQ(e->value(), 17e-3);
    ASSERT_EQ(e->relation().bounds.size(), 2u);
    EXPECT_EQ(e->relation().bounds[1].quantity.paths(),
              std::vector<std::string>{"piston.length_m"});
    EXPECT_EQ(e->bound_values()[1], o.piston.length_m);
  }
}

TEST(FieldRelations, ANestedStructNamesItsOwnFields) {
  SliderCrankOptions crank;
  crank.rod_length_m = 10e-3;
  try {
    crank.validate();
    FAIL() << "validate() accepted it";
  } catch (const FieldRelationError& e) {
    EXPECT_EQ(e.owner(), "SliderCrankOptions");
    EXPECT_EQ(e.field(), "rod_length_m");
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("SliderCrankOptions.rod_length_m = 0.01 is invalid: must be > "
                            "crank_radius_m + |offset_m| = ",
                            0),
              0u)
        << message;
  }
  IdealCycleOptions ideal;
  ideal.suction_valve_drop_Pa = -1.0;
  try {
    ideal.validate();
    FAIL() << "validate() accepted it";
  } catch (const FieldRelationError& e) {
    EXPECT_EQ(std::string(e.what()),
              "IdealCycleOptions.suction_valve_drop_Pa = -1 is invalid: must be in [0, suction_Pa "
              "= 62400)");
  }
}

TEST(FieldRelations, TheStatementWithoutValuesNamesEachFieldAndConstant) {
  const RelationWording si = FieldRelationError::si_wording();
  const auto constant = [&](double c) { return si.number(FieldSum{}, c); };
  const auto statement = [&](const std::string& field, std::size_t index) {
    std::size_t seen = 0;
    for (const FieldRelation& relation : piston_model_relations()) {
      if (relation.field == field && seen++ == index) return relation.text(si.name, constant);
    }
    ADD_FAILURE() << "no relation " << index << " on " << field;
    return std::string();
  };
  EXPECT_EQ(statement("piston.cm_from_skirt_m", 0), "in (0, piston.length_m)");
  EXPECT_EQ(statement("piston.clearance_m", 0),
            "in (0, piston.diameter_m / 2) (less than the piston radius)");
  EXPECT_EQ(statement("groove.width_m", 1),
            "groove.edge_from_skirt_m + groove.width_m < piston.length_m (the groove must not "
            "reach the head end)");
  EXPECT_EQ(statement("crank.rod_length_m", 0),
            "> crank.crank_radius_m + |crank.offset_m| (the crank must turn through 360 deg)");
  EXPECT_EQ(statement("numerics.skirt_land_intervals", 0),
            "in [0, numerics.axial_nodes - 3] with a groove");
  EXPECT_EQ(statement("numerics.axial_nodes", 2),
            "small enough with numerics.circumferential_nodes for the grid to need at most 8 GiB");
  EXPECT_EQ(statement("pressure.ideal.suction_valve_drop_Pa", 0),
            "in [0, pressure.ideal.suction_Pa)");
}

// The allowed text of a key comes from the relations on the fields it writes:
// it names every other key those relations read, and a key whose range depends
// on other keys has one.
TEST(FieldRelations, TheAllowedTextOfAKeyNamesTheKeysItsRelationsRead) {
  const std::vector<FieldRelation> relations = piston_model_relations();
  for (const KeySpec& spec : key_registry()) {
    SCOPED_TRACE(spec.name + ": " + spec.allowed());
    int own = 0;
    for (const FieldRelation& relation : relations) {
      bool constrains = false;
      for (const std::string& field : spec.fields)
        constrains = constrains || field == relation.field;
      if (!constrains) continue;
      ++own;
      for (const std::string& path : relation.paths()) {
        const KeySpec* other = find_key_of_field(path);
        ASSERT_NE(other, nullptr) << path;
        if (other->name == spec.name) continue;
        EXPECT_NE(spec.allowed().find(other->name), std::string::npos)
            << "does not name " << other->name << " (" << path << ")";
      }
    }
    EXPECT_EQ(own > 0, !spec.relations.empty());
    if (!spec.range.alone) {
      EXPECT_GT(own, 0) << "its range depends on other keys";
    }
  }
}

TEST(FieldRelations, TheAllowedTextOfAKeyKeepsItsOwnRangeAndStatesItsRelationsInKeys) {
  const auto allowed = [](const std::string& key) {
    const KeySpec* spec = find_key(key);
    return spec != nullptr ? spec->allowed() : "unknown key " + key;
  };
  EXPECT_EQ(allowed("piston.cm_from_skirt_mm"), "in (0, piston.length_mm)");
  EXPECT_EQ(allowed("crank.rod_length_mm"),
            "> crank.radius_mm + |crank.offset_mm| (the crank must turn through 360 deg)");
  EXPECT_EQ(allowed("numerics.skirt_land_intervals"),
            "in [0, numerics.axial_nodes - 3] with a groove; >= 0");
  EXPECT_EQ(allowed("numerics.axial_nodes").rfind("in [3, 2001]; in [4, 2001] with a groove", 0),
            0u);
  EXPECT_EQ(allowed("pressure.suction_valve_drop_bar"), "in [0, pressure.shell_bar)");
  // A key with a range of its own and a relation: both.
  EXPECT_EQ(allowed("numerics.step_deg"), "in [0.0036, 10]; a divisor of 360 deg");
  // A key no relation constrains: its range alone.
  EXPECT_EQ(allowed("numerics.circumferential_nodes"), "in [3, 2001]");
}

}  // namespace
}  // namespace pistonopt
