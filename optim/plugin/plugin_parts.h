// The parts of the drivers plug-in (optim/driver_library.h), one per library:
// least_squares.cc (Ceres) and pagmo_parts.cc (pagmo2); entry.cc puts them in
// the table. Not installed: nothing outside the plug-in calls them.
#pragma once

#include <string>

#include "optim/driver_library.h"

namespace pistonopt::plugin {

LeastSquaresOutcome least_squares(const LeastSquaresProblem& problem, const Residuals& residuals,
                                  const std::function<bool()>& keep_going);
std::string ceres_version();

Nsga2Outcome nsga2(const Nsga2Problem& problem, const BatchFitness& fitness,
                   const Nsga2Hooks& hooks);
double hypervolume(const std::vector<std::array<double, 2>>& points,
                   const std::array<double, 2>& ref);
std::string pagmo_version();

}  // namespace pistonopt::plugin
