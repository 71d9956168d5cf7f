#include "app/install_dirs.h"

#include <system_error>

namespace pistonopt {

namespace fs = std::filesystem;

fs::path beside_executable(const fs::path& relative) {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : (self.parent_path() / relative).lexically_normal();
}

}  // namespace pistonopt
