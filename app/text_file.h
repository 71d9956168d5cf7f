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

#include "optim/names.h"

namespace pistonopt {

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
