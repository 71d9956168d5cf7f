// The pieces of the Pareto front (optim/pareto_front.h) shared by its files,
// not part of the API: pareto_front.cc (options, dispatch, the non-dominated
// filter, the hypervolume), epsilon_front.cc (the epsilon-constraint method)
// and nsga2_front.cc (NSGA-II through pagmo).
#pragma once

#include <optional>

#include "optim/design_problem.h"
#include "optim/drivers.h"
#include "optim/pareto_front.h"

namespace pistonopt::pareto_detail {

// The second figure of an evaluation, if it has a finite one.
std::optional<double> second_figure(const ParetoOptions& options, const Evaluation& e);

// The epsilon-constraint method: its solves into out.solves (each optimum as
// its solve's problem sees it), out.note when no front can be traced, and
// out.stopped.
void run_epsilon(DesignProblem& problem, const ParetoOptions& options, const DriverOptions& local,
                 const ParetoRunHooks& hooks, ParetoFront& out);

// NSGA-II: out.generations and out.stopped.
void run_nsga2(DesignProblem& problem, const ParetoOptions& options, const ParetoRunHooks& hooks,
               ParetoFront& out);

}  // namespace pistonopt::pareto_detail
