// One converged piston cycle: secondary dynamics (lateral eccentricity and tilt)
// of the piston in its oil film over one crank revolution, at the periodic
// steady state found by shooting (docs/model.md sections 5-6).
#pragma once

#include <functional>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "model/piston_options.h"

namespace pistonopt {

enum class SimulationStatus {
  not_run,
  converged,          // periodic to NumericsOptions::periodic_tolerance
  not_converged,      // cycle budget spent; results are from the last cycle
  numerical_failure,  // Newton failed in a crank step or a value became non-finite
};
const char* to_string(SimulationStatus status);

// Everything recorded at one crank step.
struct StepRecord {
  double crank_deg = 0.0;             // alpha [deg]
  double cylinder_pressure_Pa = 0.0;  // p_cyl, absolute [Pa]
  double sliding_velocity_m_s = 0.0;  // U [m/s]
  double pin_force_N = 0.0;           // lateral rod force at the wristpin [N]
  double x_cm_m = 0.0;                // lateral position of the centre of mass [m]
  double tilt_rad = 0.0;              // phi [rad]
  double x_cm_rate_m_s = 0.0;         // d x_cm / dt [m/s]
  double tilt_rate_rad_s = 0.0;       // d phi / dt [rad/s]
  double film_skirt_thrust_m = 0.0;   // film at the four corners [m]
  double film_skirt_anti_m = 0.0;
  double film_head_thrust_m = 0.0;
  double film_head_anti_m = 0.0;
  double min_film_m = 0.0;            // minimum over the lubricated area [m]
  double min_film_xi_m = 0.0;         // where: axial position [m]
  double min_film_theta_deg = 0.0;    //        circumferential angle [deg]
  double film_force_N = 0.0;          // F_h [N]
  double film_moment_N_m = 0.0;       // M_h about the CM [N m]
  double contact_force_N = 0.0;       // F_c [N]
  double contact_moment_N_m = 0.0;    // M_c [N m]
  double friction_force_hyd_N = 0.0;  // axial hydrodynamic friction force on the piston [N]
  double friction_force_bdy_N = 0.0;  // axial boundary friction force on the piston [N]
  double friction_moment_N_m = 0.0;   // M_f [N m]
  double power_hyd_W = 0.0;           // P_hyd [W]
  double power_bdy_W = 0.0;           // P_bdy [W]
  double head_land_flow_m3_s = 0.0;   // flow through the head land towards the groove [m^3/s]
  double eom_residual = 0.0;          // scaled equations-of-motion residual at acceptance [-]
};

struct SimulationSummary {
  SimulationStatus status = SimulationStatus::not_run;
  std::string message;                // reason for a non-converged or failed run
  double power_hydrodynamic_W = 0.0;  // cycle mean
  double power_boundary_W = 0.0;      // cycle mean
  double power_total_W = 0.0;
  double wear_rate_m3_per_s = 0.0;  // Archard, cycle mean
  double min_film_m = 0.0;          // over the cycle and the lubricated area
  double min_film_crank_deg = 0.0;
  double min_film_xi_m = 0.0;
  double min_film_theta_deg = 0.0;
  double contact_fraction = 0.0;         // fraction of the cycle with h_min < 3 sigma
  double head_land_flow_m3_per_s = 0.0;  // cycle mean, towards the groove positive
  // Mass-conserving cavitation, over the last cycle (NaN with the other
  // models): (oil in - oil out - change of content) / oil through, and the
  // largest change of a node's content from the cycle's start to its end
  // over the clearance.
  double mass_balance_error = std::numeric_limits<double>::quiet_NaN();
  double content_periodic_residual = std::numeric_limits<double>::quiet_NaN();
  // Of the cylinder pressure cycle (indicated_power_W), the power the piston
  // gives the gas; known before the run, set whatever its status.
  double indicated_power_W = 0.0;
  int cycles = 0;                  // cycles integrated (shooting and plain)
  int coarse_cycles = 0;           // of which at coarser steps (two-level start)
  int coarse_steps_per_cycle = 0;  // at the coarsest step; 0: no coarse start
  long steps_integrated = 0;       // crank steps over all cycles and levels
  int shooting_iterations = 0;
  double periodic_residual = 0.0;  // max(|dx|/c, |dphi| L/c) over one cycle [-]
  double wall_time_s = 0.0;
  int steps_per_cycle = 0;
  int newton_iterations = 0;  // total over all cycles
  long film_evaluations = 0;  // Reynolds solves (film load evaluations), all cycles
  long film_jacobians = 0;    // of which with the pose/rate Jacobian
  // Crank steps of the reported cycle taken in substeps, where a full step's
  // Newton failed (SecondaryDynamics::cut_step).
  int cut_steps = 0;
  // With NumericsOptions::mesh_extrapolation: the estimated relative error of
  // the extrapolated h_min and P_total (model/mesh_extrapolation.h); NaN
  // without the extrapolation.
  double min_film_mesh_error = std::numeric_limits<double>::quiet_NaN();
  double power_total_mesh_error = std::numeric_limits<double>::quiet_NaN();

