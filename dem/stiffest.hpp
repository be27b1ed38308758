// flowlayer DEM — the stiffest contact of each force pass and of the run so far.
//
// Each thread keeps the stiffest pair contact of its kernels' rows and the stiffest wall contact
// of the chunks it ran; after the pass they are combined in a fixed order (see note_pass), so the
// result does not depend on which thread ran which chunk.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace fl::dem {

/// How well the time step resolves the stiffest contact: omega_n dt = dt sqrt(k_n / m*), k_n
/// the tangent normal stiffness (eq. 8) at the contact's overlap, m* its effective mass (the
/// particle's mass for a wall). The Rayleigh step bounds wave propagation, not this: a small
/// particle squeezed by a large one or pressed on a wall can exceed the explicit limit of its
/// tangential-rotational mode (about 0.65 for a loaded sphere with the paper's law, 0.83
/// without rolling resistance; tests/dem/test_resolution.cpp, doc/dem.md) and spin up.
struct ContactResolution {
  double omega_dt = 0.0;  ///< the largest omega_n dt seen so far
  double time = 0.0;      ///< when it was seen [s]
  std::int64_t id_a = -1;
  std::int64_t id_b = -1;  ///< the other particle's id, -1 for a wall contact
  int wall = -1;           ///< the wall's index for a wall contact, else -1
};

namespace detail {
struct Stiffest {  ///< the stiffest contact of a pass: max k_n/m* and where
  double q = 0.0;
  std::uint32_t i = 0, j = 0;  ///< particle indices (j unused for walls)
  int wall = -1;               ///< wall index for a wall contact, -1 for a pair
};

/// The stiffer of two contacts: the larger k_n/m, on a tie the lower particle, then wall (a
/// rule that does not depend on which thread saw which contact first).
bool stiffer(const Stiffest& a, const Stiffest& b);

/// Per thread of a pass: its stiffest pair contact and its stiffest wall contact.
class StiffestContacts {
 public:
  /// Room for nthreads threads; the wall entries cleared (the kernels overwrite the pair ones).
  void begin_pass(int nthreads);
  [[nodiscard]] Stiffest& pair(std::size_t t) { return stiff_[2 * t]; }
  [[nodiscard]] Stiffest& wall(std::size_t t) { return stiff_[2 * t + 1]; }
  /// The pass's stiffest contacts into `r` where they exceed it: each thread's pair (their rows
  /// are fixed), then the stiffest wall contact of all threads. `ids` maps indices to ids.
  void note_pass(int nthreads, double dt, double time, const std::int64_t* ids, ContactResolution& r);

 private:
  std::vector<Stiffest> stiff_;  // [2t] thread t's stiffest pair, [2t+1] its stiffest wall contact
};
}  // namespace detail

}  // namespace fl::dem
