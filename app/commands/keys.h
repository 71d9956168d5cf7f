// pistonopt keys: the config keys of the key registry, as a table for the
// terminal or (--markdown) as docs/configuration.md.
#pragma once

#include <ostream>

namespace pistonopt {

// Writes the keys to out; returns the exit code (0).
int run_keys(bool markdown, std::ostream& out);

}  // namespace pistonopt
