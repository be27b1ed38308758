#include "dem/thread_buffers.hpp"

#include <algorithm>
#include <array>

namespace fl::dem::detail {

void ThreadBuffers::begin_pass(int nthreads, std::size_t n) {
  bool zero = zero_threads_ == nthreads;
  for (int t = 0; t < nthreads; ++t) {
    auto& buf = ft_[static_cast<std::size_t>(t)];
    if (buf.size() < n) {
      buf.resize(n);
      zero = false;
    }
  }
  if (!zero) {
    for (int t = 0; t < nthreads; ++t) {
      auto& buf = ft_[static_cast<std::size_t>(t)];
      std::fill(buf.begin(), buf.end(), ForceTorque{Vec3::Zero(), Vec3::Zero()});
    }
  }
  zero_threads_ = 0;  // (until this pass has completed)
  ptr_.resize(static_cast<std::size_t>(nthreads));
  for (int t = 0; t < nthreads; ++t) ptr_[static_cast<std::size_t>(t)] = ft_[static_cast<std::size_t>(t)].data();
}

namespace {
/// Every buffer spans the whole chunk: the sums need no range test per particle.
void reduce_covered(std::size_t i0, std::size_t i1, ForceTorque* const* cover, int ncover, Vec3* force, Vec3* torque) {
  if (ncover == 0) {
    for (std::size_t i = i0; i < i1; ++i) {
      force[i] = Vec3::Zero();
      torque[i] = Vec3::Zero();
    }
    return;
  }
  ForceTorque* b0 = cover[0];
  for (std::size_t i = i0; i < i1; ++i) {
    force[i] = b0[i].f;
    torque[i] = b0[i].t;
    b0[i].f.setZero();
    b0[i].t.setZero();
  }
  for (int c = 1; c < ncover; ++c) {
    ForceTorque* b = cover[c];
    for (std::size_t i = i0; i < i1; ++i) {
      force[i] += b[i].f;
      torque[i] += b[i].t;
      b[i].f.setZero();
      b[i].t.setZero();
    }
  }
}

/// Some buffer ends inside the chunk: per particle, the buffers whose range holds it.
void reduce_partial(std::size_t i0, std::size_t i1, ForceTorque* const* bufs, int nthreads, const std::size_t* split,
                    const std::size_t* reach, Vec3* force, Vec3* torque) {
  for (std::size_t i = i0; i < i1; ++i) {
    Vec3 f = Vec3::Zero(), tq = Vec3::Zero();
    bool first = true;
    for (int t = 0; t < nthreads; ++t) {
      if (i < split[t] || i >= reach[t]) continue;
      ForceTorque& b = bufs[t][i];
      if (first) {
        f = b.f;
        tq = b.t;
        first = false;
      } else {
        f += b.f;
        tq += b.t;
      }
      b.f.setZero();
      b.t.setZero();
    }
    force[i] = f;
    torque[i] = tq;
  }
}
}  // namespace

void ThreadBuffers::reduce(std::size_t i0, std::size_t i1, int nthreads, const std::size_t* split,
                           const std::size_t* reach, Vec3* force, Vec3* torque) {
  // The buffers that hold parts of this chunk's sums, in thread order. Where each of them spans
  // the whole chunk, as nearly always, the sums need no range test per particle.
  constexpr int kCover = 8;
  std::array<ForceTorque*, kCover> cover{};
  int ncover = 0;
  bool partial = false;
  for (int t = 0; t < nthreads; ++t) {
    if (i1 <= split[t] || i0 >= reach[t]) continue;
    if (split[t] <= i0 && i1 <= reach[t] && ncover < kCover) {
      cover[static_cast<std::size_t>(ncover++)] = ptr_[static_cast<std::size_t>(t)];
    } else {
      partial = true;
    }
  }
  if (partial) {
    reduce_partial(i0, i1, ptr_.data(), nthreads, split, reach, force, torque);
  } else {
    reduce_covered(i0, i1, cover.data(), ncover, force, torque);
  }
}

}  // namespace fl::dem::detail
