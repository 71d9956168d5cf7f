// A model config as typed values: the keys given (in their config units, each
// checked against the key registry when set) and the pressure table's samples.
// The app's loader fills it once from the TOML file and --set; a design is a
// copy with the design variables set. build_options turns it into the model's
// SI options: defaults for the keys not given, the defaults derived from other
// keys, the checks of the config as such (required keys, partners, the grid
// preset, the pressure table) and the model's relations between fields,
// worded in the keys.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "model/piston_options.h"
#include "optim/key_registry.h"

namespace pistonopt {

struct GivenValue {
  KeyValue value;      // in the key's unit and type (an integer given for a real key: a double)
  std::string origin;  // where it was given: "file.toml:12", "--set KEY=VALUE"
  bool from_override = false;  // given after the file (--set, a study's set, a design)
};

class ModelConfig {
 public:
  explicit ModelConfig(std::string source = "<config>") : source_(std::move(source)) {}

  // Sets a key after checking it against the registry: known key (else the
  // nearest name is suggested), type (an integer is accepted for a real key),
  // a finite number, within the key's own range or choices. Throws ConfigError
  // "<origin>: ..." naming the key and the value. A later value replaces an
  // earlier one.
  void set(const std::string& key, KeyValue value, const std::string& origin,
           bool from_override = false);

  const GivenValue* find(const std::string& key) const;
  const std::map<std::string, GivenValue>& values() const { return values_; }
  const std::string& source() const { return source_; }  // labels messages

  // The samples of pressure.table (read by the loader) and the file they came
  // from; used when pressure.source = "table".
  PressureSamples pressure_table;
  std::string pressure_table_path;
  // The pressure.table value and origin the samples were read for (the loader
  // reads the table again only when these change), and the directory a
  // relative path given in the file is resolved against.
  std::string pressure_table_read_for;
  std::string source_dir = ".";

 private:
  std::string source_;
  std::map<std::string, GivenValue> values_;
};

// The options of a config: defaults of PistonModelOptions for the keys not
// given, piston.inertia_kg_m2 and crank.rod_cm_from_big_end_mm derived when not
// given, the config's own checks, then PistonModelOptions::validate(): a
// violated relation between fields (piston_model_relations) is reported
// against the key of the field, in the key's unit, with the keys of the other
// fields, from the origin (file:line or --set) of the key; then the ideal
// cycle's feasibility. Throws ConfigError.
PistonModelOptions build_options(const ModelConfig& config);

// The config as one layer that build_options turns into the same options: the
// values a later layer overrides dropped (node counts under a grid preset given
// later, a preset under node counts given later, the viscosity or the oil's
// temperature and data sheet, whichever an override replaced), pressure.table
// dropped unless pressure.source = "table" and then the absolute path of the
// table read, and every value marked as given in the file. Throws ConfigError
// for the contradictions build_options reports (both of a pair in one layer).
ModelConfig effective_config(const ModelConfig& config);

// A key with its value in a run.
struct ResolvedKey {
  const KeySpec* spec = nullptr;
  // In the key's unit: the value given (effective_config), else the value the
  // options of the run hold (a default, or one derived from other keys);
  // nullopt for a key not given that has no value in the run (a required key
  // whose condition does not hold, a "none" default, an oil data sheet that is
  // not used).
  std::optional<KeyValue> value;
  bool given = false;
};

// Every key of the registry, in its order, with its value in the run of this
// config. Throws ConfigError when the config does not build (build_options).
std::vector<ResolvedKey> resolved_keys(const ModelConfig& config);

}  // namespace pistonopt
