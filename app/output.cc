#include "app/output.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "app/field_maps.h"
#include "app/install_dirs.h"
#include "app/report/json_output.h"
#include "model/number_format.h"
#include "optim/figures.h"

namespace pistonopt {
namespace {

namespace fs = std::filesystem;

struct Column {
  const char* name;  // with its unit
  double StepRecord::*field;
  int exponent;  // value in the column's unit = SI value x 10^exponent
};

const std::array<Column, 26> kColumns = {{
    {"crank_deg", &StepRecord::crank_deg, 0},
    {"p_cyl_bar", &StepRecord::cylinder_pressure_Pa, -5},
    {"U_m_s", &StepRecord::sliding_velocity_m_s, 0},
    {"F_pin_N", &StepRecord::pin_force_N, 0},
    {"x_cm_um", &StepRecord::x_cm_m, 6},
    {"tilt_mrad", &StepRecord::tilt_rad, 3},
    {"x_cm_rate_mm_s", &StepRecord::x_cm_rate_m_s, 3},
    {"tilt_rate_rad_s", &StepRecord::tilt_rate_rad_s, 0},
    {"h_skirt_thrust_um", &StepRecord::film_skirt_thrust_m, 6},
    {"h_skirt_anti_um", &StepRecord::film_skirt_anti_m, 6},
    {"h_head_thrust_um", &StepRecord::film_head_thrust_m, 6},
    {"h_head_anti_um", &StepRecord::film_head_anti_m, 6},
    {"h_min_um", &StepRecord::min_film_m, 6},
    {"h_min_xi_mm", &StepRecord::min_film_xi_m, 3},
    {"h_min_theta_deg", &StepRecord::min_film_theta_deg, 0},
    {"F_h_N", &StepRecord::film_force_N, 0},
    {"M_h_N_m", &StepRecord::film_moment_N_m, 0},
    {"F_c_N", &StepRecord::contact_force_N, 0},
    {"M_c_N_m", &StepRecord::contact_moment_N_m, 0},
    {"F_fric_hyd_N", &StepRecord::friction_force_hyd_N, 0},
    {"F_fric_bdy_N", &StepRecord::friction_force_bdy_N, 0},
    {"M_f_N_m", &StepRecord::friction_moment_N_m, 0},
    {"P_hyd_W", &StepRecord::power_hyd_W, 0},
    {"P_bdy_W", &StepRecord::power_bdy_W, 0},
    {"q_head_land_mm3_s", &StepRecord::head_land_flow_m3_s, 9},
    {"eom_residual", &StepRecord::eom_residual, 0},
}};

// x 10^exponent with one correctly rounded operation by an exact power of ten, so
// that e.g. 7.6e5 Pa prints as 7.6 bar (not 7.6000000000000005).
double to_unit(double si, int exponent) {
  double power = 1.0;
  for (int i = 0; i < (exponent < 0 ? -exponent : exponent); ++i) power *= 10.0;
  return exponent < 0 ? si / power : si * power;
}

std::string shell_quote(const std::string& text) {
  std::string out = "'";
  for (const char c : text) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

double cycle_mean(const std::vector<StepRecord>& steps, double StepRecord::*field) {
  if (steps.empty()) return 0.0;
  double sum = 0.0;
  for (const auto& step : steps) sum += step.*field;
  return sum / static_cast<double>(steps.size());
}

}  // namespace

std::string fixed(const char* format, double value) {
  if (!std::isfinite(value)) return "nan";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, value);
  return buffer;
}

std::string gnuplot_quote(const std::string& text) {
  std::string out = "'";
  for (const char c : text) {
    out += c;
    if (c == '\'') out += '\'';
  }
  return out + "'";
}

std::string gnuplot_enhanced_escape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '_' || c == '^' || c == '{' || c == '}' || c == '@' || c == '&' || c == '~') {
      out += '\\';
    }
    out += c;
  }
  return out;
}

std::string gnuplot_part_name(const std::string& png_name) {
  std::string part = ".";
  part += png_name;
  part += ".part";
  return part;
}

