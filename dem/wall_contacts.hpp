// flowlayer DEM — the wall contacts of the force pass: per particle in reach of a wall, the
// contact with its history slot, the law, and the force and torque added after the particle's
// pair sums.
//
// Two sinks take the contacts: the scalar one runs the law per contact; the batched one (the
// paper's or the parity law on an AVX2 CPU) queues a chunk's contacts with their geometry and
// relative velocities and runs the law four at a time (simd::wall_law_avx2), then adds their
// forces in the queue's order, which is the order of the contacts: the same sums either way.
#pragma once

#include "dem/contact.hpp"
#include "dem/pair_kernel_simd.hpp"
#include "dem/stiffest.hpp"
#include "dem/vec.hpp"
#include "dem/walls.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace fl::dem::detail {

inline constexpr int kWallSlots = 4;  ///< simultaneous wall contacts tracked per particle

struct WallSlot {  ///< one wall contact's history, in a particle's fixed slots
  std::int32_t wall = -1;
  ContactState state;
};

/// The law for wall contacts (the options of the paper's and the parity law fixed at compile
/// time where one of them is chosen: the option branches fold away, the arithmetic is the same).
using WallLaw = ContactForces (*)(const ContactLaw&, const PairConstants&, const ContactGeometry&, const Vec3&,
                                  const Vec3&, double, ContactState&);
[[nodiscard]] WallLaw select_wall_law(const ContactLaw& l);

/// Everything the wall contacts of a pass read and write.
struct WallInputs {
  const Wall* walls;
  int nwalls;
  WallSlot* slot_pool;              ///< the slots of particle i: slot_pool + slot_block[i] * kWallSlots
  const std::uint32_t* slot_block;  ///< (every particle the pass visits holds a block)
  const std::uint32_t* mask;        ///< per particle: bit w = test wall w (w < 32)
  std::uint32_t always;             ///< walls tested against every particle
  const std::uint32_t* cand;        ///< particles with a non-zero mask, ascending
  const std::uint32_t* cand_end;
  const Vec3 *x, *v, *w;
  const double *rad, *mass, *inert;
  const std::int32_t* mat;
  const PairConstants* pc;  ///< [n_mat * n_mat]
  std::size_t nm;
  ContactLaw law;
  double dt;
  WallLaw scalar_law;
  bool batched;  ///< the law in AVX2 lanes (use_vector_wall_law)
  simd::Law lanes_law;
  Vec3* force;
  Vec3* torque;
};

/// One thread's wall contacts of a pass, chunk by chunk.
class WallContacts {
 public:
  // (the queue's lanes are written before they are read: its count starts at 0)
  // cppcheck-suppress uninitMemberVar
  WallContacts(const WallInputs& in, Stiffest& stiffest) : in_(in), stiff_(stiffest) {}
  /// The wall contacts of particles [i0, i1) in reach of a wall (of all of them when a wall is
  /// tested against every particle), in index order, each after the particle's pair sums.
  void chunk(std::size_t i0, std::size_t i1);
  [[nodiscard]] std::size_t contacts() const { return contacts_; }

 private:
  struct ScalarSink;
  struct BatchSink;
  template <class Sink>
  void chunk_into(std::size_t i0, std::size_t i1, Sink& sink);
  template <class Sink>
  void contacts_of(std::size_t i, std::uint32_t mask, Sink& sink);
  void add(std::size_t i, int wi, double k_n, const Vec3& f, const Vec3& t);
  void flush();

  const WallInputs& in_;
  Stiffest& stiff_;  // this thread's stiffest wall contact
  std::size_t contacts_ = 0;
  // The batched sink's queue: the contacts' inputs and outputs, their particles and walls, and
  // a zero history for each contact without a free slot.
  simd::WallBatch batch_;
  std::array<ContactState, simd::WallBatch::kCapacity> scratch_;
  std::array<std::uint32_t, simd::WallBatch::kCapacity> particle_{};
  std::array<int, simd::WallBatch::kCapacity> wall_{};
};

}  // namespace fl::dem::detail
