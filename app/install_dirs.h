// Where pistonopt finds the files it reads at run time (the gnuplot scripts,
// the plug-ins). An installed executable finds them relative to its own
// directory, where CMake installed them (PISTONOPT_*_FROM_BINDIR, set by
// CMake); one in the build tree finds them where the build left them.
#pragma once

#include <filesystem>
#include <vector>

namespace pistonopt {

// The directory of the running executable / relative, normalised; empty when
// the executable's path cannot be read.
std::filesystem::path beside_executable(const std::filesystem::path& relative);

// Where a plug-in of this name is: beside the executable (the build tree),
// then where an installed tree has it (LIBDIR/pistonopt); unreadable ones left out.
std::vector<std::filesystem::path> plugin_places(const std::filesystem::path& name);

}  // namespace pistonopt
