// pistonopt.simulate and its result: the summary (the figures of `pistonopt
// simulate --json`), the cycle (the columns of cycle.csv) and the film maps
// (pressure, film, contact pressure over the unwrapped piston) at the crank
// angles asked for.
#pragma once

#include <pybind11/pybind11.h>

namespace pistonopt::python {

namespace py = pybind11;

// pistonopt.simulate, pistonopt.Result and pistonopt.FieldMap.
void bind_simulation(py::module_& module);

}  // namespace pistonopt::python
