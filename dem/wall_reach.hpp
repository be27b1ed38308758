// flowlayer DEM — which particles each wall can touch before the next neighbour rebuild.
//
// Walls whose surface does not move through space are tested only against the particles within
// 1.25 skin of them at the last build (a particle moves less than skin/2 from its build
// position, and this may run up to skin/2 after the build); the others against every particle.
#pragma once

#include "dem/vec.hpp"
#include "dem/wall_contacts.hpp"
#include "dem/wall_slots.hpp"
#include "dem/walls.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace fl::dem::detail {

struct WallReach {
  std::vector<std::uint32_t> mask;        // per particle: bit w = test wall w (w < 32)
  std::uint32_t always = 0;               // walls tested against every particle
  std::vector<std::uint32_t> candidates;  // particles with a non-zero mask, ascending

  /// For the n particles at x (radii rad) and the list's skin; a particle's slot for a wall out
  /// of its reach is freed here, as the full test would have done at the next step, and the
  /// slot table holds blocks for exactly the particles the pass will visit.
  void update(const std::vector<Wall>& walls, const Vec3* x, const double* rad, std::size_t n, double skin,
              WallSlotTable& slots, int nthreads);
};

}  // namespace fl::dem::detail