bool gnuplot_available() { return std::system("command -v gnuplot > /dev/null 2>&1") == 0; }

fs::path plot_scripts_dir() {
  const fs::path installed = beside_executable(PISTONOPT_PLOTS_FROM_BINDIR);
  std::error_code ec;
  return !installed.empty() && fs::is_directory(installed, ec) ? installed : PISTONOPT_PLOTS_DIR;
}

void GnuplotCall::text(const std::string& name, const std::string& value) {
  statements.push_back(name + " = " + gnuplot_quote(one_line(value)));
}

void GnuplotCall::number(const std::string& name, double value) {
  statements.push_back(name + " = " + (std::isfinite(value) ? shortest(value) : "NaN"));
}

void GnuplotCall::integer(const std::string& name, long long value) {
  statements.push_back(name + " = " + std::to_string(value));
}

void GnuplotCall::texts(const std::string& name, const std::vector<std::string>& values) {
  statements.push_back("array " + name + "[" + std::to_string(values.size()) + "]");
  for (std::size_t i = 0; i < values.size(); ++i) {
    statements.push_back(name + "[" + std::to_string(i + 1) +
                         "] = " + gnuplot_quote(one_line(values[i])));
  }
}

void GnuplotCall::output(const std::string& name, const std::string& png) {
  outputs.emplace_back(name, png);
}

PlotReport run_gnuplot(const fs::path& dir, const std::string& redraw_name,
                       const std::vector<GnuplotCall>& calls) {
  PlotReport report;
  std::error_code ignored;
  const fs::path scripts = plot_scripts_dir();
  // gnuplot's own messages go to stderr so that stdout stays clean (--json).
  std::string command = "cd " + shell_quote(dir.string()) + " && gnuplot";
  std::string redraw = "# Redraws the figures of pistonopt here: gnuplot " + redraw_name + "\n";
  std::vector<std::string> outputs;
  for (const GnuplotCall& call : calls) {
    const fs::path script = scripts / call.script;
    if (!fs::is_regular_file(script, ignored)) {
      report.message = "gnuplot script " + script.string() + " not found; plots skipped";
      return report;
    }
    std::string run_statements;
    redraw += "\n";
    if (!call.comment.empty()) redraw += "# " + one_line(call.comment) + "\n";
    const auto add = [&](const std::string& run, const std::string& redrawn) {
      run_statements += (run_statements.empty() ? "" : "; ") + run;
      redraw += redrawn + "\n";
    };
    for (const auto& statement : call.statements) add(statement, statement);
    for (const auto& [name, png] : call.outputs) {
      add(name + " = " + gnuplot_quote(gnuplot_part_name(png)), name + " = " + gnuplot_quote(png));
      outputs.push_back(png);
    }
    redraw += "load " + gnuplot_quote(script.string()) + "\n";
    command += " -e " + shell_quote(run_statements) + " " + shell_quote(script.string());
  }
  write_file_atomic(dir / redraw_name, redraw);

  const int status = std::system((command + " 1>&2").c_str());
  if (status != 0) {
    for (const auto& name : outputs) fs::remove(dir / gnuplot_part_name(name), ignored);
    report.message = "gnuplot failed (exit status " + std::to_string(status) + ") drawing " +
                     (dir / redraw_name).string();
    return report;
  }
  for (const auto& name : outputs) {
    const fs::path part = dir / gnuplot_part_name(name);
    std::error_code ec;
    fs::rename(part, dir / name, ec);
    if (ec) {
      fs::remove(part, ignored);
      report.message = "gnuplot did not write " + name;
      return report;
    }
    report.files.push_back(dir / name);
  }
  report.ok = true;
  return report;
}

OrderedJson json_number_value(double value) {
  constexpr double kExactIntegers = 9007199254740992.0;  // 2^53
  if (!std::isfinite(value)) return nullptr;
  // -0 stays a double ("-0.0"): as an integer it would read back as +0.
  const bool whole = std::trunc(value) == value && std::abs(value) < kExactIntegers;
  if (whole && !(value == 0.0 && std::signbit(value))) return static_cast<std::int64_t>(value);
  return value;
}

