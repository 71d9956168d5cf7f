// "Did you mean" hints for a mistyped name (config keys, figures, tables), and
// the enum value of a name.
#pragma once

#include <cstddef>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pistonopt {

// Levenshtein distance of two names.
std::size_t edit_distance(std::string_view a, std::string_view b);

// " (did you mean X?)" for the closest candidate, if it is close enough: a
// candidate that is the name plus a unit suffix ("piston.clearance" for
// "piston.clearance_um"), else the nearest within max(3, length / 3) edits;
// empty otherwise.
std::string suggestion(std::string_view unknown, const std::vector<std::string>& candidates);

// The value among `values` whose to_string(value) is `text`; nullopt if none.
template <class Enum, class Values>
std::optional<Enum> value_named(std::string_view text, const Values& values) {
  for (const Enum value : values) {
    if (text == to_string(value)) return value;
  }
  return std::nullopt;
}
template <class Enum>
std::optional<Enum> value_named(std::string_view text, std::initializer_list<Enum> values) {
  return value_named<Enum, std::initializer_list<Enum>>(text, values);
}

}  // namespace pistonopt
