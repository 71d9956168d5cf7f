// The TOML configuration of one piston simulation.
//
// The file is read once into PistonModelOptions (model/piston_options.h); the
// model never sees a key. Key names carry the engineering unit of their value
// (`piston.clearance_um = 3.0`, `pressure.shell_bar = 0.624`); this loader is the
// only place where they are converted to SI. Every key not given takes the value
// of the default-constructed PistonModelOptions, except
//  - the keys that describe a specific machine (required, see config_keys()),
//  - crank.rod_cm_from_big_end_mm: rod_length / 3,
//  - piston.inertia_kg_m2: a solid cylinder of the piston's mass, diameter and
//    length about a transverse axis through its centre, m (3 R^2 + L^2) / 12,
//  - the ideal cycle's suction pressure: always pressure.shell_bar.
//
// Everything is checked before anything is computed: syntax, unknown sections
// and keys (a typo names the closest known key), value types, required keys,
// physical ranges (in the config's units, naming the key), and the pressure table
// (read and parsed at load time). Every failure throws ConfigError.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "model/piston_options.h"

namespace pistonopt {

// Any problem with a configuration file or a --set override. what() names the
// source (file, line or --set), the key, the value and what is allowed.
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(const std::string& message, std::string key = {})
      : std::runtime_error(message), key_(std::move(key)) {}
  // The offending dotted key; empty when the problem is not about one key.
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

enum class ConfigValueType { real, integer, boolean, string };

// Documentation of one config key (the README table mirrors this list).
struct ConfigKeyInfo {
  const char* key;          // dotted name, e.g. "piston.clearance_um"
  ConfigValueType type;     // integers are accepted where a real is expected
  const char* required;     // empty: optional; otherwise when the key is required
  const char* description;  // meaning, allowed values
};
const std::vector<ConfigKeyInfo>& config_keys();

// Loads a config file. Relative paths inside it (pressure.table) are resolved
// against the directory of the file; a pressure.table given by --set is resolved
// against the current directory. overrides: "KEY=VALUE" strings; VALUE is parsed
// as a TOML value (a bare word that is not valid TOML is taken as a string) and
// checked exactly like a value in the file.
PistonModelOptions load_config(const std::string& path,
                               const std::vector<std::string>& overrides = {});

// The same from TOML text. base_dir resolves relative paths in the text;
// source_name labels error messages.
PistonModelOptions load_config_string(const std::string& toml_text,
                                      const std::string& base_dir = ".",
                                      const std::vector<std::string>& overrides = {},
                                      const std::string& source_name = "<config>");

}  // namespace pistonopt
