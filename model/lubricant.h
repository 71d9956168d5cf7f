// The oil's viscosity at its temperature, from two points of its data sheet.
//
// ASTM D341 (Walther): log10(log10(Z)) = A - B log10(T), Z = nu + 0.7, nu the
// kinematic viscosity in mm^2/s (cSt) and T the absolute temperature in K; the
// line through the data sheet's viscosities at 40 and 100 degC gives nu at any
// temperature. The form Z = nu + 0.7 holds down to nu = 2 mm^2/s; below it the
// standard adds terms this implementation does not have, so a viscosity under
// 2 mm^2/s is refused.
//
// The density follows rho(T) = rho_15 (1 - alpha (T - 15 degC)) with alpha the
// volumetric thermal expansion coefficient; mu = rho nu.
#pragma once

namespace pistonopt {

// The lowest kinematic viscosity the Walther form above holds for [m^2/s].
inline constexpr double kWaltherMinViscosity_m2_s = 2e-6;

// The ISO 3448 viscosity grades up to VG 100: the kinematic viscosity at 40 degC
// in mm^2/s (each a class of +-10 % about it).
inline constexpr int kIsoGrades[] = {2, 3, 5, 7, 10, 15, 22, 32, 46, 68, 100};

// A typical volumetric thermal expansion coefficient of mineral and ester
// refrigeration oils [1/K].
inline constexpr double kOilExpansion_per_K = 6.5e-4;

// Kinematic viscosity [m^2/s] at temperature_C on the ASTM D341 line through
// (40 degC, nu_40) and (100 degC, nu_100). Throws std::invalid_argument unless
// nu_40 > nu_100 >= 2 mm^2/s.
double walther_viscosity_m2_s(double nu_40_m2_s, double nu_100_m2_s, double temperature_C);

// Density [kg/m^3] at temperature_C from the density at 15 degC.
double oil_density_kg_m3(double density_15C_kg_m3, double temperature_C);

}  // namespace pistonopt
