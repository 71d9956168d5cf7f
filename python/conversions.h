// What the module's parts share: the Python exceptions, and the conversions
// between Python values and the library's (config values, summary fields,
// arrays).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "app/output.h"
#include "optim/key_registry.h"

namespace pistonopt::python {

namespace py = pybind11;

// Creates pistonopt.ConfigError (a ValueError, with the attribute `key`) and
// pistonopt.NotConvergedError (a RuntimeError, with the attribute `result`) in
// the module, and translates ConfigError and OptimiseConfigError into the former.
void register_exceptions(py::module_& module);

// Raises pistonopt.NotConvergedError(message) carrying `result`.
[[noreturn]] void raise_not_converged(const std::string& message, const py::object& result);

// A Python value as a config value: bool, int (or anything with __index__),
// float (or anything with __float__), str. Throws ConfigError naming the key
// for any other type.
KeyValue key_value_of(const std::string& key, py::handle value);
py::object to_python(const KeyValue& value);

// "KEY=VALUE" for apply_overrides, VALUE as TOML text that reads back as the
// same typed value (a float stays a float, a string stays a string), so the
// value is checked exactly as `--set KEY=VALUE` checks it.
std::string override_of(const std::string& key, py::handle value);
// The overrides of a `set` argument: None, or a mapping of dotted keys to values.
std::vector<std::string> overrides_of(const py::object& set);

// A summary field as JSON would read it back: non-finite numbers as None.
py::object to_python(const SummaryField::Value& value);

// Values as a NumPy array: 1-D, and 2-D from rows of equal length (each value
// times `scale`).
py::array_t<double> to_array(const std::vector<double>& values, double scale = 1.0);
py::array_t<double> to_array(const std::vector<std::vector<double>>& rows, double scale = 1.0);
// A design vector from a sequence or an array of `size` numbers; throws
// ValueError naming `what` otherwise.
std::vector<double> to_vector(py::handle values, std::size_t size, const char* what);

}  // namespace pistonopt::python
