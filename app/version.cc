#include "app/version.h"

#include <toml++/toml.h>

#include <CLI/Version.hpp>
#include <nlohmann/json.hpp>

#include "app/build_commit.h"  // generated at every build (CMakeLists.txt)
#include "app/cluster/ranks.h"
#include "optim/driver_library.h"
#include "optim/library_versions.h"

namespace pistonopt {
namespace {

std::string compiler() {
#if defined(__clang__)
  return std::string("clang ") + __clang_version__;
#elif defined(__GNUC__)
  return std::string("GCC ") + __VERSION__;
#else
  return "unknown";
#endif
}

}  // namespace

std::string program_version() { return PISTONOPT_VERSION; }

std::string build_commit() { return PISTONOPT_BUILD_COMMIT; }

std::string version_label() { return program_version() + ", commit " + build_commit(); }

std::string version_text() {
  std::string text = "pistonopt " + program_version() + "\n";
  text += "commit: " + build_commit() + "\n";
  text += "compiler: " + compiler() + " (C++ " + std::to_string(__cplusplus) + ")\n";
  auto libraries = design_library_versions();
  libraries.emplace_back("toml++", std::to_string(TOML_LIB_MAJOR) + "." +
                                       std::to_string(TOML_LIB_MINOR) + "." +
                                       std::to_string(TOML_LIB_PATCH));
  libraries.emplace_back("CLI11", CLI11_VERSION);
  libraries.emplace_back("nlohmann-json", std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." +
                                              std::to_string(NLOHMANN_JSON_VERSION_MINOR) + "." +
                                              std::to_string(NLOHMANN_JSON_VERSION_PATCH));
  for (const auto& [name, version] : libraries) text += name + " " + version + "\n";
  // Loaded under an MPI launcher only (app/cluster/ranks.h), so named, not asked.
  const std::optional<std::string> mpi = cluster::mpi_plugin_file();
  text += "MPI plug-in: " + mpi.value_or(std::string("none (built without MPI)")) + "\n";
  const std::optional<std::filesystem::path> drivers = driver_library_file();
  text += "drivers plug-in: " + (drivers ? drivers->string() : std::string("not found")) + "\n";
  return text;
}

}  // namespace pistonopt
