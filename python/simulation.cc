#include "python/simulation.h"

#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/output.h"
#include "model/number_format.h"
#include "model/piston_simulation.h"
#include "optim/model_config.h"
#include "optim/plausibility.h"
#include "python/config_object.h"
#include "python/conversions.h"

namespace pistonopt::python {
namespace {

struct Result {
  SimulationResult simulation;
  py::dict summary;  // summary_fields, as summary.json reads back
  py::dict cycle;    // column of cycle.csv -> array
  py::list warnings;
};

// One field over the unwrapped piston (half domain, theta from the thrust side).
struct FieldMap {
  std::string quantity, unit;
  double crank_deg = 0.0;
  py::array_t<double> theta_deg, axial_mm, values;  // values[theta][axial]
};

double step_angle(int step, int steps_per_cycle) { return 360.0 * step / steps_per_cycle; }

std::string captured_angles(const Result& result) {
  std::string text;
  for (const auto& snapshot : result.simulation.snapshots) {
    text += (text.empty() ? "" : ", ") + shortest(snapshot.crank_deg);
  }
  return text.empty() ? "none" : text + " deg";
}

const PressureSnapshot& snapshot_at(const Result& result, double crank_deg) {
  const int steps = result.simulation.summary.steps_per_cycle;
  if (steps > 0) {
    const double angle = step_angle(snapshot_step(crank_deg, steps), steps);
    for (const auto& snapshot : result.simulation.snapshots) {
      if (snapshot.crank_deg == angle) return snapshot;
    }
  }
  throw py::value_error("no map at " + shortest(crank_deg) + " deg: maps were captured at " +
                        captured_angles(result) +
                        " (simulate(..., maps_at=[...]) chooses the crank angles)");
}

FieldMap field_map(const Result& result, double crank_deg, const char* quantity) {
  const PressureSnapshot& snapshot = snapshot_at(result, crank_deg);
  FieldMap map;
  map.quantity = quantity;
  map.crank_deg = snapshot.crank_deg;
  map.theta_deg = to_array(snapshot.theta_deg);
  map.axial_mm = to_array(snapshot.xi_m, 1e3);
  if (map.quantity == "pressure") {
    map.unit = "bar";
    map.values = to_array(snapshot.pressure_Pa, 1e-5);
  } else if (map.quantity == "film") {
    map.unit = "um";
    map.values = to_array(snapshot.film_m, 1e6);
  } else {
    map.unit = "bar";
    map.values = to_array(snapshot.contact_pressure_Pa, 1e-5);
  }
  return map;
}

std::vector<double> angles_of(const py::object& maps_at) {
  std::vector<double> angles;
  if (maps_at.is_none()) return angles;
  if (PyNumber_Check(maps_at.ptr()) != 0) {
    angles.push_back(maps_at.cast<double>());
  } else {
    angles = maps_at.cast<std::vector<double>>();
  }
  for (const double angle : angles) {
    if (!(std::abs(angle) <= 3600.0)) {
      throw py::value_error("maps_at: crank angle " + shortest(angle) +
                            " deg is not in [-3600, 3600]");
    }
  }
  return angles;
}

void fill(Result& result, const PistonModelOptions& options, const std::vector<double>& requested) {
  const SimulationSummary& summary = result.simulation.summary;
  // The CLI's warnings first (stderr and the JSON's `warnings`), then the module's own.
  for (const std::string& w : plausibility_warnings(options, summary)) result.warnings.append(w);
  for (const SummaryField& field : summary_fields(summary)) {
    result.summary[py::str(field.key)] = to_python(field.value);
  }
  const std::vector<std::string> columns = cycle_csv_columns();
  const std::vector<std::vector<double>> values = cycle_csv_values(result.simulation.steps);
  for (std::size_t i = 0; i < columns.size(); ++i) {
    result.cycle[py::str(columns[i])] = to_array(values[i]);
  }
  if (!summary.converged()) {
    result.warnings.append("the run did not reach the periodic steady state (" +
                           std::string(to_string(summary.status)) +
                           (summary.message.empty() ? "" : ": " + summary.message) +
                           "); the figures are from the last cycle integrated");
  }
  const int steps = summary.steps_per_cycle;
  for (const double angle : requested) {
    if (steps <= 0) break;
    const double captured = step_angle(snapshot_step(angle, steps), steps);
    if (captured != angle) {
      result.warnings.append("the map at " + shortest(angle) +
                             " deg is the nearest crank step's, " + shortest(captured) + " deg");
    }
  }
}

py::object simulate(const py::object& config, const py::object& set, const py::object& maps_at,
                    bool check) {
  const PistonModelOptions options = build_options(model_config_of(config, overrides_of(set)));
  SimulationRequest request;
  request.snapshot_crank_deg = angles_of(maps_at);
  auto result = std::make_unique<Result>();
  {
    py::gil_scoped_release release;
    try {
      result->simulation = pistonopt::simulate(options, request);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(e.what());
    }
  }
  fill(*result, options, request.snapshot_crank_deg);
  const SimulationSummary& summary = result->simulation.summary;
  const bool converged = summary.converged();
  const std::string brief = summary.brief();
  py::object object = py::cast(std::move(result));
  if (check && !converged) raise_not_converged(brief, object);
  return object;
}

void bind_field_map(py::module_& module) {
  py::class_<FieldMap>(module, "FieldMap",
                       "A field over the unwrapped piston at one crank step: values[i, j] at "
                       "theta_deg[i] (circumferential, 0 on the thrust side, the half domain) "
                       "and axial_mm[j] (from the skirt end). Unpacks as "
                       "(theta_deg, axial_mm, values).")
      .def_readonly("quantity", &FieldMap::quantity, "pressure, film or contact")
      .def_readonly("unit", &FieldMap::unit, "unit of values: bar (gauge) or um")
      .def_readonly("crank_deg", &FieldMap::crank_deg, "the crank step's angle [deg]")
      .def_readonly("theta_deg", &FieldMap::theta_deg)
      .def_readonly("axial_mm", &FieldMap::axial_mm)
      .def_readonly("values", &FieldMap::values)
      .def("__iter__",
           [](const FieldMap& m) {
             return py::iter(py::make_tuple(m.theta_deg, m.axial_mm, m.values));
           })
      .def("__repr__", [](const FieldMap& m) {
        return "<pistonopt.FieldMap " + m.quantity + " [" + m.unit + "] at " +
               shortest(m.crank_deg) + " deg, " + std::to_string(m.values.shape(0)) + " x " +
               std::to_string(m.values.shape(1)) + ">";
      });
}

}  // namespace

void bind_simulation(py::module_& module) {
  bind_field_map(module);
  py::class_<Result>(module, "Result", "The result of one simulate().")
      .def_readonly("summary", &Result::summary,
                    "The summary figures, as `pistonopt simulate --json` prints them "
                    "(non-finite numbers as None).")
      .def_readonly("cycle", &Result::cycle,
                    "One NumPy array per column of cycle.csv (same names and units), one value "
                    "per crank step of the last cycle.")
      .def_readonly("warnings", &Result::warnings)
      .def_property_readonly(
          "status", [](const Result& r) { return to_string(r.simulation.summary.status); },
          "converged, not_converged or numerical_failure")
      .def_property_readonly("converged",
                             [](const Result& r) { return r.simulation.summary.converged(); })
      .def_property_readonly(
          "maps_at",
          [](const Result& r) {
            std::vector<double> angles;
            for (const auto& s : r.simulation.snapshots) angles.push_back(s.crank_deg);
            return angles;
          },
          "The crank angles the maps were captured at [deg] (crank steps).")
      .def(
          "pressure_at", [](const Result& r, double deg) { return field_map(r, deg, "pressure"); },
          py::arg("crank_deg"), "The film pressure [bar, gauge] at a crank angle of maps_at.")
      .def(
          "film_at", [](const Result& r, double deg) { return field_map(r, deg, "film"); },
          py::arg("crank_deg"), "The film thickness of the land surface [um].")
      .def(
          "contact_at", [](const Result& r, double deg) { return field_map(r, deg, "contact"); },
          py::arg("crank_deg"), "The asperity contact pressure [bar] (0 off the lands).")
      .def("__repr__", [](const Result& r) {
        return "<pistonopt.Result " + r.simulation.summary.brief() + ">";
      });

  module.def("simulate", &simulate, py::arg("config"), py::arg("set") = py::none(),
             py::arg("maps_at") = py::none(), py::arg("check") = true,
             "Simulates one converged crank cycle of `config` (a path or a pistonopt.Config) "
             "with `set` (a dict of dotted keys to values, checked as --set). maps_at: crank "
             "angles [deg] to capture the film maps at. Raises ConfigError for bad input and, "
             "with check, NotConvergedError (carrying the result) when the periodic steady "
             "state is not reached. The GIL is released while it runs.");
}

}  // namespace pistonopt::python
