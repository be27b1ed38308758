// flowlayer DEM — the per-thread force and torque buffers of the pair kernels and their
// reduction into the particles' forces.
//
// Forces are accumulated without atomics: each thread's kernels add into its own buffer, and
// the pass sums the buffers per particle in thread order (a fixed order: a run is bit-for-bit
// reproducible for a fixed thread count), zeroing what it sums for the next pass.
#pragma once

#include "dem/vec.hpp"

#include <cstddef>
#include <vector>

namespace fl::dem::detail {

struct ForceTorque {  ///< a per-thread accumulator entry
  Vec3 f, t;
};

class ThreadBuffers {
 public:
  /// Buffers for up to `threads` threads (emptied).
  void reset(int threads) { ft_.assign(static_cast<std::size_t>(threads), {}); }
  [[nodiscard]] int max_threads() const { return static_cast<int>(ft_.size()); }
  /// Before the kernels of a pass: nthreads buffers of at least n zero entries. They are cleared
  /// only when that is not known (new or resized buffers, another thread count, a pass that did
  /// not complete).
  void begin_pass(int nthreads, std::size_t n);
  /// After a completed pass: every entry the kernels wrote has been summed and zeroed.
  void end_pass(int nthreads) { zero_threads_ = nthreads; }
  [[nodiscard]] ForceTorque* buffer(std::size_t t) { return ptr_[t]; }
  /// Particles [i0, i1): force and torque = the sums of the buffers in thread order (thread t
  /// wrote only [split[t], reach[t]); the thread that owns row i always did), the summed
  /// entries zeroed.
  void reduce(std::size_t i0, std::size_t i1, int nthreads, const std::size_t* split, const std::size_t* reach,
              Vec3* force, Vec3* torque);

 private:
  std::vector<std::vector<ForceTorque>> ft_;  // per-thread force + torque buffers
  std::vector<ForceTorque*> ptr_;             // their data, for the pass
  // The buffers are all zero (the pass zeroes what it sums) for this many threads; 0: unknown
  // (new, resized, or a pass did not complete), so they are cleared before the kernels.
  int zero_threads_ = 0;
};

}  // namespace fl::dem::detail
