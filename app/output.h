// Results of one simulation for people and for other programs:
//  - the cycle summary as one JSON object and as a short text with units,
//  - cycle.csv: one row per crank step (StepRecord), units in the column names,
//  - PNG plots drawn by gnuplot from cycle.csv (film at the four corners, motion,
//    minimum film, forces, friction power) and the maps of the film on the
//    unwrapped piston (app/field_maps.h).
// Every file is written to a temporary name in its final directory and renamed
// into place, so a reader never sees a half-written file.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "model/number_format.h"
#include "model/piston_options.h"
#include "model/piston_simulation.h"
#include "optim/model_config.h"

namespace pistonopt {

// The summary as one JSON object. Keys carry their unit: power_hydrodynamic_W,
// power_boundary_W, power_total_W, wear_rate_m3_per_s, min_film_um,
// min_film_crank_deg, min_film_xi_mm, min_film_theta_deg, contact_fraction,
// head_land_flow_mm3_per_s, indicated_power_W, cycles, shooting_iterations, newton_iterations,
// steps_per_cycle, converged, status, message, periodic_residual, wall_time_s.
// Numbers round-trip exactly; non-finite values are written as null. First the
// `version` of the program; then the figures, the run's `warnings`
// (optim/plausibility.h), an array, empty when there are none, and last its
// `inputs`, every key of the config with its value in the run (app/provenance.h).
// Throws ConfigError when the config does not build.
std::string summary_json(const SimulationSummary& summary, const ModelConfig& inputs,
                         const std::vector<std::string>& warnings = {});

// The same summary as ordered fields: summary_json's keys but warnings, in its order, each
// value in the unit its key names. For tables of many runs (optim/study_output.h).
struct SummaryField {
  using Value = std::variant<double, int, bool, std::string>;
  std::string key;
  Value value;
};
std::vector<SummaryField> summary_fields(const SimulationSummary& summary);

// JSON text of a string (quoted, escaped) and of a field value (whole numbers
// below 2^53 without a fraction, other numbers in a form that reads back
// exactly, non-finite numbers as null), as summary_json writes them.
std::string json_quote(const std::string& text);
std::string json_value(const SummaryField::Value& value);

// A few lines of text with units, for the terminal.
std::string summary_text(const SimulationSummary& summary);

// Header line (column names with units) of cycle.csv, and the whole file.
std::vector<std::string> cycle_csv_columns();
std::string cycle_csv(const std::vector<StepRecord>& steps);
// The numbers of cycle.csv: one vector per column (cycle_csv_columns order), one
// value per step, in the column's unit.
std::vector<std::vector<double>> cycle_csv_values(const std::vector<StepRecord>& steps);

// Writes content to path through a temporary file in the same directory and a
// rename. Throws std::runtime_error on failure (the temporary is removed).
void write_file_atomic(const std::filesystem::path& path, const std::string& content);

// Writes summary.json and cycle.csv into dir (created if missing). Returns the
// paths written.
// The film pressure field of one snapshot as CSV: one row per circumferential
// node (theta_deg first), one column per axial node (header: xi in mm), gauge
// pressure in bar; written atomically as DIR/pressure_<deg>deg.csv.
std::string pressure_field_csv(const PressureSnapshot& snapshot);
std::filesystem::path write_pressure_field(const std::filesystem::path& dir,
                                           const PressureSnapshot& snapshot);

// summary.json (with the inputs and the warnings) and cycle.csv.
std::vector<std::filesystem::path> write_results(const std::filesystem::path& dir,
                                                 const SimulationResult& result,
                                                 const ModelConfig& inputs,
                                                 const std::vector<std::string>& warnings = {});

struct PlotReport {
  bool ok = false;                           // all PNGs were drawn
  std::string message;                       // why not, when !ok
  std::vector<std::filesystem::path> files;  // PNGs written
};

// How power.png draws the boundary power: left out when its cycle peak is at
// most kBoundaryPowerShown of the hydrodynamic power's (the round-off of a full
// film), else on a log axis [low_W, high_W] of whole decades, from the least
// positive boundary power (no lower than kBoundaryPowerShown of the larger
// peak) up to the larger peak.
inline constexpr double kBoundaryPowerShown = 1e-6;
struct BoundaryPowerAxis {
  bool shown = false;
  double low_W = 0.0;   // when shown
  double high_W = 0.0;  // when shown
  double peak_W = 0.0;  // the cycle peak of the boundary power
};
BoundaryPowerAxis boundary_power_axis(const std::vector<StepRecord>& steps);

// Draws film_corners.png, motion.png, min_film.png, forces.png and power.png
// into dir with app/plots/cycle.gp from dir/cycle.csv (written if missing), and
// with maps non-empty the maps of the film at those crank angles
// (app/field_maps.h: map_<deg>deg.csv, film_map.png, pressure_map.png,
// contact_map.png, from result's snapshots at them); writes plots.gp, which
// redraws them all. A missing gnuplot or a failed plot is reported in the
// result, never thrown. title labels the plots.
// One map of the film: the crank angle [deg] it is drawn at and what it is
// ("top dead centre").
struct MapAngle {
  double crank_deg = 0.0;
  std::string label;
};
PlotReport write_plots(const std::filesystem::path& dir, const SimulationResult& result,
                       const PistonModelOptions& options, const std::string& title,
                       const std::vector<MapAngle>& maps = {});

// The top [µm] of one film axis for the four corner panels of runs (study and
// optimise plots), so that the panels compare: a tenth above the largest corner
// film of the runs and floor_um (the clearance line; NaN: none).
double corner_film_top_um(const std::vector<const SimulationResult*>& runs, double floor_um);

// The plots are drawn by the gnuplot scripts of app/plots (cycle.gp, study.gp,
// optimise.gp, pareto.gp), which read the CSV outputs in the output directory;
// each takes its parameters (titles, numbers, file names) as gnuplot variables,
// described at its top. plot_scripts_dir is where they are read from: those an
// installed tree has beside the executable (share/pistonopt/plots,
// app/install_dirs.h), else the source tree's app/plots (PISTONOPT_PLOTS_DIR,
// set by CMake).
std::filesystem::path plot_scripts_dir();

// One run of a plot script: the parameters, then the script.
struct GnuplotCall {
  explicit GnuplotCall(std::string script_name) : script(std::move(script_name)) {}

