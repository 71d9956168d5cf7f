#include "optim/best_tracker.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace pistonopt::driver_detail {

double seconds_between(Clock::time_point from, Clock::time_point to) {
  return std::chrono::duration<double>(to - from).count();
}

bool is_feasible(const DesignProblem& problem, const Evaluation& e) {
  if (!e.feasible || !e.result.ok || !std::isfinite(e.objective)) return false;
  if (e.constraints.size() != problem.constraint_count()) return false;
  for (const double c : e.constraints) {
    if (!(c <= problem.feasibility_tolerance())) return false;
  }
  return true;
}

Tracker::Tracker(DesignProblem& problem, std::vector<double> start, std::function<bool()> stop,
                 Deadline deadline, int budget)
    : problem_(problem),
      start_(std::move(start)),
      stop_(std::move(stop)),
      deadline_(deadline),
      budget_(budget) {}

std::vector<double> Tracker::design(const double* x) const {
  std::vector<double> v(x, x + start_.size());
  for (std::size_t j = 0; j < v.size(); ++j) {
    const double scale = std::max(std::abs(v[j]), std::abs(start_[j]));
    if (std::abs(v[j] - start_[j]) > 8.0 * std::numeric_limits<double>::epsilon() * scale) {
      return v;
    }
  }
  return start_;
}

Evaluation Tracker::evaluate(const std::vector<double>& x) {
  requested_.insert(x);
  return evaluate_only(x);
}

Evaluation Tracker::evaluate_only(const std::vector<double>& x) {
  Evaluation e = problem_.evaluate(x);
  visited_.insert(x);
  if (is_feasible(problem_, e) && (!best_ || e.objective < best_->objective)) best_ = e;
  return e;
}

bool Tracker::interrupted() {
  if (reason_) return true;
  if (stop_ && stop_()) {
    reason_ = OptimiserStatus::forced_stop;
  } else if (deadline_ && Clock::now() >= *deadline_) {
    reason_ = OptimiserStatus::max_time;
  }
  return reason_.has_value();
}

double Tracker::remaining_time_s() const {
  return deadline_ ? seconds_between(Clock::now(), *deadline_) : 0.0;
}

void Tracker::note_value(double v) {
  if (std::isfinite(v)) largest_ = std::max(largest_, std::abs(v));
}

double Tracker::failure_value() const {
  return 10.0 * std::max(std::abs(reference_), largest_) + 1.0;
}

}  // namespace pistonopt::driver_detail
