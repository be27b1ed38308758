// flowlayer DEM — the Rayleigh time step.
//   T_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766)
// for the smallest particle (DEcalioc, DEcalioc/infrastructure/getRayleigh.m). The
// integration step is a fraction of T_R (paper: 40 % ledge, 60 % drum and incline).
#pragma once

#include <cmath>

namespace fl::dem {

/// Rayleigh time step [s] of a sphere of radius r [m], density rho [kg/m^3], shear modulus G
/// [Pa] and Poisson ratio nu.
inline double rayleigh_time(double r, double rho, double G, double nu) {
  return M_PI * r * std::sqrt(rho / G) / (0.1631 * nu + 0.8766);
}

}  // namespace fl::dem
