#include "python/problem.h"

#include <pybind11/stl.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "app/commands/optimise.h"
#include "app/optimise_config.h"
#include "model/number_format.h"
#include "python/conversions.h"

namespace pistonopt::python {
namespace {

using namespace pybind11::literals;

class Problem {
 public:
  Problem(const py::object& path, const py::object& set)
      : config_(load_optimise_config(py::str(py::module_::import("os").attr("fspath")(path)),
                                     overrides_of(set))),
        recorded_(std::make_unique<RecordedProblem>(config_, OptimiseRunOptions{})) {}

  DesignProblem& problem() const { return recorded_->problem(); }
  std::size_t dimension() const { return problem().dimension(); }

  Evaluation evaluate(const py::handle& x) const {
    const std::vector<double> design = to_vector(x, dimension(), "x");
    py::gil_scoped_release release;
    return problem().evaluate(design);
  }

  std::vector<std::string> variables() const {
    std::vector<std::string> names;
    for (const auto& v : config_.variables) names.push_back(v.key);
    return names;
  }

  std::vector<std::string> constraint_names() const {
    std::vector<std::string> names;
    for (const auto& c : config_.constraints) {
      names.push_back(c.figure + (c.upper ? " <= " : " >= ") + shortest(c.limit));
    }
    for (const auto& c : config_.linear_constraints) names.push_back(c.name);
    return names;
  }

  // The bounds as constraints in [0, 1] units of each range: x - lower, then
  // upper - x.
  py::array_t<double> bound_margins(const py::handle& x) const {
    const std::vector<double> design = to_vector(x, dimension(), "x");
    std::vector<double> margins;
    for (std::size_t i = 0; i < design.size(); ++i) {
      const DesignVariable& v = config_.variables[i];
      margins.push_back((design[i] - v.lower) / (v.upper - v.lower));
    }
    for (std::size_t i = 0; i < design.size(); ++i) {
      const DesignVariable& v = config_.variables[i];
      margins.push_back((v.upper - design[i]) / (v.upper - v.lower));
    }
    return to_array(margins);
  }

  const OptimiseConfig& config() const { return config_; }

 private:
  OptimiseConfig config_;
  std::unique_ptr<RecordedProblem> recorded_;
};

py::dict evaluation_dict(const Evaluation& e) {
  py::dict out;
  for (const auto& [figure, value] : e.result.figures) out[py::str(figure)] = value;
  out["feasible"] = e.feasible;
  out["status"] = to_string(e.result.status);
  out["reason"] = e.result.reason;
  return out;
}

py::array_t<double> scipy_constraints_of(const Evaluation& e) {
  std::vector<double> g;
  for (const double c : e.constraints) g.push_back(-c);
  return to_array(g);
}

py::list scipy_constraints(const py::object& self, bool bounds) {
  py::list out;
  out.append(py::dict("type"_a = "ineq", "fun"_a = self.attr("constraints")));
  if (bounds) out.append(py::dict("type"_a = "ineq", "fun"_a = self.attr("bound_margins")));
  return out;
}

py::object best(const Problem& p) {
  const std::optional<Evaluation> e = p.problem().best_feasible();
  if (!e) return py::none();
  py::dict out = evaluation_dict(*e);
  out["x"] = to_array(e->x);
  return out;
}

std::vector<std::pair<double, double>> bounds_of(const Problem& p) {
  std::vector<std::pair<double, double>> bounds;
  for (const auto& v : p.config().variables) bounds.emplace_back(v.lower, v.upper);
  return bounds;
}

}  // namespace

void bind_problem(py::module_& module) {
  py::class_<Problem>(module, "Problem",
                      "The design problem of an optimisation file (as `pistonopt optimise` "
                      "reads it, with `set` after the file's own set): its variables, bounds "
                      "and baseline, and each design's figures through the same evaluator and "
                      "cache as the command (one simulation per distinct design, warm started "
                      "from the baseline's orbit when the file says so). Constraints follow "
                      "scipy.optimize: g(x) >= 0 is satisfied. Thread-safe; the GIL is "
                      "released while a design is simulated.")
      .def(py::init<const py::object&, const py::object&>(), py::arg("path"),
           py::arg("set") = py::none())
      .def_property_readonly("variables", &Problem::variables, "The config keys of the design.")
      .def_property_readonly("bounds", &bounds_of, "(lower, upper) of each variable.")
      .def_property_readonly("lower",
                             [](const Problem& p) { return to_array(p.problem().lower()); })
      .def_property_readonly("upper",
                             [](const Problem& p) { return to_array(p.problem().upper()); })
      .def_property_readonly(
          "initial", [](const Problem& p) { return to_array(p.problem().initial()); },
          "The baseline design.")
      .def_property_readonly(
          "objective_figure", [](const Problem& p) { return p.config().objective; },
          "The figure minimised.")
      .def_property_readonly("constraint_names", &Problem::constraint_names,
                             "One per entry of constraints(x): the figure limits, then the "
                             "land lengths.")
      .def(
          "evaluate",
          [](const Problem& p, const py::handle& x) { return evaluation_dict(p.evaluate(x)); },
          py::arg("x"),
          "The figures of design x, with feasible (every constraint and bound met), status "
          "and reason.")
      .def(
          "objective",
          [](const Problem& p, const py::handle& x) { return p.evaluate(x).objective; },
          py::arg("x"), "The objective figure of x (inf when the design failed).")
      .def(
          "constraints",
          [](const Problem& p, const py::handle& x) { return scipy_constraints_of(p.evaluate(x)); },
          py::arg("x"),
          "The constraints of x, each scaled to one limit's worth, >= 0 satisfied (-1 for "
          "every figure limit of a failed design).")
      .def("bound_margins", &Problem::bound_margins, py::arg("x"),
           "The bounds as constraints >= 0, in units of each range: x - lower, then "
           "upper - x.")
      .def("scipy_constraints", &scipy_constraints, py::arg("bounds") = true,
           "The constraints as scipy.optimize.minimize takes them: a list of "
           "{'type': 'ineq', 'fun': ...} dicts; with bounds, the bounds too (for COBYLA, "
           "which takes no bounds= in SciPy < 1.11).")
      .def("best", &best, "The best feasible design evaluated so far (x and figures), or None.")
      .def_property_readonly(
          "simulations", [](const Problem& p) { return p.problem().simulations(); },
          "Simulations run (the cache answers the rest).")
      .def("__repr__", [](const Problem& p) {
        return "<pistonopt.Problem " + p.config().source + ", " + std::to_string(p.dimension()) +
               " variables>";
      });
}

}  // namespace pistonopt::python
