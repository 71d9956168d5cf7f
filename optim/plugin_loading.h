// Loading a plug-in (a shared library with one exported entry function) from
// the first of several candidate paths: the drivers' (optim/driver_library.h)
// and the MPI plug-in's (app/cluster/ranks.cc).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace pistonopt {

// The first candidate that is a regular file, if any.
std::optional<std::filesystem::path> first_existing(
    const std::vector<std::filesystem::path>& candidates);

// "a, b, c".
std::string joined(const std::vector<std::filesystem::path>& paths);

enum class SymbolScope { local, global };  // RTLD_LOCAL or RTLD_GLOBAL

// dlopen(path, RTLD_NOW | scope) and dlsym(symbol); the plug-in stays loaded
// for the life of the process. Throws std::runtime_error naming the path and
// the loader's reason when either fails.
void* plugin_entry(const std::filesystem::path& path, const char* symbol, SymbolScope scope);

}  // namespace pistonopt