OrderedJson json_field_value(const SummaryField::Value& value) {
  if (const double* number = std::get_if<double>(&value)) return json_number_value(*number);
  if (const int* integer = std::get_if<int>(&value)) return *integer;
  if (const bool* flag = std::get_if<bool>(&value)) return *flag;
  return std::get<std::string>(value);
}

std::string json_document(const OrderedJson& document) {
  return document.dump(2, ' ', false, OrderedJson::error_handler_t::replace) + "\n";
}

std::string json_quote(const std::string& text) {
  return OrderedJson(text).dump(-1, ' ', false, OrderedJson::error_handler_t::replace);
}

std::string json_value(const SummaryField::Value& value) {
  return json_field_value(value).dump(-1, ' ', false, OrderedJson::error_handler_t::replace);
}

// A run that failed numerically (or never ran) completed no cycle: its cycle
// figures are the summary's defaults, not results (the model returns them only
// for converged and not_converged runs), and are reported as NaN (JSON null).
namespace {
// The work line of the text summary: crank steps over all levels of the
// two-level start and film evaluations.
std::string work_text(const SimulationSummary& s) {
  std::ostringstream out;
  out << "work                 " << s.steps_integrated << " crank steps";
  if (s.coarse_cycles > 0) {
    out << " (" << s.coarse_cycles << " of the cycles at coarser steps, the coarsest "
        << s.coarse_steps_per_cycle << " per cycle)";
  }
  out << ", " << s.film_evaluations << " film evaluations (" << s.film_jacobians
      << " with the Jacobian)";
  if (s.cut_steps > 0) {
    out << "; " << s.cut_steps << (s.cut_steps == 1 ? " step" : " steps")
        << " of the cycle taken in substeps";
  }
  out << "\n";
  return out.str();
}
}  // namespace

std::vector<SummaryField> summary_fields(const SimulationSummary& s) {
  std::vector<SummaryField> fields = {
      {"status", std::string(to_string(s.status))},
      {"converged", s.converged()},
      {"message", s.message},
  };
  for (const FigureSpec& spec : figure_table()) {
    const double value = figure_value(spec.id, s);
    if (spec.integer) {
      fields.push_back({spec.name, static_cast<int>(value)});
    } else {
      fields.push_back({spec.name, value});
    }
  }
  return fields;
}

std::string summary_json(const SimulationSummary& s, const ModelConfig& inputs,
                         const std::vector<std::string>& warnings) {
  OrderedJson document = OrderedJson::object();
  document["version"] = version_json();
  for (const SummaryField& field : summary_fields(s)) {
    document[field.key] = json_field_value(field.value);
  }
  document["warnings"] = warnings;
  document["inputs"] = inputs_json(inputs);
  return json_document(document);
}

