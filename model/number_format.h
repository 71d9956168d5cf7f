// Numbers as text for messages and outputs.
#pragma once

#include <string>

namespace pistonopt {

// The shortest decimal form that reads back as exactly `value` (std::to_chars);
// "inf", "-inf" and "nan" for non-finite values.
std::string shortest(double value);

// `value` to ten significant digits (printf "%.10g"): for values derived from
// several inputs, where the last round-trip digits are noise to a reader.
std::string ten_digits(double value);

}  // namespace pistonopt
