#include "optim/driver_library.h"

#include <cstdlib>
#include <mutex>
#include <stdexcept>

#include "optim/plugin_loading.h"

namespace pistonopt {
namespace {

namespace fs = std::filesystem;

struct Loader {
  std::mutex lock;
  std::vector<fs::path> added;  // by add_driver_library_candidates
  const DriverLibrary* library = nullptr;
  std::optional<fs::path> file;
};

Loader& loader() {
  static Loader l;
  return l;
}

// PISTONOPT_DRIVERS_PLUGIN alone when it is set (a path given is the one
// meant); else the host's places, the install tree, the build tree.
std::vector<fs::path> candidates(const std::vector<fs::path>& added) {
  if (const char* given = std::getenv("PISTONOPT_DRIVERS_PLUGIN")) return {fs::path(given)};
  std::vector<fs::path> paths;
  paths.insert(paths.end(), added.begin(), added.end());
  paths.push_back(fs::path(PISTONOPT_DRIVERS_INSTALL_DIR) / kDriverPluginName);
  paths.push_back(fs::path(PISTONOPT_DRIVERS_BUILD_DIR) / kDriverPluginName);
  return paths;
}

const DriverLibrary* load(const fs::path& path) {
  using Entry = const DriverLibrary* (*)();
  const auto entry =
      reinterpret_cast<Entry>(plugin_entry(path, "pistonopt_driver_library", SymbolScope::local));
  const DriverLibrary* library = entry();
  if (library == nullptr || library->abi_version != kDriverLibraryAbi) {
    throw std::runtime_error("the drivers plug-in " + path.string() +
                             " belongs to another build of pistonopt (rebuild it, or point "
                             "PISTONOPT_DRIVERS_PLUGIN at this build's)");
  }
  return library;
}

}  // namespace

const DriverLibrary& driver_library() {
  Loader& l = loader();
  const std::lock_guard<std::mutex> hold(l.lock);
  if (l.library != nullptr) return *l.library;
  const std::vector<fs::path> looked = candidates(l.added);
  const std::optional<fs::path> path = first_existing(looked);
  if (!path) {
    throw std::runtime_error(std::string("the Ceres and pagmo2 drivers' plug-in ") +
                             kDriverPluginName + " was not found (looked for " + joined(looked) +
                             "); build the target pistonopt_drivers, or set "
                             "PISTONOPT_DRIVERS_PLUGIN to its path");
  }
  l.library = load(*path);
  l.file = path;
  return *l.library;
}

std::optional<fs::path> driver_library_file() {
  Loader& l = loader();
  const std::lock_guard<std::mutex> hold(l.lock);
  return l.file ? l.file : first_existing(candidates(l.added));
}

void add_driver_library_candidates(const std::vector<fs::path>& paths) {
  Loader& l = loader();
  const std::lock_guard<std::mutex> hold(l.lock);
  l.added.insert(l.added.end(), paths.begin(), paths.end());
}

}  // namespace pistonopt