std::string summary_text(const SimulationSummary& s) {
  std::ostringstream out;
  out << "status               " << to_string(s.status);
  if (!s.message.empty()) out << " (" << s.message << ")";
  out << "\n";
  if (!has_cycle_figures(s)) {
    out << "                     no cycle was completed: there are no figures\n"
        << "cycles               " << s.cycles << " (" << s.newton_iterations
        << " Newton iterations)\n"
        << "wall time            " << fixed("%.3f", s.wall_time_s) << " s\n";
    return out.str();
  }
  if (!s.converged()) {
    out << "                     NOT at the periodic steady state: the figures below are "
           "from the last cycle integrated\n";
  }
  out << "hydrodynamic power   " << fixed("%.4g", s.power_hydrodynamic_W) << " W\n"
      << "boundary power       " << fixed("%.4g", s.power_boundary_W) << " W\n"
      << "total power          " << fixed("%.4g", s.power_total_W) << " W ("
      << fixed("%.2g", 100.0 * s.power_total_W / s.indicated_power_W)
      << " % of the indicated power, " << fixed("%.4g", s.indicated_power_W) << " W)\n"
      << "wear rate            " << fixed("%.4g", s.wear_rate_m3_per_s) << " m^3/s\n"
      << "minimum film         " << fixed("%.4g", s.min_film_m * 1e6) << " um at crank "
      << fixed("%.1f", s.min_film_crank_deg)
      << " deg, xi = " << fixed("%.3f", s.min_film_xi_m * 1e3)
      << " mm from the skirt, theta = " << fixed("%.1f", s.min_film_theta_deg) << " deg\n"
      << "contact fraction     " << fixed("%.4g", 100.0 * s.contact_fraction)
      << " % of the cycle with h_min < 3 sigma\n"
      << "head-land flow       " << fixed("%.4g", s.head_land_flow_m3_per_s * 1e9)
      << " mm^3/s (towards the groove)\n"
      << "cycles               " << s.cycles << " (" << s.shooting_iterations
      << " shooting iterations, " << s.steps_per_cycle << " steps per cycle, "
      << s.newton_iterations << " Newton iterations)\n"
      << work_text(s) << "periodic residual    " << fixed("%.3g", s.periodic_residual) << "\n";
  if (std::isfinite(s.min_film_mesh_error) || std::isfinite(s.power_total_mesh_error)) {
    out << "mesh extrapolation   Richardson, order 2, from the grid and its refinement; "
           "estimated error h_min "
        << fixed("%.2g", 100.0 * s.min_film_mesh_error) << " %, P_total "
        << fixed("%.2g", 100.0 * s.power_total_mesh_error) << " %\n";
  }
  out << "wall time            " << fixed("%.3f", s.wall_time_s) << " s\n";
  return out.str();
}

std::vector<std::string> cycle_csv_columns() {
  std::vector<std::string> names;
  for (const auto& column : kColumns) names.emplace_back(column.name);
  return names;
}

std::string cycle_csv(const std::vector<StepRecord>& steps) {
  std::string out;
  for (std::size_t i = 0; i < kColumns.size(); ++i) {
    if (i > 0) out += ',';
    out += kColumns[i].name;
  }
  out += '\n';
  for (const auto& step : steps) {
    for (std::size_t i = 0; i < kColumns.size(); ++i) {
      if (i > 0) out += ',';
      const double value = to_unit(step.*kColumns[i].field, kColumns[i].exponent);
      out += std::isfinite(value) ? shortest(value) : "nan";
    }
    out += '\n';
  }
  return out;
}

std::vector<std::vector<double>> cycle_csv_values(const std::vector<StepRecord>& steps) {
  std::vector<std::vector<double>> values(kColumns.size());
  for (std::size_t i = 0; i < kColumns.size(); ++i) {
    values[i].reserve(steps.size());
    for (const auto& step : steps) {
      values[i].push_back(to_unit(step.*kColumns[i].field, kColumns[i].exponent));
    }
  }
  return values;
}

void write_file_atomic(const fs::path& path, const std::string& content) {
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  std::string temp_name = ".";
  temp_name += path.filename().string();
  temp_name += ".tmp-";
  temp_name += std::to_string(::getpid());
  const fs::path temp = dir / temp_name;
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot create " + temp.string());
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.close();
    if (!out) {
      std::error_code ignored;
      fs::remove(temp, ignored);
      throw std::runtime_error("cannot write " + temp.string());
    }
  }
  std::error_code ec;
  fs::rename(temp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    throw std::runtime_error("cannot rename " + temp.string() + " to " + path.string() + ": " +
                             ec.message());
  }
}

std::vector<fs::path> write_results(const fs::path& dir, const SimulationResult& result,
                                    const ModelConfig& inputs,
                                    const std::vector<std::string>& warnings) {
  fs::create_directories(dir);
  const fs::path summary = dir / "summary.json";
  const fs::path cycle = dir / "cycle.csv";
  write_file_atomic(summary, summary_json(result.summary, inputs, warnings));
  write_file_atomic(cycle, cycle_csv(result.steps));
  return {summary, cycle};
}

