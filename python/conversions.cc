#include "python/conversions.h"

#include <cmath>
#include <cstdint>
#include <exception>

#include "app/optimise_config.h"
#include "model/number_format.h"

namespace pistonopt::python {
namespace {

// The exception types, created once with the module and kept for its lifetime.
PyObject* config_error_type = nullptr;
PyObject* not_converged_type = nullptr;

PyObject* new_exception_type(py::module_& module, const char* name, PyObject* base,
                             const char* doc) {
  const std::string qualified = std::string("pistonopt.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, base, nullptr);
  if (type == nullptr) throw py::error_already_set();
  module.add_object(name, py::handle(type).inc_ref());
  return type;
}

// Sets the Python error `type(message)` with the attribute `name` = value.
void set_error(PyObject* type, const std::string& message, const char* name,
               const py::object& value) {
  py::object error = py::reinterpret_borrow<py::object>(type)(message);
  error.attr(name) = value;
  PyErr_SetObject(type, error.ptr());
}

void translate(std::exception_ptr pending) {
  try {
    if (pending) std::rethrow_exception(pending);
  } catch (const ConfigError& e) {
    set_error(config_error_type, e.what(), "key",
              e.key().empty() ? py::object(py::none()) : py::object(py::str(e.key())));
  } catch (const OptimiseConfigError& e) {
    set_error(config_error_type, e.what(), "key", py::none());
  }
}

// A TOML basic string.
std::string toml_string(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      static const char* hex = "0123456789abcdef";
      out += "\\u00";
      out += hex[(c >> 4) & 0xf];
      out += hex[c & 0xf];
    } else {
      out += c;
    }
  }
  return out + "\"";
}

// A float as TOML text that is read back as a float: 5 -> "5.0".
std::string toml_float(double value) {
  std::string text = shortest(value);
  if (text.find_first_of(".eni") == std::string::npos) text += ".0";
  return text;
}

}  // namespace

void register_exceptions(py::module_& module) {
  config_error_type = new_exception_type(
      module, "ConfigError", PyExc_ValueError,
      "A bad configuration: unknown key, wrong type, value out of range, missing or malformed "
      "file. The message names the key, the value and what is allowed; the attribute `key` is "
      "the dotted key (None when the problem is not about one key).");
  not_converged_type = new_exception_type(
      module, "NotConvergedError", PyExc_RuntimeError,
      "The simulation did not reach the periodic steady state or failed numerically; the "
      "attribute `result` holds its result (the figures of the last cycle).");
  py::register_exception_translator(&translate);
}

void raise_not_converged(const std::string& message, const py::object& result) {
  set_error(not_converged_type, message, "result", result);
  throw py::error_already_set();
}

KeyValue key_value_of(const std::string& key, py::handle value) {
  if (PyBool_Check(value.ptr())) return value.cast<bool>();
  if (PyUnicode_Check(value.ptr())) return value.cast<std::string>();
  if (PyIndex_Check(value.ptr())) {
    PyObject* index = PyNumber_Index(value.ptr());
    if (index == nullptr) throw py::error_already_set();
    const py::int_ integer = py::reinterpret_steal<py::int_>(index);
    int overflow = 0;
    const long long result = PyLong_AsLongLongAndOverflow(integer.ptr(), &overflow);
    if (overflow != 0)
      throw ConfigError(
          key + " = " + py::str(value).cast<std::string>() + ": the integer is too large", key);
    return static_cast<std::int64_t>(result);
  }
  if (PyFloat_Check(value.ptr()) || PyObject_HasAttrString(value.ptr(), "__float__") != 0) {
    return py::float_(py::reinterpret_borrow<py::object>(value)).cast<double>();
  }
  throw ConfigError(key + ": a value of Python type " +
                        py::str(py::type::handle_of(value).attr("__name__")).cast<std::string>() +
                        "; expected a number, a string or a boolean",
                    key);
}

py::object to_python(const KeyValue& value) {
  if (const double* real = std::get_if<double>(&value)) return py::float_(*real);
  if (const std::int64_t* integer = std::get_if<std::int64_t>(&value)) return py::int_(*integer);
  if (const bool* flag = std::get_if<bool>(&value)) return py::bool_(*flag);
  return py::str(std::get<std::string>(value));
}

std::string override_of(const std::string& key, py::handle value) {
  const KeyValue typed = key_value_of(key, value);
  if (const double* real = std::get_if<double>(&typed)) return key + "=" + toml_float(*real);
  if (const std::string* text = std::get_if<std::string>(&typed)) {
    return key + "=" + toml_string(*text);
  }
  return key + "=" + to_text(typed);
}

std::vector<std::string> overrides_of(const py::object& set) {
  std::vector<std::string> overrides;
  if (set.is_none()) return overrides;
  if (!py::hasattr(set, "items")) {
    throw py::type_error(
        "set: expected a dict of dotted keys to values, e.g. "
        "{\"groove.width_mm\": 5.0}");
  }
  const py::object items = set.attr("items")();
  for (const py::handle item : items) {
    const py::tuple pair = py::reinterpret_borrow<py::tuple>(item);
    if (!PyUnicode_Check(pair[0].ptr())) {
      throw ConfigError("set: a key that is not a string: " +
                        py::repr(pair[0]).cast<std::string>());
    }
    overrides.push_back(override_of(pair[0].cast<std::string>(), pair[1]));
  }
  return overrides;
}

py::object to_python(const SummaryField::Value& value) {
  if (const double* real = std::get_if<double>(&value)) {
    return std::isfinite(*real) ? py::object(py::float_(*real)) : py::object(py::none());
  }
  if (const int* integer = std::get_if<int>(&value)) return py::int_(*integer);
  if (const bool* flag = std::get_if<bool>(&value)) return py::bool_(*flag);
  return py::str(std::get<std::string>(value));
}

py::array_t<double> to_array(const std::vector<double>& values, double scale) {
  py::array_t<double> out(static_cast<py::ssize_t>(values.size()));
  auto view = out.mutable_unchecked<1>();
  for (std::size_t i = 0; i < values.size(); ++i) {
    view(static_cast<py::ssize_t>(i)) = values[i] * scale;
  }
  return out;
}

py::array_t<double> to_array(const std::vector<std::vector<double>>& rows, double scale) {
  const std::size_t columns = rows.empty() ? 0 : rows.front().size();
  py::array_t<double> out(
      {static_cast<py::ssize_t>(rows.size()), static_cast<py::ssize_t>(columns)});
  auto view = out.mutable_unchecked<2>();
  for (std::size_t j = 0; j < rows.size(); ++j) {
    for (std::size_t i = 0; i < columns; ++i) {
      view(static_cast<py::ssize_t>(j), static_cast<py::ssize_t>(i)) = rows[j].at(i) * scale;
    }
  }
  return out;
}

std::vector<double> to_vector(py::handle values, std::size_t size, const char* what) {
  const auto array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(values);
  if (!array || array.ndim() != 1 || static_cast<std::size_t>(array.size()) != size) {
    throw py::value_error(std::string(what) + ": expected " + std::to_string(size) +
                          " numbers, got " + py::repr(values).cast<std::string>());
  }
  return {array.data(), array.data() + array.size()};
}

}  // namespace pistonopt::python
