// The figures of one simulated cycle, each declared once: its name (also its
// JSON key and CSV column), unit, meaning, whether it is a physical figure of
// the design or a solver counter, and how it is read from SimulationSummary.
// Outputs, history files, reports and the design problem all take figures from
// this table; only physical figures can be an objective or a constraint.
#pragma once

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "model/piston_simulation.h"

namespace pistonopt {

enum class Figure {
  power_hydrodynamic,
  power_boundary,
  power_total,
  wear_rate,
  min_film,
  min_film_crank,
  min_film_xi,
  min_film_theta,
  contact_fraction,
  head_land_flow,
  indicated_power,
  cycles,
  shooting_iterations,
  newton_iterations,
  steps_per_cycle,
  coarse_cycles,
  steps_integrated,
  film_evaluations,
  film_jacobians,
  cut_steps,
  periodic_residual,
  wall_time,
  min_film_mesh_error,
  power_total_mesh_error,
  mass_balance_error,
  content_periodic_residual,
};

// physical: a property of the design (can be optimised or constrained);
// solver: how the answer was computed (reported, never optimised).
enum class FigureKind { physical, solver };

struct FigureSpec {
  Figure id;
  const char* name;   // JSON key and CSV column, the unit as suffix: "power_total_W"
  const char* unit;   // "W", "um", "m3_per_s", "-" ...
  const char* label;  // words for axes and tables: "total friction power"
  FigureKind kind;
  bool integer;  // a count (written without a decimal point)
  // The value in `unit`. Physical figures exist only when a cycle was completed
  // (converged or not_converged): otherwise NaN.
  double (*read)(const SimulationSummary&);
};

// Every figure, in output order.
const std::vector<FigureSpec>& figure_table();
const FigureSpec& figure_spec(Figure figure);
// The figure of a name, if there is one.
std::optional<Figure> find_figure(std::string_view name);
// Names of the physical figures (those an objective or a constraint may name).
std::vector<std::string> physical_figure_names();

// Whether the summary holds the figures of a completed cycle.
bool has_cycle_figures(const SimulationSummary& summary);
// The value of one figure in its unit (NaN for a physical figure without a cycle).
double figure_value(Figure figure, const SimulationSummary& summary);
// Whether a figure is reported only by some runs (NaN in the others, which is
// no fault): the mesh-error estimates, of numerics.mesh_extrapolation only,
// and the oil balance figures, of mass-conserving cavitation only.
bool figure_optional(Figure figure);
// Every figure by name, in its unit; an optional figure the run does not
// report (NaN) is left out.
std::map<std::string, double> summary_figures(const SimulationSummary& summary);

}  // namespace pistonopt
