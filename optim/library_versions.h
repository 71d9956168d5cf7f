// The versions of the libraries the design layer is built with (for
// `pistonopt --version` and the provenance of outputs).
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace pistonopt {

// {name, version} of Eigen, Boost, NLopt (the library linked, at run time),
// Ceres and pagmo2 (those of the drivers plug-in, which this loads:
// optim/driver_library.h), in that order.
std::vector<std::pair<std::string, std::string>> design_library_versions();

}  // namespace pistonopt
