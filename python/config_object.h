// pistonopt.Config: a loaded model config with typed access by dotted key,
// every value checked through the key registry as `--set` checks it.
#pragma once

#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "optim/model_config.h"

namespace pistonopt::python {

namespace py = pybind11;

struct Config {
  ModelConfig model;
};

// The model config a `config` argument names: a pistonopt.Config (copied) or a
// path (str or os.PathLike), with the overrides applied after it.
ModelConfig model_config_of(const py::object& config, const std::vector<std::string>& overrides);

// pistonopt.Config and pistonopt.load_config.
void bind_config(py::module_& module);

}  // namespace pistonopt::python
