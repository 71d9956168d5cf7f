// The state of one run of one driver (optim/drivers.h), internal to the drivers.
//
// Every driver works through a Tracker: it evaluates designs through the
// problem's cache, records the distinct designs the optimiser asked for (the
// evaluation budget), and keeps the best feasible evaluation it has seen (the
// optimiser's own answer is only re-checked, never trusted: COBYLA may return
// its last point, penalty methods return a point on the infeasible side). It
// polls the stop callback and the deadline, gives the value an optimiser sees
// for a failed design, and holds an exception thrown inside an optimiser's
// callback until the optimiser has returned. Used by one thread only.
#pragma once

#include <chrono>
#include <exception>
#include <functional>
#include <optional>
#include <set>
#include <vector>

#include "optim/design_problem.h"

namespace pistonopt::driver_detail {

using Clock = std::chrono::steady_clock;
using Deadline = std::optional<Clock::time_point>;

double seconds_between(Clock::time_point from, Clock::time_point to);

// Feasible as a driver's answer: ok, a finite objective, every constraint
// within the problem's tolerance.
bool is_feasible(const DesignProblem& problem, const Evaluation& e);

class Tracker {
 public:
  // `budget`: the designs the optimiser may ask for; `stop` and `deadline` end
  // the run early (either may be empty).
  Tracker(DesignProblem& problem, std::vector<double> start, std::function<bool()> stop,
          Deadline deadline, int budget);

  DesignProblem& problem() { return problem_; }
  const std::vector<double>& start() const { return start_; }

  // The design at x. A point within a few ulps of the start is the start
  // (NLopt's internal rescaling may perturb x0 by an ulp, which would cost a
  // second simulation of the same design).
  std::vector<double> design(const double* x) const;
  // Evaluates a design the optimiser asked for, through the problem's cache.
  Evaluation evaluate(const std::vector<double>& x);
  // Evaluates without counting against the budget (the reference design).
  Evaluation evaluate_only(const std::vector<double>& x);

  // The budget counts distinct designs the optimiser asked for (numeric
  // differences and NLopt's constraint calls revisit designs for free).
  int requested() const { return static_cast<int>(requested_.size()); }
  int remaining_budget() const { return budget_ - requested(); }
  bool over_budget(const std::vector<double>& x) const {
    return remaining_budget() <= 0 && requested_.count(x) == 0;
  }

  // Polls `stop` and the deadline; records why the run is to end.
  bool interrupted();
  void interrupt(OptimiserStatus reason) {
    if (!reason_) reason_ = reason;
  }
  // Why the run was ended early (forced_stop, max_time or max_evaluations), if it was.
  const std::optional<OptimiserStatus>& interruption() const { return reason_; }
  double remaining_time_s() const;
  bool has_deadline() const { return deadline_.has_value(); }

  // What an optimiser sees for a failed design: 10 * max(|reference|, largest
  // |value| noted so far) + 1, worse than anything it has seen.
  void set_reference(double reference) { reference_ = reference; }
  void note_value(double v);
  double failure_value() const;

  // An exception caught in an optimiser's callback, rethrown once it returns.
  void fail(std::exception_ptr error) {
    if (!error_) error_ = std::move(error);
  }
  void rethrow_if_failed() const {
    if (error_) std::rethrow_exception(error_);
  }
  bool failed() const { return static_cast<bool>(error_); }

  const std::optional<Evaluation>& best() const { return best_; }
  const std::set<std::vector<double>>& visited() const { return visited_; }
  bool was_visited(const std::vector<double>& x) const { return visited_.count(x) > 0; }

 private:
  DesignProblem& problem_;
  std::vector<double> start_;
  std::function<bool()> stop_;
  Deadline deadline_;
  int budget_;
  std::optional<OptimiserStatus> reason_;
  double reference_ = 1.0;
  double largest_ = 0.0;
  std::exception_ptr error_;
  std::optional<Evaluation> best_;
  std::set<std::vector<double>> visited_;
  std::set<std::vector<double>> requested_;
};

}  // namespace pistonopt::driver_detail