BoundaryPowerAxis boundary_power_axis(const std::vector<StepRecord>& steps) {
  BoundaryPowerAxis axis;
  double peak_hyd = 0.0;
  double least = std::numeric_limits<double>::infinity();  // least positive boundary power
  for (const StepRecord& step : steps) {
    peak_hyd = std::max(peak_hyd, std::abs(step.power_hyd_W));
    axis.peak_W = std::max(axis.peak_W, step.power_bdy_W);
    if (step.power_bdy_W > 0.0) least = std::min(least, step.power_bdy_W);
  }
  axis.shown = axis.peak_W > 0.0 && axis.peak_W > kBoundaryPowerShown * peak_hyd;
  if (!axis.shown) return axis;
  const double top = std::max(axis.peak_W, peak_hyd);
  axis.low_W = std::pow(10.0, std::floor(std::log10(std::max(least, kBoundaryPowerShown * top))));
  axis.high_W = std::pow(10.0, std::ceil(std::log10(top)));
  if (axis.high_W <= axis.low_W) axis.high_W = 10.0 * axis.low_W;
  return axis;
}

namespace {

// The call of app/plots/cycle.gp for the crank-angle plots.
GnuplotCall cycle_plot_call(const SimulationResult& result, const PistonModelOptions& options,
                            const std::string& title) {
  const SimulationSummary& s = result.summary;
  GnuplotCall call("cycle.gp");
  call.text("run_title", gnuplot_enhanced_escape(title + " — " + to_string(s.status)));
  call.text("power_total", fixed("%.4g", s.power_total_W));
  call.text("min_film", fixed("%.3g", s.min_film_m * 1e6));
  call.number("clearance", options.piston.clearance_m * 1e6);
  call.number("contact", 3.0 * options.surface.roughness_m * 1e6);
  call.text("mean_hyd", fixed("%.4g", cycle_mean(result.steps, &StepRecord::power_hyd_W)));
  call.text("mean_bdy", fixed("%.4g", cycle_mean(result.steps, &StepRecord::power_bdy_W)));
  double p_cyl_peak = 0.0;
  for (const StepRecord& step : result.steps) {
    p_cyl_peak = std::max(p_cyl_peak, step.cylinder_pressure_Pa);
  }
  // Head room above the peak at top dead centre, so that the trace stays inside its axis.
  call.number("p_cyl_top", p_cyl_peak > 0.0 ? 1.1 * p_cyl_peak * 1e-5 : 1.0);
  const BoundaryPowerAxis bdy = boundary_power_axis(result.steps);
  call.integer("bdy_shown", bdy.shown ? 1 : 0);
  call.number("bdy_low", bdy.low_W);
  call.number("bdy_high", bdy.high_W);
  call.text("bdy_peak", fixed("%.2g", bdy.peak_W));
  call.output("film_corners_output", "film_corners.png");
  call.output("motion_output", "motion.png");
  call.output("min_film_output", "min_film.png");
  call.output("forces_output", "forces.png");
  call.output("power_output", "power.png");
  return call;
}

// The maps of an earlier run in the same directory.
void remove_field_maps(const fs::path& dir) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.starts_with("map_") && name.ends_with("deg.csv")) fs::remove(entry.path(), ec);
  }
  for (const std::string& name : field_map_pngs()) fs::remove(dir / name, ec);
}

}  // namespace

PlotReport write_plots(const fs::path& dir, const SimulationResult& result,
                       const PistonModelOptions& options, const std::string& title,
                       const std::vector<MapAngle>& maps) {
  PlotReport report;
  // Plots of an earlier run in the same directory would not match its new
  // summary: they go first, whatever happens next.
  std::error_code ignored;
  for (const char* name :
       {"film_corners.png", "motion.png", "min_film.png", "forces.png", "power.png"}) {
    fs::remove(dir / name, ignored);
  }
  remove_field_maps(dir);
  if (result.steps.empty()) {
    report.message = "no crank steps were recorded; plots skipped";
    return report;
  }
  if (!gnuplot_available()) {
    report.message = "gnuplot not found (install gnuplot-nox); plots skipped";
    return report;
  }
  fs::create_directories(dir);
  if (!fs::exists(dir / "cycle.csv")) write_file_atomic(dir / "cycle.csv", cycle_csv(result.steps));
  std::vector<GnuplotCall> calls = {cycle_plot_call(result, options, title)};
  std::vector<fs::path> map_files;
  if (!maps.empty()) {
    try {
      calls.push_back(field_map_call(dir, result, options, maps, title, map_files));
    } catch (const std::runtime_error& e) {
      report.message = std::string(e.what()) + "; maps skipped";
    }
  }
  const std::string skipped = report.message;
  report = run_gnuplot(dir, "plots.gp", calls);
  report.files.insert(report.files.begin(), map_files.begin(), map_files.end());
  if (report.ok && !skipped.empty()) {
    report.ok = false;
    report.message = skipped;
  }
  return report;
}

