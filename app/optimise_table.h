// Typed access to the tables of an optimisation-style TOML file (optimise,
// pareto, sample): a reader of one table whose errors name the file, line and
// table, the sub-tables and arrays of tables of the root, and the check that a
// figure is a physical figure of the simulation. Errors are OptimiseConfigError.
#pragma once

#include <toml++/toml.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "app/optimise_config.h"
#include "app/text_file.h"

namespace pistonopt {

// "a, b, c".
std::string join_names(const std::vector<std::string>& items);

// The names of an enum's values, as to_string writes them (for messages).
template <typename Enum>
std::vector<std::string> names_of(const std::vector<Enum>& values) {
  std::vector<std::string> names;
  for (const Enum value : values) names.emplace_back(to_string(value));
  return names;
}

// Typed access to the keys of one table; `at` locates the table for messages
// about a missing key.
class TableReader {
 public:
  TableReader(const toml::table& table, std::string source, std::string at, std::string context)
      : table_(table),
        source_(std::move(source)),
        at_(std::move(at)),
        context_(std::move(context)) {}

  const toml::node* node(std::string_view key) const { return table_.get(key); }

  std::optional<std::string> text(std::string_view key, bool required = false) const {
    const toml::node* n = present(key, required);
    if (n == nullptr) return std::nullopt;
    const auto* value = n->as_string();
    if (value == nullptr) fail(*n, std::string(key) + " must be a string");
    return value->get();
  }

  // A float; an integer is accepted.
  std::optional<double> real(std::string_view key, bool required = false) const {
    const toml::node* n = present(key, required);
    if (n == nullptr) return std::nullopt;
    double value = 0.0;
    if (const auto* f = n->as_floating_point()) {
      value = f->get();
    } else if (const auto* i = n->as_integer()) {
      value = static_cast<double>(i->get());
    } else {
      fail(*n, std::string(key) + " must be a number");
    }
    if (!std::isfinite(value)) fail(*n, std::string(key) + " must be a finite number");
    return value;
  }

  std::optional<std::int64_t> integer(std::string_view key) const {
    const toml::node* n = present(key, false);
    if (n == nullptr) return std::nullopt;
    const auto* i = n->as_integer();
    if (i == nullptr) fail(*n, std::string(key) + " must be an integer");
    return i->get();
  }

  // An integer in [lower, upper].
  std::optional<std::int64_t> integer_in(std::string_view key, std::int64_t lower,
                                         std::int64_t upper) const {
    const auto v = integer(key);
    if (v && (*v < lower || *v > upper)) {
      fail(key, std::string(key) + " = " + std::to_string(*v) + " must be in [" +
                    std::to_string(lower) + ", " + std::to_string(upper) + "]");
    }
    return v;
  }

  [[noreturn]] void fail(const toml::node& n, const std::string& what) const {
    throw OptimiseConfigError(toml_where(source_, n) + ": " + context_ + ": " + what);
  }
  [[noreturn]] void fail(std::string_view key, const std::string& what) const {
    const toml::node* n = node(key);
    if (n != nullptr) fail(*n, what);
    throw OptimiseConfigError(at_ + ": " + context_ + ": " + what);
  }

 private:
  const toml::node* present(std::string_view key, bool required) const {
    const toml::node* n = table_.get(key);
    if (n == nullptr && required) {
      throw OptimiseConfigError(at_ + ": " + context_ + " has no " + std::string(key));
    }
    return n;
  }

  const toml::table& table_;
  std::string source_;
  std::string at_;
  std::string context_;
};

// A table of the root (or nullptr when absent); throws if it is not a table.
const toml::table* sub_table(const toml::table& root, std::string_view key,
                             const std::string& source);

// An array of tables of the root ([[key]]); empty when absent.
std::vector<const toml::table*> table_array(const toml::table& root, std::string_view key,
                                            const std::string& source);

// The figure of reader's `key`, checked: a physical figure of the simulation
// (solver counters are named as such), else the error lists the allowed ones.
std::string check_figure(const TableReader& reader, std::string_view key,
                         const std::string& figure);

// The "KEY=VALUE" strings of `table`'s set (empty when absent); a relative
// pressure.table in them is resolved against base_dir.
std::vector<std::string> set_entries(const toml::table& table, const std::string& source,
                                     const std::filesystem::path& base_dir);

// check_figure, and for a map's "<point>.<figure>" the point checked against
// the map's points.
std::string check_map_figure(const TableReader& reader, std::string_view key,
                             const std::string& figure, const OptimiseConfig& config);

// [[operating_point]] of the root into config.operating_points, each the base
// config with the file's set, the point's set and then extra_overrides (the
// command line's --set, which applies at every point); [objective] over_points
// must be read already. Expands config.constraints to every point.
void read_operating_points(const toml::table& root, const std::string& source,
                           const std::filesystem::path& base_dir,
                           const std::vector<std::string>& file_sets,
                           const std::vector<std::string>& extra_overrides, OptimiseConfig& config);

// [sample] of the root into config.sample, config.sample_figures and
// config.has_sample (app/sample_table.cc); the objective and constraints must
// be read already (they are the default figures).
void read_sample_table(const toml::table& root, const std::string& source, OptimiseConfig& config);

}  // namespace pistonopt