  bool converged() const { return status == SimulationStatus::converged; }
  std::string brief() const;  // one-line report
};

struct PressureSnapshot {
  double crank_deg = 0.0;
  std::vector<double> xi_m;                      // axial node positions
  std::vector<double> theta_deg;                 // circumferential node positions, half domain
  std::vector<std::vector<double>> pressure_Pa;  // [theta][xi], gauge; NaN-free, 0 off-patch
  // [theta][xi] like pressure_Pa: the film h of the land surface (the groove's
  // depth not added) and the asperity contact pressure (0 where there is no land).
  std::vector<std::vector<double>> film_m;
  std::vector<std::vector<double>> contact_pressure_Pa;
};

struct SimulationResult {
  SimulationSummary summary;
  std::vector<StepRecord> steps;  // the last integrated cycle, one row per step
  std::vector<PressureSnapshot> snapshots;
  // The multistep state (x_cm, phi at the last two steps, then their rates, SI)
  // at the start of the last cycle: on a periodic orbit, a warm start for a
  // neighbouring design (SimulationRequest::warm_start_state). Empty on failure.
  std::vector<double> periodic_state;
  // Two-level start (NumericsOptions::coarse_start_factor): this design's orbit
  // at the coarse step and its defect, periodic_state minus the coarse orbit
  // moved to the fine step; with periodic_state the warm start of a neighbour
  // (SimulationRequest::warm_start_coarse_state / warm_start_defect). Empty
  // when the coarse level did not run or gave no orbit.
  std::vector<double> coarse_periodic_state;
  std::vector<double> coarse_defect;
};

// Progress reports of long runs (the kernel never prints).
struct SimulationProgress {
  int cycle = 0;
  double periodic_residual = 0.0;
  std::string phase;  // "plain" or "shooting"
};
using ProgressCallback = std::function<void(const SimulationProgress&)>;

// Progress inside a cycle: before crank step `step` of `steps_per_cycle`, in the
// `cycle`-th cycle integrated (1-based).
struct StepProgress {
  int cycle = 0;
  int step = 0;
  int steps_per_cycle = 0;
};
using StepProgressCallback = std::function<void(const StepProgress&)>;

class PistonMesh;

// The film's fields at one crank step, per node of the film grid (PistonMesh:
// the half domain theta in [0, pi], node index PistonMesh::node). The spans
// are valid during the call only.
struct StepFields {
  int step = 0;  // 1 .. steps_per_cycle; the last is 360 deg, top dead centre
  int steps_per_cycle = 0;
  double crank_deg = 0.0;     // alpha [deg]
  double time_s = 0.0;        // alpha / omega, from top dead centre [s]
  double wristpin_z_m = 0.0;  // wristpin along the bore axis from the crank centre [m]
  double uncovered_m = 0.0;   // the piston's length from its skirt end outside the bore [m]
  double x_cm_m = 0.0;        // pose of the step (StepRecord)
  double tilt_rad = 0.0;
  const PistonMesh* mesh = nullptr;
  std::span<const double> film_m;               // h of the land surface (groove depth not added)
  std::span<const double> pressure_Pa;          // film pressure, gauge
  std::span<const double> contact_pressure_Pa;  // asperity contact p_c (0 off the land)
  // The axial viscous traction of the oil on the piston, positive towards the
  // head (PistonFilm::axial_shear_stresses): on the land, and on the groove
  // floor at the groove's edge nodes; 0 where there is no such surface in the bore.
  std::span<const double> land_shear_Pa;
  std::span<const double> groove_shear_Pa;
};
using StepFieldsCallback = std::function<void(const StepFields&)>;

// The crank step (1 .. steps_per_cycle) a snapshot asked for at crank_deg is
// taken at: the nearest step, 0 and 360 deg being the last (top dead centre).
int snapshot_step(double crank_deg, int steps_per_cycle);

struct SimulationRequest {
  std::vector<double> snapshot_crank_deg;  // crank angles for pressure snapshots
  // Whether SimulationResult::snapshots also holds, after those of
  // snapshot_crank_deg (one per step asked for, in crank order), the snapshot at
  // the step of the least film (SimulationSummary::min_film_crank_deg) and then
  // the one at the step of the largest |pin force| (the peak side force), both
  // of the reported cycle. No extra film evaluation: the peak's step is known
  // from the cycle's inputs, the least film's fields are copied whenever the
  // running minimum moves.
  bool snapshot_extremes = false;
  // Called at every crank step k of the reported cycle (SimulationResult::steps)
  // with k divisible by step_fields_stride (>= 1), in crank order, after the
  // run: that cycle is integrated once more from its start, which repeats it
  // step for step, with the fields streamed out and nothing kept. Costs one
  // cycle, not counted in the summary; with mesh_extrapolation, of the refined
  // grid. Not called when the run failed. Empty: no fields.
  StepFieldsCallback step_fields;
  int step_fields_stride = 1;
  ProgressCallback progress;  // may be empty
  // Every 1 % of each cycle (may be empty): for cycles long enough that the
  // per-cycle progress leaves minutes without a line.
  StepProgressCallback step_progress;
  // Initial state (x_cm [m], phi [rad], rates); default: centred at rest.
  double initial_x_cm_m = 0.0;
  double initial_tilt_rad = 0.0;
  // Warm start: SimulationResult::periodic_state of a neighbouring design (same
  // numerics.step_deg). The start-up cycle is skipped and the shooting starts
  // from it; if that first cycle fails, the run falls back to a cold start.
  // Empty: cold start from the initial pose at rest.
  std::vector<double> warm_start_state;
  // With warm_start_state, the neighbour's SimulationResult::coarse_periodic_state
  // and coarse_defect: the coarse level starts from the former and the fine start
  // is the coarse orbit found plus the defect. Empty: the warm start skips the
  // coarse level.
  std::vector<double> warm_start_coarse_state;
  std::vector<double> warm_start_defect;
};

// Validates options (throws std::invalid_argument on bad input) and runs.
SimulationResult simulate(const PistonModelOptions& options, const SimulationRequest& request = {});

}  // namespace pistonopt
