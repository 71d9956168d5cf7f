// The Pareto front of two figures of a design problem: the problem's
// own objective (minimised) against a second summary figure (minimised or
// maximised), under the problem's constraints, by
//  - the epsilon-constraint method on the local driver (optim/drivers.h):
//    minimise the first figure subject to second <= eps_k for a ladder of eps_k
//    between the two anchors (the least-first design and the least-second one),
//    log-spaced when the ladder spans a decade or more of positive values; each
//    level is solved from the optima of its two solved neighbours (the tighter
//    one's is feasible for it, the looser one's is often in another basin) and
//    keeps the better, the levels are solved in bisection rounds so that the
//    solves of one round are independent and run in parallel, and the result is
//    the same for any number of jobs; a level whose optimum is beaten by another
//    solve's optimum that also meets its bound (a local solver stopping in a
//    poorer basin) is solved again from that optimum (up to two repair rounds);
//    then `refine` more bounds fill the widest gaps of the front found;
//  - NSGA-II (pagmo2) with a penalty that puts every infeasible design behind
//    every feasible one (pagmo's multi-objective algorithms take no
//    constraints), evaluated in batches on `jobs` threads, seeded.
// Both evaluate through the problem (its cache, observer and history). The
// front is the non-dominated set of the method's answers: the solves' optima
// (epsilon) or the feasible members of the final population (NSGA-II); the
// other designs evaluated on the way are only recorded. The hypervolume is
// pagmo's.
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
  // epsilon: levels of the ladder strictly below the least-first design's value
  // (the last is the least value found). The front has at most
  // points + refine + 1 designs (the least-first design and one per bound).
  int points = 8;
  // epsilon: extra bounds solved after the ladder, each in the middle of the
  // widest gap between neighbouring front designs (normalised objectives).
  int refine = 4;
  // epsilon: "auto" (log-spaced when the ladder spans a decade or more of positive
  // values or ends at zero, else linear), "log" or "linear".
  std::string spacing = "auto";
  // epsilon: the smallest positive level of a log ladder whose lower end is zero
  // (designs with exactly zero wear) or below it; 0: 1e-4 of the upper end (the
  // least-first design's value), four decades.
  double floor = 0.0;
  int population = 32;   // nsga2: a multiple of 4, >= 8
  int generations = 30;  // nsga2
  unsigned seed = 1;     // nsga2: its random numbers; epsilon: unused
  int jobs = 1;          // parallel solves (epsilon) or evaluations (nsga2)
  // Hypervolume reference point (first, second figure in their units); empty:
  // the front's worst values plus 10 % of its ranges.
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
  int round = 0;         // bisection round it ran in (0: anchors), or its last restart's
  int restarts = 0;      // restarts from another solve's better optimum (repair rounds)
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
  std::vector<Evaluation> candidates;  // the method's answers (solve optima / final population)
  std::vector<Evaluation>
      front;  // their non-dominated feasible designs, by increasing first figure
  std::vector<double> first, second;  // their objectives (second in its figure's sign)
  std::size_t knee = 0;               // index into front (when not empty)
  double hypervolume = 0.0;           // of (first, minimised second) against reference
  std::vector<double> reference;      // the reference point used (figure units, minimised form)
  std::vector<EpsilonSolve> solves;   // epsilon only
  int generations = 0;                // nsga2 only: generations evolved
  bool stopped = false;               // the stop callback ended the run early
  std::string note;                   // e.g. why the front is degenerate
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
// objective), duplicates (equal objective pairs) kept once (the first), sorted by
// the first objective.
std::vector<Evaluation> feasible_front(const std::vector<Evaluation>& evaluations,
                                       const ParetoOptions& options);

// pagmo's hypervolume of bi-objective points (both minimised) against ref; points
// not strictly better than ref in both objectives are left out. 0 when none is.
double hypervolume_2d(const std::vector<std::vector<double>>& points,
                      const std::vector<double>& ref);

// The default reference point of a front: its worst values plus 10 % of its
// ranges (a range of zero: 10 % of the magnitude, or 1 for a zero value).
std::vector<double> default_reference(const std::vector<std::vector<double>>& points);

// The epsilon ladder: `points` levels strictly below `upper`, down to `lower`
// (lower < upper), decreasing. spacing "auto": when 0 <= lower < floor < upper,
// log-spaced from upper to floor with a last level `lower`; else log-spaced when
// lower > 0 and upper / lower >= 10; else linear. "log" needs lower > 0 or a
// usable floor (else it is linear too); "linear" is linear.
std::vector<double> epsilon_ladder(double upper, double lower, int points, double floor,
                                   const std::string& spacing = "auto");

// The order epsilon levels 1..n are solved in, as rounds: each round holds the
// midpoints of the gaps left by the levels solved before (level 0 and level n
// are solved first, as anchors). Independent of the number of jobs.
std::vector<std::vector<int>> bisection_rounds(int n);

}  // namespace pistonopt
