// Helpers shared by the three TOML inputs (model config, study file,
// optimisation file): reading the whole file with a clear error, trimming,
// naming a node's place, rejecting unknown keys, suggesting the nearest name. Each caller throws
// its own error type (ConfigError, StudyError, OptimiseConfigError).
#pragma once

#include <toml++/toml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace pistonopt {

// Levenshtein distance of two names.
inline std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + cost});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// " (did you mean X?)" for the closest candidate, if it is close enough.
inline std::string suggestion(std::string_view unknown,
                              const std::vector<std::string>& candidates) {
  const std::string* best = nullptr;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (const auto& candidate : candidates) {
    // A key given without its unit suffix ("piston.clearance" for "piston.clearance_um").
    if (candidate.size() > unknown.size() && candidate.compare(0, unknown.size(), unknown) == 0 &&
        candidate[unknown.size()] == '_') {
      return " (did you mean " + candidate + "?)";
    }
    const std::size_t d = edit_distance(unknown, candidate);
    if (d < best_distance) {
      best_distance = d;
      best = &candidate;
    }
  }
  const std::size_t limit = std::max<std::size_t>(3, unknown.size() / 3);
  if (best == nullptr || best_distance > limit) return {};
  return " (did you mean " + *best + "?)";
}

// Spaces, tabs and line ends stripped from both ends.
inline std::string trim_text(std::string_view text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t\r\n");
  return std::string(text.substr(first, last - first + 1));
}

// "source:line" of a TOML node ("source" alone when the line is unknown).
inline std::string toml_where(const std::string& source, const toml::node& node) {
  const auto line = node.source().begin.line;
  return line == 0 ? source : source + ":" + std::to_string(line);
}

// The whole text of a file; throws Error("cannot read <what> <path>: ...").
template <typename Error>
std::string read_text_file(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw Error("cannot read " + what + " " + path + ": no such file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot open " + what + " " + path);
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw Error("error reading " + what + " " + path);
  return text.str();
}

// Throws Error naming the first key of `table` not in `allowed`, its place, the
// context and the allowed keys.
template <typename Error>
void check_known_keys(const toml::table& table, std::initializer_list<std::string_view> allowed,
                      const std::string& source, const std::string& context) {
  for (auto&& [key, node] : table) {
    bool known = false;
    for (const auto name : allowed) known = known || key.str() == name;
    if (known) continue;
    std::string list;
    for (const auto name : allowed) {
      if (!list.empty()) list += ", ";
      list += name;
    }
    throw Error(toml_where(source, node) + ": unknown key " + std::string(key.str()) + " in " +
                context + " (allowed: " + list + ")");
  }
}

}  // namespace pistonopt