  std::string script;                   // a file of plot_scripts_dir(), e.g. "cycle.gp"
  std::string comment;                  // a line of the redraw script before the parameters
  std::vector<std::string> statements;  // gnuplot statements setting the parameters
  // (variable, PNG name): the variable is set to the file the figure is drawn to.
  std::vector<std::pair<std::string, std::string>> outputs;

  // name = 'value' (a gnuplot string; text that enhanced mode shows is escaped
  // by the caller, gnuplot_enhanced_escape).
  void text(const std::string& name, const std::string& value);
  // name = the shortest round-trip form of value, NaN when it is not finite.
  void number(const std::string& name, double value);
  void integer(const std::string& name, long long value);
  // A gnuplot array name[1..n] of strings.
  void texts(const std::string& name, const std::vector<std::string>& values);
  // The figure png: the script draws it to the variable's file.
  void output(const std::string& name, const std::string& png);
};

// Helpers of the plots.
// A gnuplot single-quoted string.
std::string gnuplot_quote(const std::string& text);
// Escapes the characters that gnuplot's enhanced text mode interprets (_ ^ { } @ & ~).
std::string gnuplot_enhanced_escape(const std::string& text);
// The temporary name a figure is drawn to (".NAME.part"); run_gnuplot renames it.
std::string gnuplot_part_name(const std::string& png_name);
// Whether a gnuplot executable is on the PATH.
bool gnuplot_available();
// Runs gnuplot in dir on the calls in order, each as -e "<its statements>"
// <its script> (its messages go to stderr), every output drawn to its
// gnuplot_part_name; on success each is renamed into place. Writes
// dir/redraw_name, a gnuplot script that sets the same parameters (the outputs
// to their final names) and loads the same scripts. Failures (a script not
// found, gnuplot failing) are reported in the result (temporaries removed),
// never thrown.
PlotReport run_gnuplot(const std::filesystem::path& dir, const std::string& redraw_name,
                       const std::vector<GnuplotCall>& calls);

// Small text helpers shared by the reports (simulate, study, optimise, sample).
// One number through a printf format ("%.4g"); "nan" when it is not finite.
std::string fixed(const char* format, double value);
std::string one_line(const std::string& text);       // newlines and tabs to spaces
std::string markdown_cell(const std::string& text);  // one line, '|' escaped
// Rows as aligned text columns two spaces apart: the first left_columns columns
// left-aligned, the others right-aligned (UTF-8 aware); an empty row is a
// blank line. Trailing spaces are trimmed.
std::string aligned_table(const std::vector<std::vector<std::string>>& rows,
                          std::size_t left_columns);
// "| a | b |" and a newline, each cell through markdown_cell.
std::string markdown_row(const std::vector<std::string>& cells);
std::size_t display_width(const std::string& text);  // UTF-8 code points

}  // namespace pistonopt
