#include "python/config_object.h"

#include <pybind11/stl.h>

#include "app/config.h"
#include "optim/names.h"
#include "python/conversions.h"

namespace pistonopt::python {
namespace {

const KeySpec& known_key(const std::string& key) {
  const KeySpec* spec = find_key(key);
  if (spec == nullptr) {
    throw ConfigError("unknown key " + key + suggestion(key, key_names()), key);
  }
  return *spec;
}

// The value in the key's unit: as given, or what applies when it is not given
// (the default, or the value derived from other keys).
py::object get_value(const Config& config, const std::string& key) {
  const KeySpec& spec = known_key(key);
  if (const GivenValue* given = config.model.find(key)) return to_python(given->value);
  return to_python(spec.read(build_options(config.model)));
}

// Applies the overrides to a copy and checks the whole config, so that a
// rejected value leaves the config as it was.
void apply_checked(Config& config, const std::vector<std::string>& overrides) {
  ModelConfig changed = config.model;
  apply_overrides(changed, overrides);
  build_options(changed);
  config.model = std::move(changed);
}

void set_value(Config& config, const std::string& key, py::handle value) {
  known_key(key);
  apply_checked(config, {override_of(key, value)});
}

py::dict given_values(const Config& config) {
  py::dict out;
  for (const auto& [key, given] : config.model.values()) out[py::str(key)] = to_python(given.value);
  return out;
}

Config load(const py::object& path, const py::object& set) {
  Config config{model_config_of(path, overrides_of(set))};
  build_options(config.model);  // the checks across keys, before anything runs
  return config;
}

}  // namespace

ModelConfig model_config_of(const py::object& config, const std::vector<std::string>& overrides) {
  if (py::isinstance<Config>(config)) {
    ModelConfig model = config.cast<const Config&>().model;
    apply_overrides(model, overrides);
    return model;
  }
  const py::module_ os = py::module_::import("os");
  py::object path;
  try {
    path = os.attr("fspath")(config);
  } catch (const py::error_already_set&) {
    throw py::type_error("config: expected a path or a pistonopt.Config, got " +
                         py::repr(config).cast<std::string>());
  }
  return load_model_config(py::str(path).cast<std::string>(), overrides);
}

void bind_config(py::module_& module) {
  py::class_<Config>(module, "Config",
                     "A model config: the keys given in its file and by `set`, in their config "
                     "units. Index it by dotted key: cfg[\"groove.width_mm\"] reads the value "
                     "(the default when not given), cfg[\"groove.width_mm\"] = 5.0 sets it, "
                     "checked against the key registry exactly as --set and then with the "
                     "other keys (a rejected value raises ConfigError and changes nothing).")
      .def("__getitem__", &get_value, py::arg("key"))
      .def("__setitem__", &set_value, py::arg("key"), py::arg("value"))
      .def(
          "__contains__",
          [](const Config&, const std::string& key) { return find_key(key) != nullptr; },
          py::arg("key"))
      .def(
          "keys", [](const Config&) { return key_names(); },
          "Every config key of the registry, in documentation order.")
      .def(
          "update",
          [](Config& c, const py::object& values) { apply_checked(c, overrides_of(values)); },
          py::arg("values"),
          "Sets several keys at once (a dict), checked together: for changes that are only "
          "valid together (moving the groove and changing its width).")
      .def("given", &given_values, "The keys given (file and overrides) and their values.")
      .def(
          "copy", [](const Config& c) { return Config{c.model}; }, "An independent copy.")
      .def_property_readonly(
          "source", [](const Config& c) { return c.model.source(); }, "The file it was read from.")
      .def("__repr__", [](const Config& c) {
        return "<pistonopt.Config " + c.model.source() + ", " +
               std::to_string(c.model.values().size()) + " keys given>";
      });

  module.def("load_config", &load, py::arg("path"), py::arg("set") = py::none(),
             "Reads a model config (TOML) and applies `set`, a dict of dotted keys to values "
             "checked as --set. Raises ConfigError.");
}

}  // namespace pistonopt::python
