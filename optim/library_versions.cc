#include "optim/library_versions.h"

#include <Eigen/Core>
#include <boost/version.hpp>
#include <nlopt.hpp>
#include <stdexcept>

#include "optim/driver_library.h"

namespace pistonopt {

std::vector<std::pair<std::string, std::string>> design_library_versions() {
  int major = 0, minor = 0, bugfix = 0;
  nlopt::version(major, minor, bugfix);
  const auto dotted = [](int a, int b, int c) {
    return std::to_string(a) + "." + std::to_string(b) + "." + std::to_string(c);
  };
  // Without the plug-in the drivers cannot run; --version still answers.
  std::string ceres = "unknown (no drivers plug-in)", pagmo = ceres;
  try {
    const DriverLibrary& drivers = driver_library();
    ceres = drivers.ceres_version;
    pagmo = drivers.pagmo_version;
  } catch (const std::runtime_error&) {
  }
  return {
      {"Eigen", dotted(EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION)},
      {"Boost", dotted(BOOST_VERSION / 100000, BOOST_VERSION / 100 % 1000, BOOST_VERSION % 100)},
      {"NLopt", dotted(major, minor, bugfix)},
      {"Ceres", ceres},
      {"pagmo2", pagmo}};
}

}  // namespace pistonopt
