// The Pareto front of two figures of a design problem: the problem's
// own objective (minimised) against a second summary figure (minimised or
// maximised), under the problem's constraints, by
//  - the epsilon-constraint method on the local driver (optim/drivers.h): the
//    two anchors (the least-first design and the least-second one, each a
//    multi-start), the least-first design at the least second value found
//    (where the second figure is flat, e.g. zero wear, the least-second
//    anchor's design can cost much more of the first), then rounds of bounds
//    second <= eps, each eps in the middle
//    of one of the widest gaps of the front of every design the run has
//    evaluated so far (objectives normalised to that front's ranges), a gap
//    never bounded twice, each bound solved from both ends of its gap (the
//    tighter one is feasible for it, the looser one often lies in another
//    basin). The gaps_per_round bounds of a round are independent and run in
//    parallel; the result is the same for any number of jobs;
//  - NSGA-II (pagmo2) with a penalty that puts every infeasible design behind
//    every feasible one (pagmo's multi-objective algorithms take no
//    constraints), evaluated in batches on `jobs` threads, seeded.
// Both evaluate through the problem (its cache, observer and history). The
// front is the non-dominated set of every feasible design the problem knows
// (each solve's iterates, every population, and the designs a resumed run
// preloads): never a design another evaluated one dominates. The hypervolume
// is pagmo's.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "optim/design_problem.h"
#include "optim/drivers.h"

namespace pistonopt {

// How the front is found; to_string gives the names of the files ("epsilon", "nsga2").
enum class ParetoMethod {
  epsilon,  // the epsilon-constraint ladder on the local driver
  nsga2,    // NSGA-II (pagmo2)
};
const char* to_string(ParetoMethod method);
// The method named `text` (as to_string writes it), if any.
std::optional<ParetoMethod> parse_pareto_method(std::string_view text);
// Every method, in declaration order.
const std::vector<ParetoMethod>& pareto_methods();

struct ParetoOptions {
  std::string figure = "wear_rate_m3_per_s";  // the second objective (a summary figure)
  bool maximise = false;                      // the second figure is maximised (e.g. min_film_um)
  ParetoMethod method = ParetoMethod::epsilon;
  // epsilon: the number of bounds solved in the gaps of the front after the
  // anchors and the least-second end (fewer when no gap is left to bound), each
  // from two starts.
  int points = 12;
  // epsilon: bounds per round, placed in that many of the widest gaps and
  // solved in parallel. The front depends on it, not on jobs.
  int gaps_per_round = 2;
  // epsilon: the evaluations of the whole run (0: no limit). The anchors run in
  // full; the later solves share what is left (each at most the driver's
  // max_evaluations), and none starts with fewer than 10.
  int max_evaluations = 0;
  int population = 32;   // nsga2: a multiple of 4, >= 8
  int generations = 30;  // nsga2
  unsigned seed = 1;     // nsga2: its random numbers; epsilon: unused
  int jobs = 1;          // parallel solves (epsilon) or evaluations (nsga2)
  // Hypervolume reference point (first, second figure in their units); empty:
  // the front's worst values plus 10 % of its ranges. Front designs worse than
  // it in a figure add nothing to the hypervolume (and a warning).
  std::vector<double> reference;
  // Throws std::invalid_argument naming the field.
  void validate() const;
};

// The second objective in minimised form: the figure, negated when maximised.
double second_objective(const ParetoOptions& options, const Evaluation& e);

// How an epsilon-constraint solve ended: its driver's status (OptimiserStatus,
// same names), or failed when the solve threw.
enum class SolveStatus {
  not_run,
  converged,
  max_evaluations,
  max_time,
  roundoff_limited,
  forced_stop,
  failure,
  no_feasible_point,
  failed,  // the solve threw; the reason is its message
};
const char* to_string(SolveStatus status);
// The solve status of a driver's status (the same name).
SolveStatus solve_status(OptimiserStatus status);

// One epsilon-constraint solve.
struct EpsilonSolve {
  std::string name;      // "least power_total_W", "eps 3: wear_rate_m3_per_s <= 1e-19", ...
  double epsilon = 0.0;  // the bound on the second figure (its unit; NaN for the anchor)
  int round = 0;         // the round it ran in (0: the anchors)
  SolveStatus status = SolveStatus::not_run;
  std::string message;
  // Its optimum (feasible for the solve's bound), if any, as the problem sees
  // it: objective = the first figure, index = the problem's evaluation index.
  std::optional<Evaluation> best;
  int evaluations = 0;
  int simulations = 0;
  double wall_time_s = 0.0;
};

struct ParetoFront {
  ParetoMethod method = ParetoMethod::epsilon;
  // The non-dominated feasible designs of every evaluation, by increasing first figure.
  std::vector<Evaluation> front;
  std::vector<double> first, second;  // their objectives (second in its figure's sign)
  std::size_t knee = 0;               // index into front (when not empty)
  double hypervolume = 0.0;           // of (first, minimised second) against reference
  std::vector<double> reference;      // the reference point used (figure units, minimised form)
  std::vector<EpsilonSolve> solves;   // epsilon only
  int generations = 0;                // nsga2 only: generations evolved
  bool stopped = false;               // the stop callback ended the run early
  std::string note;                   // e.g. why the front is degenerate
  std::vector<std::string> warnings;  // e.g. front designs outside the reference point
};

struct ParetoRunHooks {
  std::function<bool()> stop;                        // polled between evaluations/solves
  std::function<void(const std::string&)> progress;  // one line per solve / generation
};

// The front of problem.objective_figure() against options.figure. The problem's
// evaluator must give options.figure. `local` is the driver of every epsilon
// solve and of the two anchors (its starts > 1, a seeded multi-start, applies to
// the anchors only).
ParetoFront compute_pareto_front(DesignProblem& problem, const ParetoOptions& options,
                                 const DriverOptions& local, const ParetoRunHooks& hooks = {});

// The non-dominated feasible designs of `evaluations` in (objective, second
// objective), sorted by the first objective (then the second, then x), a
// duplicate (equal objective pair) kept once: the same front for any order of
// the evaluations.
std::vector<Evaluation> feasible_front(const std::vector<Evaluation>& evaluations,
                                       const ParetoOptions& options);

// pagmo's hypervolume of bi-objective points (both minimised) against ref; points
// not strictly better than ref in both objectives are left out. 0 when none is.
double hypervolume_2d(const std::vector<std::vector<double>>& points,
                      const std::vector<double>& ref);

// The default reference point of a front: its worst values plus 10 % of its
// ranges (a range of zero: 10 % of the magnitude, or 1 for a zero value).
std::vector<double> default_reference(const std::vector<std::vector<double>>& points);

}  // namespace pistonopt