double corner_film_top_um(const std::vector<const SimulationResult*>& runs, double floor_um) {
  double top = std::isfinite(floor_um) ? floor_um : 0.0;
  for (const SimulationResult* run : runs) {
    for (const StepRecord& step : run->steps) {
      top = std::max({top, step.film_skirt_thrust_m * 1e6, step.film_skirt_anti_m * 1e6,
                      step.film_head_thrust_m * 1e6, step.film_head_anti_m * 1e6});
    }
  }
  return top > 0.0 && std::isfinite(top) ? 1.1 * top : 1.0;
}

std::string pressure_field_csv(const PressureSnapshot& snapshot) {
  std::ostringstream s;
  s.precision(10);
  s << "theta_deg";
  for (double xi : snapshot.xi_m) s << ",xi_" << xi * 1e3 << "_mm";
  s << "\n";
  for (size_t j = 0; j < snapshot.theta_deg.size(); ++j) {
    s << snapshot.theta_deg[j];
    for (double p : snapshot.pressure_Pa[j]) s << "," << p * 1e-5;
    s << "\n";
  }
  return s.str();
}

std::filesystem::path write_pressure_field(const std::filesystem::path& dir,
                                           const PressureSnapshot& snapshot) {
  // The crank angle in [0, 360): the step at 360 deg is top dead centre, 0 deg.
  const double angle = std::fmod(snapshot.crank_deg, 360.0);
  std::ostringstream name;
  name << "pressure_" << (angle < 0.0 ? angle + 360.0 : angle) << "deg.csv";
  const std::filesystem::path path = dir / name.str();
  write_file_atomic(path, pressure_field_csv(snapshot));
  return path;
}

std::string one_line(const std::string& text) {
  std::string out = text;
  for (char& c : out) {
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  }
  return out;
}

std::string aligned_table(const std::vector<std::vector<std::string>>& rows,
                          std::size_t left_columns) {
  std::vector<std::size_t> width;
  for (const auto& row : rows) {
    width.resize(std::max(width.size(), row.size()), 0);
    for (std::size_t k = 0; k < row.size(); ++k) {
      width[k] = std::max(width[k], display_width(row[k]));
    }
  }
  std::string out;
  for (const auto& row : rows) {
    std::string line;
    for (std::size_t k = 0; k < row.size(); ++k) {
      const std::string pad(width[k] - display_width(row[k]), ' ');
      if (k > 0) line += "  ";
      line += k < left_columns ? row[k] + pad : pad + row[k];
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out += line + "\n";
  }
  return out;
}

std::string markdown_row(const std::vector<std::string>& cells) {
  std::string out = "|";
  for (const auto& cell : cells) {
    // Appended piecewise: GCC 12 warns (-Wrestrict, a false positive) on " " + s + " |".
    out += ' ';
    out += markdown_cell(cell);
    out += " |";
  }
  return out + "\n";
}

std::string markdown_cell(const std::string& text) {
  std::string out;
  for (const char c : one_line(text)) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

std::size_t display_width(const std::string& text) {
  std::size_t n = 0;
  for (const char c : text) n += (static_cast<unsigned char>(c) & 0xC0) != 0x80 ? 1 : 0;
  return n;
}

}  // namespace pistonopt
