// Synthetic heaps for the heap KPI tests: columns of spheres with a known surface.
#pragma once

#include "analysis/frame.hpp"

#include <array>
#include <cstdint>
#include <random>
#include <vector>

namespace fl::test {

using fl::analysis::Frame;

/// A heap of spheres (diameter d) in columns along `axis` from s0 to s1, every column filled
/// from z_floor up to a top at z_top(s) (+ noise on the top sphere only).
template <class Top>
Frame column_heap(int axis, double s0, double s1, double d, Top z_top, double noise_sd, unsigned seed,
                  double z_floor = 0.0) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_sd > 0.0 ? noise_sd : 1.0);  // drawn only when noise_sd > 0
  std::vector<std::array<double, 3>> pos;
  for (double s = s0 + 0.5 * d; s < s1; s += d) {
    const double top = z_top(s) + (noise_sd > 0.0 ? noise(rng) : 0.0);
    // centres at 0.5 d, 1.5 d, ... below the top sphere, which has its top exactly at `top`
    const double zc_top = top - 0.5 * d;
    for (double z = zc_top; z > z_floor; z -= d) {
      std::array<double, 3> x{0.0, 0.0, z};
      x[static_cast<std::size_t>(axis)] = s;
      pos.push_back(x);
    }
  }
  Frame f;
  f.resize(pos.size(), false);
  for (std::size_t i = 0; i < pos.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    f.id[i] = static_cast<std::int64_t>(i);
    f.position.row(k) << pos[i][0], pos[i][1], pos[i][2];
    f.velocity.row(k).setZero();
    f.diameter[k] = d;
    f.mass[k] = 1e-5;
    f.material[i] = 0;
  }
  return f;
}

}  // namespace fl::test
