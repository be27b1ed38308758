#include "dem/pair_geometry.hpp"

#include <cstdint>

namespace fl::dem::detail {

void compute_pair_geometry(const NeighbourList& nl, const Particles& p, int nthreads, std::vector<PairGeometry>& geo) {
  // Computed once per build (the same expressions as per step before).
  const std::size_t npairs = nl.pair_count();
  geo.resize(npairs);
  const auto& pi = nl.pair_i();
  const auto& pj = nl.pair_j();
  const double* rad = p.radius.data();
  const double* mass = p.mass.data();
  const double* inert = p.inertia.data();
  PairGeometry* out = geo.data();
  const auto np = static_cast<std::int64_t>(npairs);
#pragma omp parallel for num_threads(nthreads) schedule(static)
  for (std::int64_t kk = 0; kk < np; ++kk) {
    const auto k = static_cast<std::size_t>(kk);
    out[k] = pair_geometry(rad, mass, inert, pi[k], pj[k]);
  }
}

}  // namespace fl::dem::detail
