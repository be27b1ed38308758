#include "dem/wall_slots.hpp"

#include <stdexcept>

namespace fl::dem::detail {

void WallSlotTable::resize(std::size_t n) {
  if (n > kNone) throw std::length_error("wall slots: too many particles");
  for (std::size_t i = n; i < block_.size(); ++i) release(i);
  block_.resize(n, kNone);
}

void WallSlotTable::clear(std::size_t n) {
  block_.assign(n, kNone);
  pool_.clear();
  free_.clear();
}

WallSlot* WallSlotTable::ensure(std::size_t i) {
  if (block_[i] == kNone) {
    if (free_.empty()) {
      const std::size_t b = pool_.size() / kWallSlots;
      if (b >= kNone) throw std::length_error("wall slots: too many blocks");
      pool_.resize(pool_.size() + kWallSlots);
      free_.push_back(static_cast<std::uint32_t>(b));
    }
    block_[i] = free_.back();
    free_.pop_back();
  }
  return of(i);
}

void WallSlotTable::release(std::size_t i) {
  if (block_[i] == kNone) return;
  WallSlot* s = of(i);
  for (int k = 0; k < kWallSlots; ++k) s[k] = WallSlot{};
  free_.push_back(block_[i]);
  block_[i] = kNone;
}

void WallSlotTable::hold(const std::vector<std::uint32_t>& visited, bool every) {
  if (every) {
    for (std::size_t i = 0; i < block_.size(); ++i) ensure(i);
    return;
  }
  std::size_t next = 0;  // the next visited particle
  for (std::size_t i = 0; i < block_.size(); ++i) {
    if (next < visited.size() && visited[next] == i) {
      ensure(i);
      ++next;
    } else {
      release(i);
    }
  }
}

void WallSlotTable::permute(const std::vector<std::size_t>& order) {
  std::vector<std::uint32_t> b(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) b[k] = block_[order[k]];
  block_.swap(b);
}

void WallSlotTable::remove_if(const std::vector<char>& remove) {
  std::size_t k = 0;
  for (std::size_t i = 0; i < block_.size(); ++i) {
    if (remove[i]) {
      release(i);
      continue;
    }
    block_[k++] = block_[i];
  }
  block_.resize(k);
}

}  // namespace fl::dem::detail
