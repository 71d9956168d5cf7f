#include "app/provenance.h"

#include "app/optimise_config.h"
#include "app/output.h"
#include "app/report/json_output.h"
#include "app/version.h"
#include "model/number_format.h"

namespace pistonopt {
namespace {

namespace fs = std::filesystem;

// A value as TOML text: a float keeps a fraction or an exponent (it stays a
// float) in the shortest form that reads back exactly; a string with JSON's
// escapes, which are TOML's.
std::string toml_text(const KeyValue& value) {
  if (const double* real = std::get_if<double>(&value)) {
    std::string text = shortest(*real);
    if (text.find_first_of(".eE") == std::string::npos) text += ".0";
    return text;
  }
  if (const auto* text = std::get_if<std::string>(&value)) return json_quote(*text);
  return to_text(value);
}

// A value to write into a file in out_dir: a pressure table relative to it.
KeyValue written_value(const ResolvedKey& key, const fs::path& out_dir) {
  if (key.spec->name != "pressure.table") return *key.value;
  const fs::path table(std::get<std::string>(*key.value));
  const fs::path dir = fs::absolute(out_dir).lexically_normal();
  return table.lexically_proximate(dir).generic_string();
}

}  // namespace

std::string config_toml(const ModelConfig& config, const std::string& header,
                        const fs::path& out_dir) {
  std::string out = header;
  std::string section;
  for (const ResolvedKey& key : resolved_keys(config)) {
    if (!key.value) continue;
    if (key.spec->section() != section) {
      section = key.spec->section();
      out += "\n[" + section + "]\n";
    }
    const std::string name = key.spec->name.substr(section.size() + 1);
    const std::string text = toml_text(written_value(key, out_dir));
    out += key.given ? name + " = " + text + "\n" : "# " + name + " = " + text + "  (not given)\n";
  }
  return out;
}

fs::path write_resolved_config(const fs::path& dir, const ModelConfig& config,
                               const std::string& command) {
  const std::string header =
      "# The inputs of " + one_line(command) + "\n# as pistonopt " + version_label() +
      " resolved them:\n"
      "# every key given (the file's, then set's and --set's) in one layer; a key not\n"
      "# given shows the value the run used in a comment.\n"
      "# Run it with: pistonopt simulate resolved.toml\n";
  const fs::path path = dir / "resolved.toml";
  fs::create_directories(dir);
  write_file_atomic(path, config_toml(config, header, dir));
  return path;
}

OrderedJson version_json() { return version_label(); }

OrderedJson inputs_json(const ModelConfig& config) {
  OrderedJson inputs = OrderedJson::object();
  for (const ResolvedKey& key : resolved_keys(config)) {
    OrderedJson value = nullptr;
    if (key.value) {
      if (const double* real = std::get_if<double>(&*key.value)) {
        value = json_number_value(*real);
      } else if (const auto* integer = std::get_if<std::int64_t>(&*key.value)) {
        value = *integer;
      } else if (const bool* flag = std::get_if<bool>(&*key.value)) {
        value = *flag;
      } else {
        value = std::get<std::string>(*key.value);
      }
    }
    inputs[key.spec->name] = std::move(value);
  }
  return inputs;
}

void add_run_inputs(OrderedJson& document, const OptimiseConfig& config) {
  document["inputs"] = inputs_json(config.base_model);
  if (config.operating_points.empty()) return;
  OrderedJson points = OrderedJson::object();
  for (const OperatingPoint& point : config.operating_points) {
    points[point.name] = inputs_json(point.model);
  }
  document["operating_point_inputs"] = std::move(points);
}

}  // namespace pistonopt
