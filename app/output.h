// Results of one simulation for people and for other programs:
//  - the cycle summary as one JSON object and as a short text with units,
//  - cycle.csv: one row per crank step (StepRecord), units in the column names,
//  - PNG plots drawn by gnuplot from cycle.csv (film at the four corners, motion,
//    minimum film, power).
// Every file is written to a temporary name in its final directory and renamed
// into place, so a reader never sees a half-written file.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <variant>
#include <vector>

#include "model/piston_options.h"
#include "model/number_format.h"
#include "model/piston_simulation.h"

namespace pistonopt {

// The summary as one JSON object. Keys carry their unit: power_hydrodynamic_W,
// power_boundary_W, power_total_W, wear_rate_m3_per_s, min_film_um,
// min_film_crank_deg, min_film_xi_mm, min_film_theta_deg, contact_fraction,
// head_land_flow_mm3_per_s, cycles, shooting_iterations, newton_iterations,
// steps_per_cycle, converged, status, message, periodic_residual, wall_time_s.
// Numbers round-trip exactly; non-finite values are written as null.
std::string summary_json(const SimulationSummary& summary);

// The same summary as ordered fields: summary_json's keys, in its order, each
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

std::vector<std::filesystem::path> write_results(const std::filesystem::path& dir,
                                                 const SimulationResult& result);

struct PlotReport {
  bool ok = false;                           // all PNGs were drawn
  std::string message;                       // why not, when !ok
  std::vector<std::filesystem::path> files;  // PNGs written
};

// Writes plots.gp (and cycle.csv if missing) into dir and runs gnuplot there:
// film_corners.png, motion.png, min_film.png, power.png. A missing gnuplot or a
// failed plot is reported in the result, never thrown. title labels the plots.
PlotReport write_plots(const std::filesystem::path& dir, const SimulationResult& result,
                       const PistonModelOptions& options, const std::string& title);

// Helpers of the gnuplot scripts (shared with the study plots).
// 1-based column of a cycle.csv column name (throws std::logic_error if unknown).
int cycle_csv_column(const std::string& name);
// A gnuplot single-quoted string.
std::string gnuplot_quote(const std::string& text);
// Escapes the characters that gnuplot's enhanced text mode interprets (_ ^ { } @ & ~).
std::string gnuplot_enhanced_escape(const std::string& text);
// The temporary name a script draws png_name to (".NAME.part"); run_gnuplot renames it.
std::string gnuplot_part_name(const std::string& png_name);
// Whether a gnuplot executable is on the PATH.
bool gnuplot_available();
// Writes script atomically as dir/script_name and runs gnuplot on it in dir
// (its messages go to stderr). The script draws every name of outputs to its
// gnuplot_part_name; on success each is renamed into place. Failures are
// reported in the result (temporaries removed), never thrown.
PlotReport run_gnuplot(const std::filesystem::path& dir, const std::string& script_name,
                       const std::string& script, const std::vector<std::string>& outputs);

// Small text helpers shared by the reports (simulate, study, optimise).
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
// gnuplot commands selecting pngcairo (else png) at the given size.
std::string png_terminal(int width, int height);

}  // namespace pistonopt
