#include "app/config.h"

#include <toml++/toml.h>

#include <cstdint>
#include <filesystem>
#include <sstream>
#include <string_view>
#include <utility>

#include "app/pressure_table.h"
#include "app/text_file.h"

namespace pistonopt {
namespace {

namespace fs = std::filesystem;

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

// The value of a TOML node; throws a wrong-type ConfigError for a node that is
// no scalar (array, table, date).
KeyValue key_value(const toml::node& node, const std::string& key, const std::string& origin) {
  if (auto v = node.as_floating_point()) return v->get();
  if (auto v = node.as_integer()) return static_cast<std::int64_t>(v->get());
  if (auto v = node.as_boolean()) return v->get();
  if (auto v = node.as_string()) return v->get();
  const KeySpec* spec = find_key(key);
  std::string expected = to_string(spec->type);
  if (spec->type == KeyType::real) expected += " (or integer)";
  throw ConfigError(origin + ": wrong type for " + key + ": got " + type_name(node.type()) + " <" +
                        type_name(node.type()) + ">, expected " + expected,
                    key);
}

bool known_section(std::string_view section) {
  for (const auto& name : section_names()) {
    if (name == section) return true;
  }
  return false;
}

void read_file_values(const toml::table& root, const std::string& source, ModelConfig& config) {
  for (auto&& [name, node] : root) {
    const std::string section(name.str());
    const std::string where = toml_where(source, node);
    if (!known_section(section)) {
      if (node.is_table()) {
        throw ConfigError(
            where + ": unknown table [" + section + "]" + suggestion(section, section_names()),
            section);
      }
      throw ConfigError(where + ": unknown key " + section + suggestion(section, key_names()) +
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
      const std::string value_where = toml_where(source, value);
      if (find_key(full) == nullptr) {
        throw ConfigError(value_where + ": unknown key " + full + suggestion(full, key_names()),
                          full);
      }
      config.set(full, key_value(value, full, value_where), value_where);
    }
  }
}

void apply_override(const std::string& assignment, ModelConfig& config) {
  const auto equals = assignment.find('=');
  if (equals == std::string::npos) {
    throw ConfigError("--set " + assignment + ": expected KEY=VALUE");
  }
  const std::string key = trim_text(std::string_view(assignment).substr(0, equals));
  const std::string text = trim_text(std::string_view(assignment).substr(equals + 1));
  const std::string origin = "--set " + assignment;
  if (find_key(key) == nullptr) {
    throw ConfigError(origin + ": unknown key " + key + suggestion(key, key_names()), key);
  }
  try {
    const toml::table table = toml::parse("x = " + text);
    if (table.size() == 1 && table.contains("x")) {
      config.set(key, key_value(*table.get("x"), key, origin), origin, true);
      return;
    }
  } catch (const toml::parse_error&) {
    // Not a TOML value: a bare word, taken as a string.
  }
  config.set(key, text, origin, true);
}

// Reads pressure.table into the config when the pressure source is a table: a
// relative path from the file against base_dir, from an override against the
// current directory.
void read_pressure_table_of(ModelConfig& config) {
  const GivenValue* source = config.find("pressure.source");
  const GivenValue* table = config.find("pressure.table");
  if (source == nullptr || std::get<std::string>(source->value) != "table") return;
  if (table == nullptr || std::get<std::string>(table->value).empty()) return;  // build_options
  const std::string read_for = table->origin + " " + to_text(table->value);
  if (read_for == config.pressure_table_read_for) return;  // read already
  const fs::path base_dir(config.source_dir);
  const fs::path given(std::get<std::string>(table->value));
  const fs::path resolved = given.is_absolute()    ? given
                            : table->from_override ? fs::absolute(given)
                                                   : base_dir / given;
  const std::string shown = resolved.lexically_normal().string();
  const auto fail = [&](const std::string& what) {
    throw ConfigError(table->origin + ": pressure.table = " + to_text(table->value) + " " + what,
                      "pressure.table");
  };
  std::error_code ec;
  if (!fs::is_regular_file(resolved, ec)) fail("cannot be read: no such file " + shown);
  try {
    config.pressure_table = read_pressure_table(resolved.string());
  } catch (const std::exception& e) {
    fail("is not a valid pressure table (" + shown + "): " + e.what());
  }
  config.pressure_table_path = shown;
  config.pressure_table_read_for = read_for;
}

}  // namespace

void apply_overrides(ModelConfig& config, const std::vector<std::string>& overrides) {
  for (const auto& assignment : overrides) apply_override(assignment, config);
  read_pressure_table_of(config);
}

ModelConfig load_model_config_string(const std::string& toml_text, const std::string& base_dir,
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
  ModelConfig config(source_name);
  config.source_dir = base_dir.empty() ? "." : base_dir;
  read_file_values(root, source_name, config);
  apply_overrides(config, overrides);
  return config;
}

ModelConfig load_model_config(const std::string& path, const std::vector<std::string>& overrides) {
  const std::string text = read_text_file<ConfigError>(path, "config file");
  const fs::path parent = fs::path(path).parent_path();
  return load_model_config_string(text, parent.empty() ? "." : parent.string(), overrides, path);
}

PistonModelOptions load_config(const std::string& path, const std::vector<std::string>& overrides) {
  return build_options(load_model_config(path, overrides));
}

PistonModelOptions load_config_string(const std::string& toml_text, const std::string& base_dir,
                                      const std::vector<std::string>& overrides,
                                      const std::string& source_name) {
  return build_options(load_model_config_string(toml_text, base_dir, overrides, source_name));
}

}  // namespace pistonopt
