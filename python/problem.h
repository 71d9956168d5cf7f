// pistonopt.Problem: the design problem of an optimisation file, with the
// evaluator and cache of `pistonopt optimise`, for optimisers in Python
// (scipy.optimize's sign convention: a constraint g(x) >= 0 is satisfied).
#pragma once

#include <pybind11/pybind11.h>

namespace pistonopt::python {

namespace py = pybind11;

void bind_problem(py::module_& module);

}  // namespace pistonopt::python
