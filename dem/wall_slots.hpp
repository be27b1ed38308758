// flowlayer DEM — the wall-contact histories: kWallSlots slots per particle that a wall can
// reach, kept in a pool of blocks. A particle holds a block only while the pass visits it (in
// reach of a wall at the last neighbour build, or every particle when some wall is tested
// against all); the others hold none, so the histories cost 4 B per particle plus one block per
// particle near a wall. Which block a particle holds never changes the arithmetic.
#pragma once

#include "dem/wall_contacts.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace fl::dem::detail {

class WallSlotTable {
 public:
  static constexpr std::uint32_t kNone = UINT32_MAX;

  /// n particles; new ones hold no block, the others keep theirs.
  void resize(std::size_t n);
  [[nodiscard]] std::size_t size() const { return block_.size(); }
  /// Particle i's kWallSlots slots, or nullptr while it holds none (all its slots are empty).
  [[nodiscard]] WallSlot* of(std::size_t i) {
    return block_[i] == kNone ? nullptr : pool_.data() + std::size_t{block_[i]} * kWallSlots;
  }
  [[nodiscard]] const WallSlot* of(std::size_t i) const {
    return block_[i] == kNone ? nullptr : pool_.data() + std::size_t{block_[i]} * kWallSlots;
  }
  /// Particle i's slots, a block of empty ones given when it holds none (not thread-safe).
  WallSlot* ensure(std::size_t i);
  /// After the reach test: blocks for exactly the particles the pass visits — `every` one, or
  /// those in `visited` (ascending) — the others' blocks (then empty) back to the pool.
  void hold(const std::vector<std::uint32_t>& visited, bool every);
  /// The particle that was at order[k] is now at k.
  void permute(const std::vector<std::size_t>& order);
  /// Drop the particles with remove[i] != 0 (the others keep their order and slots).
  void remove_if(const std::vector<char>& remove);
  /// Every particle without a block.
  void clear(std::size_t n);

  /// The pass's view: slots of particle i at pool() + blocks()[i] * kWallSlots (every visited
  /// particle holds a block).
  [[nodiscard]] WallSlot* pool() { return pool_.data(); }
  [[nodiscard]] const std::uint32_t* blocks() const { return block_.data(); }

 private:
  void release(std::size_t i);
  std::vector<std::uint32_t> block_;  // per particle: its block, or kNone
  std::vector<WallSlot> pool_;        // [blocks * kWallSlots]
  std::vector<std::uint32_t> free_;   // blocks not held
};

}  // namespace fl::dem::detail
