// The config keys of one piston simulation, each declared once: dotted name,
// type, unit and its SI scale, allowed range or choices, when it is required,
// its default, a one-line doc and how it writes and reads PistonModelOptions.
// The TOML loader, --set, design variables, best.toml, the "did you mean"
// hints and docs/configuration.md (`pistonopt keys --markdown`) all come from
// this table; a single-key range is checked here and nowhere else in the
// config layer, a range set by other keys is a relation of the model's options
// (piston_model_relations, model/field_relations.h) that the allowed text
// states and build_options words in the keys' units, both by the fields each
// key writes. Engineering units exist
// only in the keys (`clearance_um`); `write` converts to SI, `read` back to
// the key's unit.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "model/piston_options.h"

namespace pistonopt {

// Any problem with a configuration: what() names the source (file, line or
// --set), the key, the value and what is allowed.
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(const std::string& message, std::string key = {})
      : std::runtime_error(message), key_(std::move(key)) {}
  // The offending dotted key; empty when the problem is not about one key.
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

enum class KeyType { real, integer, boolean, text };
const char* to_string(KeyType type);  // "float", "integer", "boolean", "string"

// A key's value in its config unit. A real key holds a double, an integer key
// an int64_t, a boolean key a bool, a text key a string.
using KeyValue = std::variant<double, std::int64_t, bool, std::string>;
// TOML-like text of a value: 3.5, 33, true, "table".
std::string to_text(const KeyValue& value);

// Allowed values of a number, in the key's unit.
struct KeyRange {
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  bool lower_open = false;
  bool upper_open = false;
  // How the range reads ("> 0", "in (0, 10]"); empty: generated from the bounds.
  std::string text;
  // false: the range depends on other keys; the relations of the fields state
  // it (KeySpec::relations) and check it with the whole config
  // (build_options); the bounds above are then not used.
  bool alone = true;

  bool contains(double value) const;
  // The range as text; empty when it depends on other keys.
  std::string describe() const;
};

struct KeySpec {
  std::string name;  // dotted, the unit as suffix: "piston.clearance_um"
  KeyType type = KeyType::real;
  std::string unit;                  // the key's unit ("mm", "um", "bar", "-")
  double si_scale = 1.0;             // value in SI = value in the key's unit x si_scale
  KeyRange range;                    // real and integer keys
  std::vector<std::string> choices;  // text keys with a fixed set of values
  std::string required;              // empty: optional; "always"; or "when <condition>"
  std::string default_text;          // the default when it is derived from other keys
  std::string doc;                   // one line: what the value means
  // The band of values hermetic-compressor pistons use, in the key's unit, if
  // stated: a value outside it is accepted with a warning (plausibility.h).
  std::optional<std::pair<double, double>> typical;
  // Writes a value (type and range checked) into the options, in SI.
  std::function<void(PistonModelOptions&, const KeyValue&)> write;
  // The options' value in the key's unit.
  std::function<KeyValue(const PistonModelOptions&)> read;
  // The member paths of the fields `write` sets ("piston.clearance_m"); empty
  // for a key build_options interprets (a preset, a path).
  std::vector<std::string> fields;
  // What the relations between fields (piston_model_relations) allow the
  // fields this key writes, without values and named in keys, "; " between
  // them: "in (0, piston.length_mm)"; empty when none constrains them.
  // key_registry() states it from the relations.
  std::string relations;

  std::string section() const { return name.substr(0, name.find('.')); }
  // The range and the relations, or the choices, as text.
  std::string allowed() const;
  // The default as text: default_text, or read() of default options; empty
  // when the key is required.
  std::string default_value() const;
  // What applies when the key is not given: "required", "required when ...",
  // or the default.
  std::string when_not_given() const;
};

// The KeyType a value holds (an int64_t: integer, a double: real, ...).
KeyType type_of(const KeyValue& value);

// Every key, in documentation order (section by section).
const std::vector<KeySpec>& key_registry();
const KeySpec* find_key(std::string_view name);  // nullptr if unknown
// The key that writes the field at this member path; nullptr if none.
const KeySpec* find_key_of_field(std::string_view path);
std::vector<std::string> key_names();
std::vector<std::string> section_names();

// The registry as Markdown: one table per section (docs/configuration.md).
std::string registry_markdown();

}  // namespace pistonopt
