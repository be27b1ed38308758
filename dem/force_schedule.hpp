// flowlayer DEM — how the force pass's work is spread over the OpenMP threads.
//
// The pair rows (particles i with their pairs j > i) are split into contiguous blocks of about
// equal estimated work, one per thread; a thread's buffer is written only in [split[t],
// reach[t]). The per-particle pass then runs in chunks, each taken by whichever thread claims it
// first once the kernels of the threads whose buffers it reads are done: no barrier between
// kernel and pass. Which thread runs a chunk does not change its arithmetic.
#pragma once

#include "dem/neighbours.hpp"
#include "dem/particles.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace fl::dem::detail {

class ForceSchedule {
 public:
  /// The rows' split for nthreads threads from the list's build positions (which checkpoints
  /// store, so a restored run splits as the uninterrupted one did), and the pass's chunks.
  void update(const NeighbourList& nl, const Particles& p, const Domain& dom, int nthreads);
  /// Whether the split is for n particles and nthreads threads.
  [[nodiscard]] bool fits(std::size_t n, int nthreads) const {
    return row_split_.size() == static_cast<std::size_t>(nthreads) + 1 && row_split_.back() == n;
  }
  [[nodiscard]] const std::size_t* split() const { return row_split_.data(); }
  [[nodiscard]] const std::size_t* reach() const { return row_reach_.data(); }
  [[nodiscard]] std::size_t chunk_size() const { return pass_chunk_; }
  /// A new pass: every chunk unclaimed; returns the pass's number.
  std::uint64_t begin_pass();

  /// One thread's side of a pass: it marks its kernels done and claims chunks.
  class Claimer {
   public:
    Claimer(ForceSchedule& s, std::uint64_t pass, int nthreads) : s_(s), pass_(pass), nthreads_(nthreads) {}
    /// Thread vt's kernel is done: its buffer is complete and it reads no more positions.
    void kernel_done(std::size_t vt);
    /// The next chunk to run into `ck`: first the chunks that need only this thread's kernels
    /// (in order), then any chunk whose kernels are done (from the top, where the other
    /// threads' own chunks end), waiting for kernels while some are left; false when every chunk
    /// is taken.
    bool next(std::size_t& ck);

   private:
    [[nodiscard]] bool ready(std::uint64_t mask) const;
    bool take(std::size_t c);
    ForceSchedule& s_;
    std::uint64_t pass_;
    int nthreads_;
    std::uint64_t mine_ = 0;  // bit t: thread t's kernel ran on this thread
    std::size_t next_own_ = 0;
    int idle_ = 0;
  };

 private:
  void update_row_split(const NeighbourList& nl, const Particles& p, const Domain& dom, int nthreads);
  void update_pass_chunks(std::size_t n, int nthreads);

  std::vector<std::size_t> row_split_;   // thread t owns rows [row_split_[t], row_split_[t+1])
  std::vector<std::uint64_t> row_work_;  // prefix of the rows' estimated work
  std::vector<std::size_t> row_reach_;   // thread t's buffer is written only in [row_split_[t], row_reach_[t])
  std::size_t pass_chunk_ = 0;
  std::vector<std::uint64_t> chunk_need_;   // bit t = thread t writes into the chunk
  std::vector<std::uint32_t> chunk_claim_;  // per chunk: claimed this pass (std::atomic_ref)
  std::vector<std::uint64_t> kernel_done_;  // [8 t]: the pass number thread t's kernel finished (atomic_ref)
  std::uint64_t pass_number_ = 0;
};

}  // namespace fl::dem::detail
