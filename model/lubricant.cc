#include "model/lubricant.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace pistonopt {
namespace {

constexpr double kCelsiusZero_K = 273.15;

// log10(log10(nu [mm^2/s] + 0.7)).
double walther_z(double nu_m2_s) { return std::log10(std::log10(nu_m2_s * 1e6 + 0.7)); }

}  // namespace

double walther_viscosity_m2_s(double nu_40_m2_s, double nu_100_m2_s, double temperature_C) {
  if (!(nu_100_m2_s >= kWaltherMinViscosity_m2_s && nu_40_m2_s > nu_100_m2_s)) {
    throw std::invalid_argument("walther_viscosity_m2_s: needs nu_40 > nu_100 >= 2 mm^2/s (got " +
                                std::to_string(nu_40_m2_s * 1e6) + " and " +
                                std::to_string(nu_100_m2_s * 1e6) + ")");
  }
  const double log_t40 = std::log10(40.0 + kCelsiusZero_K);
  const double log_t100 = std::log10(100.0 + kCelsiusZero_K);
  const double b = (walther_z(nu_40_m2_s) - walther_z(nu_100_m2_s)) / (log_t100 - log_t40);
  const double a = walther_z(nu_40_m2_s) + b * log_t40;
  const double z = a - b * std::log10(temperature_C + kCelsiusZero_K);
  return (std::pow(10.0, std::pow(10.0, z)) - 0.7) * 1e-6;
}

double oil_density_kg_m3(double density_15C_kg_m3, double temperature_C) {
  return density_15C_kg_m3 * (1.0 - kOilExpansion_per_K * (temperature_C - 15.0));
}

}  // namespace pistonopt
