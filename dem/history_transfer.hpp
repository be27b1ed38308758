// flowlayer DEM — the pair arrays parallel to the neighbour list (contact histories, the byte per
// pair that says a history may be non-zero, the pair geometry) carried over a rebuild.
#pragma once

#include "dem/contact.hpp"
#include "dem/neighbours.hpp"
#include "dem/pair_geometry.hpp"
#include "dem/particles.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace fl::dem::detail {

/// The live histories of the old list (pairs old_i[k], old_j[k]; with `inverse`, old particle
/// index -> new one, SIZE_MAX for a removed particle) into `state` and `touch`, parallel to the
/// new list `nl`; a history whose particles swapped roles changes sign.
void transfer_history(const NeighbourList& nl, const std::vector<std::uint32_t>& old_i,
                      const std::vector<std::uint32_t>& old_j, const std::vector<ContactState>& old_state,
                      const std::vector<std::size_t>* inverse, int nthreads, std::vector<ContactState>& state,
                      std::vector<std::uint8_t>& touch);

/// After a rebuild that kept the particle order: histories, touch flags and geometry carried row
/// by row from the old list (rows old_off, partners old_j; old_geo empty when it is not valid).
void merge_rows(const NeighbourList& nl, const Particles& p, const std::vector<std::uint32_t>& old_off,
                const std::vector<std::uint32_t>& old_j, const std::vector<ContactState>& old_state,
                const std::vector<PairGeometry>& old_geo, int nthreads, std::vector<ContactState>& state,
                std::vector<std::uint8_t>& touch, std::vector<PairGeometry>& geo);

}  // namespace fl::dem::detail
