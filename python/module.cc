// The Python module `pistonopt`: simulate a config, read and change configs by
// dotted key, and the design problem of an optimisation file for optimisers in
// Python (docs/python.md).
#include <pybind11/pybind11.h>

#include "python/config_object.h"
#include "python/conversions.h"
#include "python/problem.h"
#include "python/simulation.h"

PYBIND11_MODULE(pistonopt, module) {
  module.doc() =
      "Piston lubrication of a hermetic compressor: simulate(), load_config(), Problem "
      "(docs/python.md).";
  pistonopt::python::register_exceptions(module);
  pistonopt::python::bind_config(module);
  pistonopt::python::bind_simulation(module);
  pistonopt::python::bind_problem(module);
}
