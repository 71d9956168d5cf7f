#include "app/study.h"

#include <toml++/toml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string_view>
#include <system_error>

#include "app/config.h"
#include "app/output.h"
#include "app/text_file.h"

namespace pistonopt {
namespace {

namespace fs = std::filesystem;

// table_where: where the table starts (for a missing key).
std::string string_value(const toml::table& table, std::string_view key, const std::string& source,
                         const std::string& table_where, const std::string& context,
                         bool required) {
  const toml::node* node = table.get(key);
  if (node == nullptr) {
    if (required) throw StudyError(table_where + ": " + context + " has no " + std::string(key));
    return {};
  }
  const auto* value = node->as_string();
  if (value == nullptr) {
    throw StudyError(toml_where(source, *node) + ": " + context + ": " + std::string(key) +
                     " must be a string");
  }
  return value->get();
}

// "KEY = VALUE" entries of an optional array.
std::vector<std::string> set_entries(const toml::table& table, const std::string& source,
                                     const std::string& context, const fs::path& base_dir) {
  std::vector<std::string> entries;
  const toml::node* node = table.get("set");
  if (node == nullptr) return entries;
  const toml::array* array = node->as_array();
  if (array == nullptr) {
    throw StudyError(toml_where(source, *node) + ": " + context +
                     ": set must be an array of \"KEY=VALUE\" strings");
  }
  for (const toml::node& element : *array) {
    const auto* text = element.as_string();
    if (text == nullptr || text->get().find('=') == std::string::npos) {
      throw StudyError(toml_where(source, element) + ": " + context +
                       ": every entry of set must be a \"KEY=VALUE\" string, got " +
                       (text == nullptr ? std::string("a value that is not a string")
                                        : "\"" + text->get() + "\""));
    }
    entries.push_back(resolve_table_override(text->get(), base_dir));
  }
  return entries;
}

std::string slug_of(const std::string& name) {
  std::string slug;
  bool gap = false;
  for (const char c : name) {
    const bool alnum = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
    if (alnum) {
      if (gap && !slug.empty()) slug += '_';
      gap = false;
      slug += (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c;
    } else {
      gap = true;
    }
  }
  return slug;
}

}  // namespace

std::string resolve_table_override(const std::string& entry, const fs::path& base_dir) {
  const auto equals = entry.find('=');
  if (trim_text(std::string_view(entry).substr(0, equals)) != "pressure.table") return entry;
  const std::string text = trim_text(std::string_view(entry).substr(equals + 1));
  std::string path = text;
  try {
    const toml::table parsed = toml::parse("x = " + text);
    const toml::node* x = parsed.get("x");
    if (parsed.size() != 1 || x == nullptr) return entry;
    const auto* value = x->as_string();
    if (value == nullptr) return entry;  // not a string: the loader reports it
    path = value->get();
  } catch (const toml::parse_error&) {
    // A bare word: the loader takes it as a string.
  }
  if (path.empty() || fs::path(path).is_absolute()) return entry;
  return "pressure.table = " +
         json_quote(fs::absolute(base_dir / path).lexically_normal().string());
}

std::vector<std::string> Study::case_overrides(std::size_t i) const {
  std::vector<std::string> all = overrides;
  const auto& own = cases.at(i).overrides;
  all.insert(all.end(), own.begin(), own.end());
  return all;
}

Study load_study_string(const std::string& toml_text, const std::string& base_dir,
                        const std::vector<std::string>& extra_overrides,
                        const std::string& source_name) {
  const fs::path dir(base_dir.empty() ? "." : base_dir);
  toml::table root;
  try {
    root = toml::parse(toml_text, std::string_view(source_name));
  } catch (const toml::parse_error& e) {
    const auto& begin = e.source().begin;
    throw StudyError(source_name + ":" + std::to_string(begin.line) + ":" +
                     std::to_string(begin.column) +
                     ": TOML syntax error: " + std::string(e.description()));
  }
  check_known_keys<StudyError>(root, {"base", "set", "reference", "group"}, source_name,
                               "the study file");

  Study study;
  study.source = source_name;
  const std::string base =
      string_value(root, "base", source_name, source_name, "the study file", true);
  if (base.empty()) throw StudyError(source_name + ": base must name the base config file");
  study.base_config =
      fs::path(base).is_absolute() ? base : (dir / base).lexically_normal().string();
  study.overrides = set_entries(root, source_name, "the study file", dir);
  study.overrides.insert(study.overrides.end(), extra_overrides.begin(), extra_overrides.end());

  const toml::node* groups_node = root.get("group");
  const toml::array* groups = groups_node != nullptr ? groups_node->as_array() : nullptr;
  if (groups_node != nullptr && (groups == nullptr || !groups->is_array_of_tables())) {
    throw StudyError(toml_where(source_name, *groups_node) +
                     ": group must be an array of tables ([[group]])");
  }
  if (groups == nullptr || groups->empty()) {
    throw StudyError(source_name + ": the study has no [[group]] of cases");
  }

  std::set<std::string> case_names;
  std::set<std::string> slugs;
  for (const toml::node& group_node : *groups) {
    const toml::table& group = *group_node.as_table();
    const std::string group_where = toml_where(source_name, group_node);
    check_known_keys<StudyError>(group, {"name", "case"}, source_name, "a [[group]]");
    StudyGroup g;
    g.name = string_value(group, "name", source_name, group_where, "a [[group]]", true);
    g.slug = slug_of(g.name);
    if (g.slug.empty()) {
      throw StudyError(group_where + ": a [[group]] needs a name with letters or digits, got \"" +
                       g.name + "\"");
    }
    if (!slugs.insert(g.slug).second) {
      throw StudyError(group_where + ": duplicate group name \"" + g.name +
                       "\" (file names use \"" + g.slug + "\")");
    }
    const std::string context = "group \"" + g.name + "\"";
    const toml::node* cases_node = group.get("case");
    const toml::array* cases = cases_node != nullptr ? cases_node->as_array() : nullptr;
    if (cases_node != nullptr && (cases == nullptr || !cases->is_array_of_tables())) {
      throw StudyError(toml_where(source_name, *cases_node) + ": " + context +
                       ": case must be an array of tables ([[group.case]])");
    }
    if (cases == nullptr || cases->empty()) {
      throw StudyError(group_where + ": " + context + " has no [[group.case]]");
    }
    const std::size_t group_index = study.groups.size();
    study.groups.push_back(g);
    for (const toml::node& case_node : *cases) {
      const toml::table& entry = *case_node.as_table();
      const std::string case_where = toml_where(source_name, case_node);
      check_known_keys<StudyError>(entry, {"name", "description", "set"}, source_name,
                                   "a case of " + context);
      StudyCase c;
      c.group = group_index;
      c.name = string_value(entry, "name", source_name, case_where, "a case of " + context, true);
      if (!valid_name(c.name)) {
        throw StudyError(case_where + ": case name \"" + c.name +
                         "\" must be non-empty and made of letters, digits, '_' and '-' (it "
                         "names the case's output directory)");
      }
      if (!case_names.insert(c.name).second) {
        throw StudyError(case_where + ": duplicate case name \"" + c.name + "\"");
      }
      const std::string case_context = "case " + c.name;
      c.description =
          string_value(entry, "description", source_name, case_where, case_context, false);
      c.overrides = set_entries(entry, source_name, case_context, dir);
      study.cases.push_back(std::move(c));
    }
  }

  study.reference =
      string_value(root, "reference", source_name, source_name, "the study file", false);
  if (!study.reference.empty() && case_names.count(study.reference) == 0) {
    throw StudyError(toml_where(source_name, *root.get("reference")) + ": reference \"" +
                     study.reference + "\" names no case of the study");
  }

  std::error_code ec;
  if (!fs::is_regular_file(study.base_config, ec)) {
    throw StudyError(toml_where(source_name, *root.get("base")) + ": base config " +
                     study.base_config + " not found (base is relative to the study file)");
  }
  // The base config with the shared overrides must load: otherwise every case
  // would fail the same way, which is an error of the study (or command line).
  try {
    study.base = load_model_config(study.base_config, study.overrides);
    (void)build_options(study.base);
  } catch (const ConfigError& e) {
    throw StudyError(source_name + ": the base config " + study.base_config +
                     " with the overrides shared by every case does not load: " + e.what());
  }
  return study;
}

Study load_study(const std::string& path, const std::vector<std::string>& extra_overrides) {
  const std::string text = read_text_file<StudyError>(path, "study file");
  const fs::path parent = fs::path(path).parent_path();
  return load_study_string(text, parent.empty() ? "." : parent.string(), extra_overrides, path);
}

ModelConfig study_case_config(const Study& study, std::size_t i) {
  // A copy of the base config (read once, by load_study) with the case's own
  // overrides.
  ModelConfig config = study.base;
  apply_overrides(config, study.cases.at(i).overrides);
  return config;
}

std::vector<StudyCaseInput> study_case_inputs(const Study& study) {
  std::vector<StudyCaseInput> inputs(study.cases.size());
  for (std::size_t i = 0; i < study.cases.size(); ++i) {
    try {
      inputs[i].options = build_options(study_case_config(study, i));
    } catch (const ConfigError& e) {
      inputs[i].invalid_reason = e.what();
    }
  }
  return inputs;
}

StudyResult run_study(const Study& study, int jobs, const StudyProgressCallback& progress,
                      const CaseSimulator& simulator) {
  const std::vector<StudyCaseInput> inputs = study_case_inputs(study);
  CaseProgressCallback on_case;
  if (progress) {
    on_case = [&](const CaseProgress& p) {
      progress(StudyProgress{p.index, p.finished, p.total, &study.cases[p.index], p.result});
    };
  }
  return run_cases(inputs, jobs, on_case, simulator);
}

bool valid_name(const std::string& name) {
  if (name.empty()) return false;
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-';
    if (!ok) return false;
  }
  return name.front() != '-';
}

}  // namespace pistonopt
