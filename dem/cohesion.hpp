// flowlayer DEM — SJKR cohesion (simplified Johnson–Kendall–Roberts), the cohesion part of the
// contact law: while two surfaces overlap, an attractive normal force F = k A, with k the
// cohesion energy density [J/m^3] of the material pair and A the area of the circle where the
// two surfaces intersect (as LIGGGHTS' "cohesion sjkr", LIGGGHTS documentation
// "gran cohesion sjkr model").
//
// Particle–particle, centre distance d = R_i + R_j - delta: the surfaces meet on a circle of
// radius a, a^2 = R_i^2 - x^2 with x = (d^2 + R_i^2 - R_j^2) / (2 d) the distance of its plane
// from centre i, so
//   A = pi a^2 = pi/(4 d^2) (R_i + R_j - d)(d + R_i - R_j)(d - R_i + R_j)(d + R_i + R_j).
// Particle–wall (plane at R_i - delta from the centre): A = pi (R_i^2 - (R_i - delta)^2).
//
// In the lever arms of contact.hpp's ContactGeometry (arm = R - delta/2, so d = arm_i + arm_j)
// the four factors are delta, 2 arm_i, 2 arm_j and 2 d + delta, and the wall's area is
// 2 pi delta arm_i (the pair's limit for R_j -> infinity). A wall contact has arm_j = 0.
#pragma once

#include <cmath>

namespace fl::dem {

/// Area [m^2] of the circle where the surfaces of a contact intersect (see the header): overlap
/// delta > 0, lever arms arm_i = R_i - delta/2 and arm_j = R_j - delta/2 (0 for a wall).
inline double sjkr_contact_area(double delta, double arm_i, double arm_j) {
  if (arm_j == 0.0) return 2.0 * M_PI * delta * arm_i;  // a wall
  const double d = arm_i + arm_j;
  return M_PI * delta * arm_i * arm_j * (2.0 * d + delta) / (d * d);
}

/// Magnitude [N] of the attractive SJKR force k A for cohesion energy density k [J/m^3].
inline double sjkr_force(double cohesion_energy_density, double delta, double arm_i, double arm_j) {
  return cohesion_energy_density * sjkr_contact_area(delta, arm_i, arm_j);
}

}  // namespace fl::dem
