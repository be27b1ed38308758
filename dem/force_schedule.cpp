#include "dem/force_schedule.hpp"

#include <algorithm>
#include <atomic>
#include <thread>

namespace fl::dem::detail {

void ForceSchedule::update(const NeighbourList& nl, const Particles& p, const Domain& dom, int nthreads) {
  update_row_split(nl, p, dom, nthreads);
  update_pass_chunks(p.size(), nthreads);  // (the chunks follow the rows' split: n, threads, reach)
}

void ForceSchedule::update_row_split(const NeighbourList& nl, const Particles& p, const Domain& dom, int nthreads) {
  // The work of a row is its listed pairs (the contact test) plus kContactWork for each pair in
  // contact at the list's build positions (12 balances the two threads' kernel instructions in
  // the flowing drum, `callgrind --separate-threads`; doc/performance.md).
  constexpr std::uint64_t kContactWork = 12;
  const std::size_t n = p.size();
  const auto nt = static_cast<std::size_t>(nthreads);
  row_split_.assign(nt + 1, n);
  row_split_[0] = 0;
  row_reach_.assign(nt, n);
  if (nt < 2 || n == 0) return;
  if (nl.offsets().size() != n + 1) return;  // no list for these particles yet: thread 0 takes every row
  const std::uint32_t* off = nl.offsets().data();
  const std::uint32_t* pj = nl.pair_j().data();
  const Vec3* xb = nl.build_positions().size() == n ? nl.build_positions().data() : p.position.data();
  const double* rad = p.radius.data();
  row_work_.resize(n + 1);
  row_work_[0] = 0;
  std::uint64_t* work = row_work_.data();
  const auto ni = static_cast<std::int64_t>(n);
#pragma omp parallel for num_threads(nthreads) schedule(static)
  for (std::int64_t ii = 0; ii < ni; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    std::uint64_t w = off[i + 1] - off[i];
    for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
      const std::uint32_t j = pj[k];
      const double rsum = rad[i] + rad[j];
      if (dom.delta(xb[i], xb[j]).squaredNorm() < rsum * rsum) w += kContactWork;
    }
    work[i + 1] = w;
  }
  for (std::size_t i = 0; i < n; ++i) row_work_[i + 1] += row_work_[i];
  const std::uint64_t total = row_work_[n];
  for (std::size_t t = 1; t < nt; ++t) {
    const std::uint64_t target = total * t / nt;
    const auto r =
        static_cast<std::size_t>(std::lower_bound(row_work_.begin(), row_work_.end(), target) - row_work_.begin());
    row_split_[t] = std::clamp(r, row_split_[t - 1], n);
  }
  // How far each thread's buffer is written: its rows and their partners j (the buffer is
  // zeroed and reduced only up to there, not to n).
  for (std::size_t t = 0; t < nt; ++t) {
    std::size_t end = row_split_[t + 1];
    for (std::uint32_t k = off[row_split_[t]]; k < off[row_split_[t + 1]]; ++k)
      end = std::max(end, static_cast<std::size_t>(pj[k]) + 1);
    row_reach_[t] = end;
  }
}

void ForceSchedule::update_pass_chunks(std::size_t n, int nthreads) {
  // Chunks of about a sixteenth of a thread's share (at least 64 particles); a chunk needs the
  // kernels of the threads whose buffer range [row_split_[t], row_reach_[t]) meets it: it may
  // not be reduced before they have added to it, nor drifted before they have read its
  // positions and velocities (a thread reads only particles in its buffer range).
  const auto nt = static_cast<std::size_t>(nthreads);
  pass_chunk_ = std::max<std::size_t>(64, (n + 16 * nt - 1) / (16 * nt));
  const std::size_t nch = (n + pass_chunk_ - 1) / pass_chunk_;
  chunk_need_.assign(nch, 0);
  chunk_claim_.assign(nch, 0);
  kernel_done_.assign(8 * nt, 0);
  pass_number_ = 0;
  for (std::size_t t = 0; t < nt; ++t) {
    const std::size_t lo = row_split_[t], hi = row_reach_[t];
    if (hi <= lo) continue;
    const std::uint64_t bit = nt > 64 ? ~std::uint64_t{0} : std::uint64_t{1} << t;
    for (std::size_t c = lo / pass_chunk_; c * pass_chunk_ < hi; ++c) chunk_need_[c] |= bit;
  }
}

std::uint64_t ForceSchedule::begin_pass() {
  std::fill(chunk_claim_.begin(), chunk_claim_.end(), 0u);
  return ++pass_number_;
}

void ForceSchedule::Claimer::kernel_done(std::size_t vt) {
  // (release: the kernel's writes and reads happen before any chunk that needs it is run)
  std::atomic_ref<std::uint64_t>(s_.kernel_done_[8 * vt]).store(pass_, std::memory_order_release);
  if (nthreads_ <= 64) mine_ |= std::uint64_t{1} << vt;
}

bool ForceSchedule::Claimer::ready(std::uint64_t mask) const {
  for (std::size_t t = 0; t < static_cast<std::size_t>(nthreads_); ++t) {
    if (t < 64 && !(mask & (std::uint64_t{1} << t))) continue;
    if (std::atomic_ref<std::uint64_t>(s_.kernel_done_[8 * t]).load(std::memory_order_acquire) != pass_) return false;
  }
  return true;
}

bool ForceSchedule::Claimer::take(std::size_t c) {
  return std::atomic_ref<std::uint32_t>(s_.chunk_claim_[c]).exchange(1u, std::memory_order_acq_rel) == 0u;
}

bool ForceSchedule::Claimer::next(std::size_t& ck) {
  const std::size_t nchunks = s_.chunk_need_.size();
  const std::uint64_t* need = s_.chunk_need_.data();
  for (; next_own_ < nchunks; ++next_own_) {
    if ((need[next_own_] & ~mine_) == 0u && mine_ != 0u && take(next_own_)) {
      ck = next_own_++;
      return true;
    }
  }
  for (;;) {
    bool left = false;
    for (std::size_t k = nchunks; k-- > 0;) {
      if (std::atomic_ref<std::uint32_t>(s_.chunk_claim_[k]).load(std::memory_order_relaxed) != 0u) continue;
      if (!ready(need[k])) {
        left = true;
        continue;
      }
      if (take(k)) {
        ck = k;
        return true;
      }
    }
    if (!left) return false;
    // Waiting for another thread's kernel: spin briefly, then yield the core (with more
    // threads than free cores the thread waited for may need it).
    if (++idle_ < 1024) {
#if defined(__x86_64__) || defined(__i386__)
      __builtin_ia32_pause();
#endif
    } else {
      std::this_thread::yield();
    }
  }
}

}  // namespace fl::dem::detail
