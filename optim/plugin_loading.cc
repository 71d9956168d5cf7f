#include "optim/plugin_loading.h"

#include <dlfcn.h>

#include <stdexcept>
#include <system_error>

namespace pistonopt {

namespace fs = std::filesystem;

std::optional<fs::path> first_existing(const std::vector<fs::path>& candidates) {
  std::error_code ec;
  for (const fs::path& path : candidates) {
    if (fs::is_regular_file(path, ec)) return path;
  }
  return std::nullopt;
}

std::string joined(const std::vector<fs::path>& paths) {
  std::string text;
  for (const fs::path& p : paths) text += (text.empty() ? "" : ", ") + p.string();
  return text;
}

void* plugin_entry(const fs::path& path, const char* symbol, SymbolScope scope) {
  const int flags = RTLD_NOW | (scope == SymbolScope::global ? RTLD_GLOBAL : RTLD_LOCAL);
  void* handle = ::dlopen(path.c_str(), flags);
  if (handle == nullptr) {
    throw std::runtime_error("cannot load the plug-in " + path.string() + ": " + ::dlerror());
  }
  void* entry = ::dlsym(handle, symbol);
  if (entry == nullptr) {
    throw std::runtime_error("the plug-in " + path.string() + " has no " + symbol +
                             " (not a pistonopt plug-in?)");
  }
  return entry;
}

}  // namespace pistonopt
