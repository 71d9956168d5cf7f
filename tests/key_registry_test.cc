// The key registry: every key reads back what it writes, in its own unit, and
// writes its own field only; ranges and choices are enforced when a value is
// set; the docs line of every key is complete.
#include "optim/key_registry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "optim/model_config.h"

namespace pistonopt {
namespace {

// A value of the key's type inside its range, different from the default.
KeyValue probe_value(const KeySpec& spec) {
  switch (spec.type) {
    case KeyType::real: {
      const KeyValue current = spec.read(PistonModelOptions{});
      double v = std::get<double>(current) * 1.25 + 0.125;
      if (spec.range.alone && !spec.range.contains(v)) {
        v = std::isinf(spec.range.upper) ? spec.range.lower + 1.0
                                         : 0.5 * (spec.range.lower + spec.range.upper);
      }
      return v;
    }
    case KeyType::integer: {
      const auto v = std::get<std::int64_t>(spec.read(PistonModelOptions{}));
      return v + 1;
    }
    case KeyType::boolean:
      return !std::get<bool>(spec.read(PistonModelOptions{}));
    case KeyType::text: {
      const std::string current = std::get<std::string>(spec.read(PistonModelOptions{}));
      for (const auto& choice : spec.choices) {
        if (choice != current) return choice;
      }
      return current;
    }
  }
  return {};
}

bool same(const KeyValue& a, const KeyValue& b) {
  if (a.index() != b.index()) return false;
  if (const double* x = std::get_if<double>(&a)) {
    const double y = std::get<double>(b);
    return std::abs(*x - y) <= 4e-16 * std::max(std::abs(*x), std::abs(y));
  }
  return a == b;
}

// Keys that hold no field of their own: a preset and a path (build_options
// interprets them). The roughness keys are coupled through their read (sigma
// split equally); the loop below allows for that.
bool interpreted(const KeySpec& spec) {
  return spec.name == "numerics.grid" || spec.name == "pressure.table";
}

TEST(KeyRegistry, EachKeyReadsBackWhatItWritesAndTouchesNoOtherKey) {
  for (const KeySpec& spec : key_registry()) {
    if (interpreted(spec)) continue;
    SCOPED_TRACE(spec.name);
    PistonModelOptions o;
    const KeyValue value = probe_value(spec);
    ASSERT_FALSE(same(value, spec.read(o))) << "the probe equals the default";
    spec.write(o, value);
    EXPECT_TRUE(same(spec.read(o), value)) << to_text(spec.read(o)) << " vs " << to_text(value);
    for (const KeySpec& other : key_registry()) {
      if (&other == &spec || interpreted(other)) continue;
      const bool coupled = spec.section() == "surface" && other.section() == "surface" &&
                           spec.name.find("roughness") != std::string::npos &&
                           other.name.find("roughness") != std::string::npos;
      if (coupled) continue;
      EXPECT_TRUE(same(other.read(o), other.read(PistonModelOptions{})))
          << "writing " << spec.name << " changed " << other.name;
    }
  }
}

TEST(KeyRegistry, RealKeysConvertToSIByTheirScale) {
  PistonModelOptions o;
  find_key("piston.clearance_um")->write(o, 4.5);
  EXPECT_EQ(o.piston.clearance_m, 4.5e-6);
  find_key("crank.speed_rpm")->write(o, 3000.0);
  EXPECT_DOUBLE_EQ(o.crank.speed_rad_s, 100.0 * M_PI);
  find_key("pressure.shell_bar")->write(o, 0.624);
  EXPECT_DOUBLE_EQ(o.pressure.shell_Pa, 62400.0);
  find_key("numerics.step_deg")->write(o, 0.5);
  EXPECT_DOUBLE_EQ(o.numerics.step_rad, M_PI / 360.0);
  for (const KeySpec& spec : key_registry()) {
    if (spec.type != KeyType::real) continue;
    SCOPED_TRACE(spec.name);
    if (spec.unit != "-") {
      EXPECT_EQ(spec.name.substr(spec.name.size() - spec.unit.size()), spec.unit);
    }
    const double expected = spec.unit == "mm"      ? 1e-3
                            : spec.unit == "um"    ? 1e-6
                            : spec.unit == "bar"   ? 1e5
                            : spec.unit == "deg"   ? M_PI / 180.0
                            : spec.unit == "rpm"   ? M_PI / 30.0
                            : spec.unit == "mm2_s" ? 1e-6
                                                   : 1.0;
    EXPECT_DOUBLE_EQ(spec.si_scale, expected);
  }
}

TEST(KeyRegistry, SettingChecksTypeRangeAndChoices) {
  ModelConfig c("test");
  EXPECT_NO_THROW(c.set("piston.clearance_um", std::int64_t{3}, "here"));
  EXPECT_EQ(std::get<double>(c.find("piston.clearance_um")->value), 3.0);  // integer as real
  const auto message = [&c](const std::string& key, KeyValue v) -> std::string {
    try {
      c.set(key, std::move(v), "here");
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.key(), key);
      return e.what();
    }
    return "accepted";
  };
  EXPECT_EQ(message("numerics.film_floor_fraction", 0.6),
            "here: numerics.film_floor_fraction = 0.6 is out of range: must be in (0, 0.5]");
  EXPECT_EQ(message("numerics.film_floor_fraction", 0.5), "accepted");  // closed upper end
  EXPECT_EQ(message("model.patch_half_angle_deg", 0.0),
            "here: model.patch_half_angle_deg = 0 is out of range: must be in (0, 90]");
  EXPECT_EQ(message("numerics.max_cycles", std::int64_t{0}),
            "here: numerics.max_cycles = 0 is out of range: must be in [1, 1000000]");
  EXPECT_EQ(message("numerics.axial_nodes", 3.5),
            "here: wrong type for numerics.axial_nodes: got float 3.5, expected integer");
  EXPECT_EQ(message("model.reynolds", std::string("rough")),
            "here: model.reynolds = \"rough\" is not allowed: must be one of \"standard\", "
            "\"average\"");
  EXPECT_EQ(message("lubricant.viscosity_Pa_s", std::nan("")),
            "here: lubricant.viscosity_Pa_s = nan is not allowed: must be a finite number");
  EXPECT_NE(message("piston.clearence_um", 3.0).find("did you mean piston.clearance_um"),
            std::string::npos);
}

TEST(KeyRegistry, EveryKeyIsDocumentedOnceWithinItsSection) {
  std::set<std::string> names;
  std::string previous_section;
  std::set<std::string> finished_sections;
  for (const KeySpec& spec : key_registry()) {
    SCOPED_TRACE(spec.name);
    EXPECT_TRUE(names.insert(spec.name).second) << "declared twice";
    EXPECT_FALSE(spec.doc.empty());
    EXPECT_FALSE(spec.allowed().empty());
    EXPECT_TRUE(spec.write && spec.read);
    if (spec.required.empty()) {
      EXPECT_FALSE(spec.default_value().empty());
    }
    if (spec.section() != previous_section) {
      EXPECT_FALSE(finished_sections.count(spec.section())) << "section split in two";
      finished_sections.insert(previous_section);
      previous_section = spec.section();
    }
  }
  EXPECT_NE(registry_markdown().find("| `piston.clearance_um` | float | um | x 1e-06 |"),
            std::string::npos);
}

}  // namespace
}  // namespace pistonopt
