#include "app/optimise_table.h"

#include <algorithm>

#include "app/study.h"
#include "optim/figures.h"
#include "optim/names.h"

namespace pistonopt {

std::string join_names(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& item : items) {
    if (!out.empty()) out += ", ";
    out += item;
  }
  return out;
}

// A table of the root (or nullptr when absent); throws if it is not a table.
const toml::table* sub_table(const toml::table& root, std::string_view key,
                             const std::string& source) {
  const toml::node* node = root.get(key);
  if (node == nullptr) return nullptr;
  const toml::table* table = node->as_table();
  if (table == nullptr) {
    throw OptimiseConfigError(toml_where(source, *node) + ": " + std::string(key) +
                              " must be a table ([" + std::string(key) + "])");
  }
  return table;
}

// An array of tables of the root ([[key]]); empty when absent.
std::vector<const toml::table*> table_array(const toml::table& root, std::string_view key,
                                            const std::string& source) {
  std::vector<const toml::table*> out;
  const toml::node* node = root.get(key);
  if (node == nullptr) return out;
  const toml::array* array = node->as_array();
  if (array == nullptr || !array->is_array_of_tables()) {
    throw OptimiseConfigError(toml_where(source, *node) + ": " + std::string(key) +
                              " must be an array of tables ([[" + std::string(key) + "]])");
  }
  for (const toml::node& element : *array) out.push_back(element.as_table());
  return out;
}

std::string check_figure(const TableReader& reader, std::string_view key,
                         const std::string& figure) {
  const std::vector<std::string> names = physical_figure_names();
  if (std::find(names.begin(), names.end(), figure) == names.end()) {
    const auto known = find_figure(figure);
    const std::string what = known
                                 ? " is a solver counter, not a physical figure of the design"
                                 : " is not a figure of the simulation" + suggestion(figure, names);
    reader.fail(key, "figure \"" + figure + "\"" + what + "; one of: " + join_names(names));
  }
  return figure;
}

std::vector<std::string> set_entries(const toml::table& table, const std::string& source,
                                     const std::filesystem::path& base_dir) {
  std::vector<std::string> entries;
  const toml::node* node = table.get("set");
  if (node == nullptr) return entries;
  const toml::array* array = node->as_array();
  if (array == nullptr) {
    throw OptimiseConfigError(toml_where(source, *node) +
                              ": set must be an array of \"KEY=VALUE\" strings");
  }
  for (const toml::node& element : *array) {
    const auto* text = element.as_string();
    if (text == nullptr || text->get().find('=') == std::string::npos) {
      throw OptimiseConfigError(toml_where(source, element) +
                                ": every entry of set must be a \"KEY=VALUE\" string, got " +
                                (text == nullptr ? std::string("a value that is not a string")
                                                 : "\"" + text->get() + "\""));
    }
    entries.push_back(resolve_table_override(text->get(), base_dir));
  }
  return entries;
}

}  // namespace pistonopt
