#include "optim/figures.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace pistonopt {
namespace {

using S = SimulationSummary;
constexpr FigureKind kPhysical = FigureKind::physical;
constexpr FigureKind kSolver = FigureKind::solver;

const std::vector<FigureSpec> kFigures = {
    {Figure::power_hydrodynamic, "power_hydrodynamic_W", "W", "hydrodynamic friction power",
     kPhysical, false, [](const S& s) { return s.power_hydrodynamic_W; }},
    {Figure::power_boundary, "power_boundary_W", "W", "boundary friction power", kPhysical, false,
     [](const S& s) { return s.power_boundary_W; }},
    {Figure::power_total, "power_total_W", "W", "total friction power", kPhysical, false,
     [](const S& s) { return s.power_total_W; }},
    {Figure::wear_rate, "wear_rate_m3_per_s", "m3_per_s", "Archard wear rate", kPhysical, false,
     [](const S& s) { return s.wear_rate_m3_per_s; }},
    {Figure::min_film, "min_film_um", "um", "minimum film thickness", kPhysical, false,
     [](const S& s) { return s.min_film_m * 1e6; }},
    {Figure::min_film_crank, "min_film_crank_deg", "deg", "crank angle of the minimum film",
     kPhysical, false, [](const S& s) { return s.min_film_crank_deg; }},
    {Figure::min_film_xi, "min_film_xi_mm", "mm", "axial position of the minimum film", kPhysical,
     false, [](const S& s) { return s.min_film_xi_m * 1e3; }},
    {Figure::min_film_theta, "min_film_theta_deg", "deg",
     "circumferential angle of the minimum film", kPhysical, false,
     [](const S& s) { return s.min_film_theta_deg; }},
    {Figure::contact_fraction, "contact_fraction", "-",
     "fraction of the cycle with h_min < 3 sigma", kPhysical, false,
     [](const S& s) { return s.contact_fraction; }},
    {Figure::head_land_flow, "head_land_flow_mm3_per_s", "mm3_per_s",
     "oil flow through the head land towards the groove", kPhysical, false,
     [](const S& s) { return s.head_land_flow_m3_per_s * 1e9; }},
    {Figure::indicated_power, "indicated_power_W", "W",
     "indicated power of the cylinder pressure cycle", kPhysical, false,
     [](const S& s) { return s.indicated_power_W; }},
    {Figure::cycles, "cycles", "-", "cycles integrated", kSolver, true,
     [](const S& s) { return static_cast<double>(s.cycles); }},
    {Figure::shooting_iterations, "shooting_iterations", "-", "shooting iterations", kSolver, true,
     [](const S& s) { return static_cast<double>(s.shooting_iterations); }},
    {Figure::newton_iterations, "newton_iterations", "-", "Newton iterations", kSolver, true,
     [](const S& s) { return static_cast<double>(s.newton_iterations); }},
    {Figure::steps_per_cycle, "steps_per_cycle", "-", "crank steps per cycle", kSolver, true,
     [](const S& s) { return static_cast<double>(s.steps_per_cycle); }},
    {Figure::coarse_cycles, "coarse_cycles", "-", "cycles at coarser steps", kSolver, true,
     [](const S& s) { return static_cast<double>(s.coarse_cycles); }},
    {Figure::steps_integrated, "steps_integrated", "-", "crank steps integrated", kSolver, true,
     [](const S& s) { return static_cast<double>(s.steps_integrated); }},
    {Figure::film_evaluations, "film_evaluations", "-", "film evaluations", kSolver, true,
     [](const S& s) { return static_cast<double>(s.film_evaluations); }},
    {Figure::film_jacobians, "film_jacobians", "-", "film Jacobians", kSolver, true,
     [](const S& s) { return static_cast<double>(s.film_jacobians); }},
    {Figure::cut_steps, "cut_steps", "-", "crank steps of the cycle taken in substeps", kSolver,
     true, [](const S& s) { return static_cast<double>(s.cut_steps); }},
    {Figure::periodic_residual, "periodic_residual", "-", "periodic residual", kSolver, false,
     [](const S& s) { return s.periodic_residual; }},
    {Figure::wall_time, "wall_time_s", "s", "wall time of the simulation", kSolver, false,
     [](const S& s) { return s.wall_time_s; }},
    {Figure::min_film_mesh_error, "min_film_mesh_error", "-",
     "estimated relative mesh error of the extrapolated h_min", kSolver, false,
     [](const S& s) { return s.min_film_mesh_error; }},
    {Figure::power_total_mesh_error, "power_total_mesh_error", "-",
     "estimated relative mesh error of the extrapolated P_total", kSolver, false,
     [](const S& s) { return s.power_total_mesh_error; }},
    {Figure::mass_balance_error, "mass_balance_error", "-",
     "relative oil mass balance error of the cycle (mass-conserving cavitation)", kSolver, false,
     [](const S& s) { return s.mass_balance_error; }},
    {Figure::content_periodic_residual, "content_periodic_residual", "-",
     "largest change of a node's oil content over the cycle, over the clearance", kSolver, false,
     [](const S& s) { return s.content_periodic_residual; }},
};

}  // namespace

const std::vector<FigureSpec>& figure_table() { return kFigures; }

const FigureSpec& figure_spec(Figure figure) {
  for (const auto& spec : kFigures) {
    if (spec.id == figure) return spec;
  }
  throw std::logic_error("figure_spec: a Figure without a table entry");
}

std::optional<Figure> find_figure(std::string_view name) {
  for (const auto& spec : kFigures) {
    if (name == spec.name) return spec.id;
  }
  return std::nullopt;
}

std::vector<std::string> physical_figure_names() {
  std::vector<std::string> names;
  for (const auto& spec : kFigures) {
    if (spec.kind == FigureKind::physical) names.emplace_back(spec.name);
  }
  return names;
}

bool has_cycle_figures(const SimulationSummary& s) {
  return s.status == SimulationStatus::converged || s.status == SimulationStatus::not_converged;
}

double figure_value(Figure figure, const SimulationSummary& summary) {
  const FigureSpec& spec = figure_spec(figure);
  if (spec.kind == FigureKind::physical && !has_cycle_figures(summary)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return spec.read(summary);
}

bool figure_optional(Figure figure) {
  return figure == Figure::min_film_mesh_error || figure == Figure::power_total_mesh_error ||
         figure == Figure::mass_balance_error || figure == Figure::content_periodic_residual;
}

std::map<std::string, double> summary_figures(const SimulationSummary& summary) {
  std::map<std::string, double> figures;
  for (const auto& spec : kFigures) {
    const double value = figure_value(spec.id, summary);
    if (figure_optional(spec.id) && std::isnan(value)) continue;  // not reported by this run
    figures[spec.name] = value;
  }
  return figures;
}

}  // namespace pistonopt
