#include "app/install_dirs.h"

#include <system_error>

namespace pistonopt {

namespace fs = std::filesystem;

fs::path beside_executable(const fs::path& relative) {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : (self.parent_path() / relative).lexically_normal();
}

std::vector<fs::path> plugin_places(const fs::path& name) {
  std::vector<fs::path> paths;
  for (const fs::path& path : {beside_executable(name),
                               beside_executable(fs::path(PISTONOPT_PLUGIN_FROM_BINDIR) / name)}) {
    if (!path.empty()) paths.push_back(path);
  }
  return paths;
}

}  // namespace pistonopt
