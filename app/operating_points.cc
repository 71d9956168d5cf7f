// [[operating_point]] of an optimisation-style file (app/optimise_table.h).
#include <toml++/toml.h>

#include <algorithm>
#include <string>
#include <vector>

#include "app/config.h"
#include "app/optimise_table.h"
#include "app/study.h"
#include "model/number_format.h"
#include "optim/operating_map.h"

namespace pistonopt {
std::string check_map_figure(const TableReader& reader, std::string_view key,
                             const std::string& figure, const OptimiseConfig& config) {
  const auto split = split_point_figure(figure);
  if (!split || config.operating_points.empty()) return check_figure(reader, key, figure);
  const auto& points = config.operating_points;
  const bool known = std::any_of(points.begin(), points.end(),
                                 [&](const OperatingPoint& p) { return p.name == split->first; });
  if (!known) {
    std::vector<std::string> names;
    for (const auto& p : points) names.push_back(p.name);
    reader.fail(key, "figure \"" + figure + "\": " + split->first +
                         " is not an operating point; one of: " + join_names(names));
  }
  check_figure(reader, key, split->second);
  return figure;
}

void read_operating_points(const toml::table& root, const std::string& source,
                           const std::filesystem::path& base_dir,
                           const std::vector<std::string>& file_sets,
                           const std::vector<std::string>& extra_overrides,
                           OptimiseConfig& config) {
  const auto tables = table_array(root, "operating_point", source);
  for (std::size_t k = 0; k < tables.size(); ++k) {
    const toml::table& table = *tables[k];
    const std::string context = "[[operating_point]] #" + std::to_string(k + 1);
    check_known_keys<OptimiseConfigError>(table, {"name", "weight", "set"}, source, context);
    const TableReader r(table, source, toml_where(source, table), context);
    OperatingPoint point;
    point.name = *r.text("name", true);
    if (!valid_name(point.name)) {
      r.fail("name",
             "name = \"" + point.name +
                 "\" must be a word of letters, digits, '_' or '-', not starting with '-' (it "
                 "prefixes the "
                 "point's figures: \"<name>.power_total_W\")");
    }
    for (const auto& other : config.operating_points) {
      if (other.name == point.name)
        r.fail("name", "operating point " + point.name + " is named twice");
    }
    point.weight = r.real("weight").value_or(1.0);
    if (!(point.weight > 0.0)) {
      r.fail("weight", "weight = " + shortest(point.weight) + " must be > 0");
    }
    point.sets = set_entries(table, source, base_dir);
    std::vector<std::string> overrides = file_sets;
    overrides.insert(overrides.end(), point.sets.begin(), point.sets.end());
    overrides.insert(overrides.end(), extra_overrides.begin(), extra_overrides.end());
    try {
      point.model = load_model_config(config.base_config, overrides);
      build_options(point.model);
    } catch (const ConfigError& e) {
      r.fail("set",
             "the base config with this point's set does not load: " + std::string(e.what()));
    }
    config.operating_points.push_back(std::move(point));
  }
  if (!config.operating_points.empty()) {
    config.constraints = constraints_at_points(config.constraints, config.operating_points);
  }
}

}  // namespace pistonopt
