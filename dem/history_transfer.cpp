#include "dem/history_transfer.hpp"

#include <algorithm>
#include <cstdint>
#include <utility>

namespace fl::dem::detail {

namespace {
struct Entry {  ///< a live history of the old list in new indices, a < b
  std::uint32_t a, b;
  ContactState s;
};

std::vector<Entry> live_entries(const std::vector<std::uint32_t>& old_i, const std::vector<std::uint32_t>& old_j,
                                const std::vector<ContactState>& old_state, const std::vector<std::size_t>* inverse) {
  std::vector<Entry> live;
  for (std::size_t k = 0; k < old_state.size(); ++k) {
    const ContactState& s = old_state[k];
    if (s.empty()) continue;
    std::size_t a = old_i[k], b = old_j[k];
    if (inverse) {
      a = (*inverse)[a];
      b = (*inverse)[b];
      if (a == SIZE_MAX || b == SIZE_MAX) continue;  // a removed particle
    }
    Entry e{static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b), s};
    if (e.a > e.b) {  // roles swap: the history is "i relative to j", so it changes sign
      std::swap(e.a, e.b);
      e.s.shear = -e.s.shear;
      e.s.roll_torque = -e.s.roll_torque;
    }
    live.push_back(e);
  }
  return live;
}
}  // namespace

void transfer_history(const NeighbourList& nl, const std::vector<std::uint32_t>& old_i,
                      const std::vector<std::uint32_t>& old_j, const std::vector<ContactState>& old_state,
                      const std::vector<std::size_t>* inverse, int nthreads, std::vector<ContactState>& state,
                      std::vector<std::uint8_t>& touch) {
  const std::vector<Entry> live = live_entries(old_i, old_j, old_state, inverse);
  state.assign(nl.pair_count(), ContactState{});
  touch.assign(nl.pair_count(), 0);
  // Each live contact finds its slot in the new list (a pair has one slot, so the threads
  // write disjoint entries).
  const std::uint32_t* off = nl.offsets().data();
  const std::size_t noff = nl.offsets().size();
  const std::uint32_t* pj = nl.pair_j().data();
  ContactState* ps = state.data();
  std::uint8_t* pt = touch.data();
  const Entry* lv = live.data();
  const auto nlive = static_cast<std::int64_t>(live.size());
#pragma omp parallel for num_threads(nthreads) schedule(static)
  for (std::int64_t q = 0; q < nlive; ++q) {
    const Entry& e = lv[q];
    if (e.a + 1 >= noff) continue;
    const std::uint32_t* first = pj + off[e.a];
    const std::uint32_t* last = pj + off[e.a + 1];
    const std::uint32_t* it = std::lower_bound(first, last, e.b);
    if (it != last && *it == e.b) {
      ps[it - pj] = e.s;
      pt[it - pj] = 1;
    }
  }
}

void merge_rows(const NeighbourList& nl, const Particles& p, const std::vector<std::uint32_t>& old_off,
                const std::vector<std::uint32_t>& old_j, const std::vector<ContactState>& old_state,
                const std::vector<PairGeometry>& old_geo, int nthreads, std::vector<ContactState>& state,
                std::vector<std::uint8_t>& touch, std::vector<PairGeometry>& geo) {
  // The particles kept their indices, so row i of the new list and row i of the old one hold
  // the same particle's pairs, both sorted by j: one merge per row carries each live history
  // (what transfer_history's search would find: the same slot, the same values) and the
  // geometry of pairs listed before (the same values compute_pair_geometry computes).
  const std::size_t n = p.size();
  const std::size_t npairs = nl.pair_count();
  state.resize(npairs);
  touch.resize(npairs);
  geo.resize(npairs);
  const std::uint32_t* off = nl.offsets().data();
  const std::uint32_t* pj = nl.pair_j().data();
  const bool have_geo = old_geo.size() == old_j.size();
  const double* rad = p.radius.data();
  const double* mass = p.mass.data();
  const double* inert = p.inertia.data();
  const auto ni = static_cast<std::int64_t>(n);
#pragma omp parallel for num_threads(nthreads) schedule(static)
  for (std::int64_t ii = 0; ii < ni; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    std::uint32_t ko = old_off[i];
    const std::uint32_t ko_end = old_off[i + 1];
    for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
      const std::uint32_t j = pj[k];
      while (ko < ko_end && old_j[ko] < j) ++ko;
      const bool listed = ko < ko_end && old_j[ko] == j;
      const ContactState* s = listed ? &old_state[ko] : nullptr;
      if (s != nullptr && !s->empty()) {
        state[k] = *s;
        touch[k] = 1;
      } else {
        state[k] = ContactState{};
        touch[k] = 0;
      }
      geo[k] = listed && have_geo ? old_geo[ko] : pair_geometry(rad, mass, inert, i, j);
    }
  }
}

}  // namespace fl::dem::detail
