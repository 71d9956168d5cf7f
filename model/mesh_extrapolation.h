// Richardson extrapolation of the cycle figures to the mesh limit
// (NumericsOptions::mesh_extrapolation, docs/model.md section "Mesh
// extrapolation").
//
// The cycle is simulated on the chosen grid (spacing h) and on its refinement
// with every spacing halved (h/2, refined_mesh_options). The finite-volume
// Reynolds discretisation and the trapezoidal load and shear integrals are
// second order in the spacing, so a figure f(h) = f_0 + C h^2 + O(h^3) and
//
//   f_0 ~ f(h/2) + (f(h/2) - f(h)) / (2^p - 1),  p = kMeshOrder = 2,
//
// with the estimated error of the finer grid, |f(h/2) - f(h)| / (2^p - 1)
// (Roache's Richardson error estimate, the grid-convergence index without its
// safety factor): a bound on the error of f_0 as long as the grids are in the
// asymptotic range (the extrapolated value is then closer to the limit than the
// finer grid).
//
// Extrapolated: the cycle means and extrema (P_hyd, P_bdy, P_total, wear rate,
// h_min, head-land flow; the non-negative ones floored at 0). Taken from the
// finer grid: where and when the minimum film is (a location does not converge
// smoothly: the minimum can jump from one node to another), the contact
// fraction (a count of crank steps), the cycle records, snapshots and the
// periodic state. Solver counters and the wall time are the sums over both
// grids; the periodic residual is the larger.
#pragma once

#include "model/piston_options.h"
#include "model/piston_simulation.h"

namespace pistonopt {

// The order of the spatial discretisation the extrapolation assumes.
inline constexpr double kMeshOrder = 2.0;

// f(h/r) + (f(h/r) - f(h)) / (r^p - 1): exact for f(h) = a + b h^p.
double richardson_extrapolate(double coarse, double fine, double ratio, double order);
// |f(h/r) - f(h)| / (r^p - 1): the estimated error of the finer value.
double richardson_error_estimate(double coarse, double fine, double ratio, double order);
// The order observed from three grids of spacings h, h/r, h/r^2:
// log(|f(h) - f(h/r)| / |f(h/r) - f(h/r^2)|) / log(r); NaN when either
// difference is 0 or they differ in sign (no monotone convergence).
double observed_order(double coarse, double medium, double fine, double ratio);

// The options with every mesh spacing halved, all else as given: the
// circumferential intervals doubled (2 n - 1 nodes per patch) and, on each
// axial land, the intervals doubled, so that every node of the given grid, the
// groove edges included, is a node of the refined one. With a groove that is
// 2 n - 2 axial nodes (the groove stays one interval) with the skirt land's
// intervals doubled; without one, 2 n - 1. mesh_extrapolation is switched off
// in the result.
PistonModelOptions refined_mesh_options(const PistonModelOptions& options);

// The simulation at options' grid and its refinement, the cycle figures
// extrapolated (see above). If either run does not converge, that run's result
// (status, message, figures) is returned, not extrapolated, the message naming
// the grid; the refined grid is simulated only when the chosen one converged.
SimulationResult simulate_mesh_extrapolated(const PistonModelOptions& options,
                                            const SimulationRequest& request = {});

}  // namespace pistonopt
