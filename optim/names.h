// "Did you mean" hints for a mistyped name (config keys, figures, tables).
#pragma once

#include <cstddef>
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

}  // namespace pistonopt
