#include "optim/plugin/plugin_parts.h"

extern "C" __attribute__((visibility("default"))) const pistonopt::DriverLibrary*
pistonopt_driver_library() {
  using namespace pistonopt;
  static const DriverLibrary library = [] {
    DriverLibrary l;
    l.abi_version = kDriverLibraryAbi;
    l.ceres_version = plugin::ceres_version();
    l.pagmo_version = plugin::pagmo_version();
    l.least_squares = &plugin::least_squares;
    l.nsga2 = &plugin::nsga2;
    l.hypervolume = &plugin::hypervolume;
    return l;
  }();
  return &library;
}
