// flowlayer DEM — per listed pair, what is fixed while the neighbour list lives: the effective
// radius, mass and rolling inertia, and the contact test's bound.
#pragma once

#include "dem/neighbours.hpp"
#include "dem/particles.hpp"

#include <cstddef>
#include <vector>

namespace fl::dem::detail {

struct PairGeometry {  ///< per listed pair, fixed while the list lives
  double R_star, m_star, I_r;
  double cut2;  ///< (r_i + r_j)^2: the contact test's bound, one aligned record of four with the rest
};

/// Effective radius, mass and rolling inertia of pair (i, j).
inline PairGeometry pair_geometry(const double* rad, const double* mass, const double* inert, std::size_t i,
                                  std::size_t j) {
  PairGeometry g{};
  const double rsum = rad[i] + rad[j];
  g.R_star = rad[i] * rad[j] / rsum;
  g.m_star = mass[i] * mass[j] / (mass[i] + mass[j]);
  g.I_r = 1.0 / (1.0 / (inert[i] + mass[i] * rad[i] * rad[i]) + 1.0 / (inert[j] + mass[j] * rad[j] * rad[j]));
  g.cut2 = rsum * rsum;
  return g;
}

/// Every listed pair's geometry, parallel to the list (on nthreads threads).
void compute_pair_geometry(const NeighbourList& nl, const Particles& p, int nthreads, std::vector<PairGeometry>& geo);

}  // namespace fl::dem::detail
