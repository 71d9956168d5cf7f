// Where a result comes from, recorded with it:
//  - every JSON output has "version" (version_label, app/version.h) and
//    "inputs": every config key with its value in the run (resolved_keys,
//    optim/model_config.h), null for a key without one (inputs_json,
//    app/report/json_output.h);
//  - resolved.toml (simulate, each study case) and best.toml (optimise): the
//    model config of a run as one TOML layer that `pistonopt simulate` runs as
//    is, to the same figures bit for bit: every key given, with its value as
//    given, and every other key that has a value in the run as a comment
//    showing that value (the default of this version, or one derived from other
//    keys).
#pragma once

#include <filesystem>
#include <string>

#include "optim/model_config.h"

namespace pistonopt {

// The TOML text of config as one layer (effective_config), to be written into
// out_dir: header (comment lines, each "# ..." and a newline) first, then the
// keys section by section in the registry's order; a pressure table as a path
// relative to out_dir. Throws ConfigError when the config does not build.
std::string config_toml(const ModelConfig& config, const std::string& header,
                        const std::filesystem::path& out_dir);

// Writes dir/resolved.toml (atomically; dir created if missing): config_toml
// with a header naming the command that ran it and the program's version.
// Returns the path written.
std::filesystem::path write_resolved_config(const std::filesystem::path& dir,
                                            const ModelConfig& config, const std::string& command);

}  // namespace pistonopt
