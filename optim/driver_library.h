// The optimisation libraries a simulation never needs, Ceres (the least-squares
// driver) and pagmo2 (NSGA-II, the hypervolume), live in a plug-in,
// libpistonopt_drivers.so (optim/plugin/), loaded at the first call of
// driver_library(). A process that only simulates neither loads nor relocates
// them: pagmo's static initialisers alone cost a cold process about 18 ms, more
// than half the thesis-grid simulation (docs/performance.md, "A whole process").
//
// The plug-in sees plain numbers and callbacks, no pistonopt type: the design
// problem, its scaling and the penalties stay in optim/ceres_driver.cc and
// optim/nsga2_front.cc. It is built by the same build as the libraries (the
// C++ types of the table below cross the boundary) and checked by abi_version.
//
// Where it is looked for: PISTONOPT_DRIVERS_PLUGIN (a path) alone when it is
// set; else, in this order, the places the host added (the pistonopt executable: beside itself,
// then where an installed tree has it, app/install_dirs.h); the install tree's LIBDIR/pistonopt;
// the build tree.
#pragma once

#include <array>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace pistonopt {

// A bounded least-squares problem min 1/2 |r(u)|^2, lower <= u_j <= upper.
struct LeastSquaresProblem {
  std::vector<double> start;  // u at the start (its size: the parameters)
  int residuals = 0;
  double lower = 0.0, upper = 1.0;  // the same bounds for every parameter
  double relative_step = 1e-3;      // central differences: h_j = relative_step |u_j|
  int max_iterations = 1;
  double function_tolerance = 1e-6, parameter_tolerance = 1e-8;
  std::optional<double> time_limit_s;
};

// r(u): false when u cannot be evaluated (Ceres then shortens the step).
using Residuals = std::function<bool(const double* u, double* residuals)>;

struct LeastSquaresOutcome {
  enum class End { converged, iteration_limit, failure } end = End::failure;
  std::string message;  // the solver's own
  int successful_steps = 0, unsuccessful_steps = 0;
  std::vector<double> solution;
};

// NSGA-II over a box, two minimised objectives.
struct Nsga2Problem {
  std::vector<double> lower, upper;
  int population = 0, generations = 0;
  unsigned seed = 0;
  // Replaces the first random design once the population is evaluated.
  std::vector<double> first_design;
};

// Objectives of designs stacked row by row (n designs x dimension values) ->
// 2 per design, in the same order.
using BatchFitness = std::function<std::vector<double>(const std::vector<double>& designs)>;

struct Nsga2Hooks {
  std::function<bool()> stop;                       // asked before each generation
  std::function<void(int generations)> generation;  // after each generation
};

struct Nsga2Outcome {
  int generations = 0;
  bool stopped = false;
};

struct DriverLibrary {
  int abi_version = 0;
  std::string ceres_version, pagmo_version;
  LeastSquaresOutcome (*least_squares)(const LeastSquaresProblem&, const Residuals&,
                                       const std::function<bool()>& keep_going) = nullptr;
  Nsga2Outcome (*nsga2)(const Nsga2Problem&, const BatchFitness&, const Nsga2Hooks&) = nullptr;
  // The hypervolume of 2-D points (both minimised), all below ref, against ref.
  double (*hypervolume)(const std::vector<std::array<double, 2>>& points,
                        const std::array<double, 2>& ref) = nullptr;
};

constexpr int kDriverLibraryAbi = 1;
constexpr const char* kDriverPluginName = "libpistonopt_drivers.so";

// The plug-in's table, loaded at the first call (thread-safe); throws
// std::runtime_error naming every place looked in when it is not found, or
// why it cannot be loaded.
const DriverLibrary& driver_library();

// Where it was loaded from, or would be (the first candidate that exists).
std::optional<std::filesystem::path> driver_library_file();

// Adds places to look, after PISTONOPT_DRIVERS_PLUGIN and before the install
// and build trees; effective until the first load.
void add_driver_library_candidates(const std::vector<std::filesystem::path>& paths);

}  // namespace pistonopt

// The plug-in's one exported symbol.
extern "C" const pistonopt::DriverLibrary* pistonopt_driver_library();
