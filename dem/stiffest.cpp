#include "dem/stiffest.hpp"

#include <cmath>
#include <tuple>

namespace fl::dem::detail {

bool stiffer(const Stiffest& a, const Stiffest& b) {
  return a.q > b.q || (a.q == b.q && a.q > 0.0 && std::tie(a.i, a.wall) < std::tie(b.i, b.wall));
}

void StiffestContacts::begin_pass(int nthreads) {
  const auto nt = static_cast<std::size_t>(nthreads);
  if (stiff_.size() < 2 * nt) stiff_.resize(2 * nt);
  for (std::size_t t = 0; t < nt; ++t) wall(t) = Stiffest{};
}

void StiffestContacts::note_pass(int nthreads, double dt, double time, const std::int64_t* ids, ContactResolution& r) {
  const auto nt = static_cast<std::size_t>(nthreads);
  // The stiffest wall contact of all threads (by the same rule as within a thread, so it does
  // not depend on which thread ran which chunk).
  for (std::size_t t = 1; t < nt; ++t)
    if (stiffer(wall(t), wall(0))) wall(0) = wall(t);
  const auto note = [&](const Stiffest& c) {
    const double omega_dt = std::sqrt(c.q) * dt;
    if (c.q > 0.0 && omega_dt > r.omega_dt) {
      r.omega_dt = omega_dt;
      r.time = time;
      r.id_a = ids[c.i];
      r.id_b = c.wall < 0 ? ids[c.j] : -1;
      r.wall = c.wall;
    }
  };
  for (std::size_t t = 0; t < nt; ++t) note(pair(t));
  note(wall(0));
}

}  // namespace fl::dem::detail
