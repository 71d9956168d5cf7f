#include "app/piston_evaluator.h"

#include <charconv>
#include <cmath>
#include <exception>
#include <stdexcept>
#include <utility>
#include <variant>

#include "app/config.h"
#include "app/output.h"
#include "optim/figures.h"

namespace pistonopt {
namespace {}  // namespace

std::vector<std::string> design_overrides(const std::vector<DesignVariable>& variables,
                                          const std::vector<double>& x) {
  if (x.size() != variables.size()) {
    throw std::invalid_argument("design_overrides: " + std::to_string(x.size()) + " values for " +
                                std::to_string(variables.size()) + " variables");
  }
  std::vector<std::string> out;
  out.reserve(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    out.push_back(variables[i].key + " = " + shortest(x[i]));
  }
  return out;
}

PistonEvaluator::PistonEvaluator(std::string base_config, std::vector<std::string> overrides,
                                 std::vector<DesignVariable> variables)
    : base_config_(std::move(base_config)),
      overrides_(std::move(overrides)),
      variables_(std::move(variables)) {}

std::vector<std::string> PistonEvaluator::overrides_for(const std::vector<double>& x) const {
  std::vector<std::string> all = overrides_;
  for (auto& entry : design_overrides(variables_, x)) all.push_back(std::move(entry));
  return all;
}

void PistonEvaluator::set_warm_start_anchor(std::vector<double> anchor) {
  warm_ = std::make_shared<WarmStart>();
  warm_->anchor = std::move(anchor);
}

DesignRun PistonEvaluator::run(const std::vector<double>& x) const {
  if (!warm_) return simulate_design(x, {});
  auto keep = [this](const DesignRun& anchor) {
    if (!anchor.result.ok) return;
    SimulationRequest& start = warm_->start;
    start.warm_start_state = anchor.simulation.periodic_state;
    start.warm_start_coarse_state = anchor.simulation.coarse_periodic_state;
    start.warm_start_defect = anchor.simulation.coarse_defect;
  };
  if (x == warm_->anchor) {
    DesignRun anchor = simulate_design(x, {});
    std::call_once(warm_->once, [&] { keep(anchor); });
    return anchor;
  }
  std::call_once(warm_->once, [&] { keep(simulate_design(warm_->anchor, {})); });
  return simulate_design(x, warm_->start);
}

DesignRun PistonEvaluator::simulate_design(const std::vector<double>& x,
                                           const SimulationRequest& start) const {
  DesignRun run;
  EvaluatorResult& r = run.result;
  try {
    for (const double value : x) {
      if (!std::isfinite(value)) {
        r.status = "invalid_design";
        r.reason = "a design variable is not finite";
        return run;
      }
    }
    try {
      run.options = load_config(base_config_, overrides_for(x));
      run.loaded = true;
    } catch (const ConfigError& e) {
      r.status = "invalid_design";
      r.reason = e.what();
      return run;
    }
    try {
      run.simulation = simulate(run.options, start);
      run.simulated = true;
    } catch (const std::invalid_argument& e) {
      r.status = "invalid_design";
      r.reason = e.what();
      return run;
    }
    const SimulationSummary& s = run.simulation.summary;
    r.figures = summary_figures(s);
    r.status = to_string(s.status);
    if (!s.converged()) {
      r.reason =
          s.message.empty() ? "the simulation did not reach the periodic steady state" : s.message;
      return run;
    }
    for (const auto& [figure, value] : r.figures) {
      if (!std::isfinite(value)) {
        r.status = "non_finite";
        r.reason = figure + " is not finite (" + shortest(value) + ")";
        return run;
      }
    }
    r.ok = true;
  } catch (const std::exception& e) {
    r.ok = false;
    r.status = "failed";
    r.reason = e.what();
  } catch (...) {
    r.ok = false;
    r.status = "failed";
    r.reason = "unknown exception in the simulation";
  }
  return run;
}

}  // namespace pistonopt
