// The TOML configuration of one piston simulation.
//
// The file is read once into a ModelConfig (optim/model_config.h): every key
// checked against the key registry (optim/key_registry.h) as it is read, the
// pressure table read into samples; build_options then gives the model's SI
// options. Key names carry the engineering unit of their value
// (`piston.clearance_um = 3.0`); the registry is the only place where they are
// converted to SI.
//
// Everything is checked before anything is computed: syntax, unknown sections
// and keys (a typo names the closest known key), value types, required keys,
// physical ranges (in the config's units, naming the key), and the pressure
// table. Every failure throws ConfigError.
#pragma once

#include <string>
#include <vector>

#include "model/piston_options.h"
#include "optim/key_registry.h"
#include "optim/model_config.h"

namespace pistonopt {

// Loads a config file. Relative paths inside it (pressure.table) are resolved
// against the directory of the file; a pressure.table given by --set is resolved
// against the current directory. overrides: "KEY=VALUE" strings; VALUE is parsed
// as a TOML value (a bare word that is not valid TOML is taken as a string) and
// checked exactly like a value in the file.
ModelConfig load_model_config(const std::string& path,
                              const std::vector<std::string>& overrides = {});

// The same from TOML text. base_dir resolves relative paths in the text;
// source_name labels error messages.
ModelConfig load_model_config_string(const std::string& toml_text,
                                     const std::string& base_dir = ".",
                                     const std::vector<std::string>& overrides = {},
                                     const std::string& source_name = "<config>");

// Applies "KEY=VALUE" overrides to a loaded config, as --set does (a relative
// pressure.table against the current directory); the pressure table is read
// again only when pressure.table or pressure.source changed it.
void apply_overrides(ModelConfig& config, const std::vector<std::string>& overrides);

// build_options of load_model_config / load_model_config_string.
PistonModelOptions load_config(const std::string& path,
                               const std::vector<std::string>& overrides = {});
PistonModelOptions load_config_string(const std::string& toml_text,
                                      const std::string& base_dir = ".",
                                      const std::vector<std::string>& overrides = {},
                                      const std::string& source_name = "<config>");

}  // namespace pistonopt
