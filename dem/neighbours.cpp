#include "dem/neighbours.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace fl::dem {

void Domain::validate() const {
  for (int k = 0; k < 3; ++k) {
    if (!(std::isfinite(lo[k]) && std::isfinite(hi[k]) && hi[k] > lo[k])) {
      throw std::invalid_argument("domain: axis " + std::to_string(k) + " has lo = " + std::to_string(lo[k]) +
                                  ", hi = " + std::to_string(hi[k]) + " (need hi > lo)");
    }
  }
}

namespace {
int cell_coord(double x, double lo, double inv_size, int n) {
  int c = static_cast<int>(std::floor((x - lo) * inv_size));
  return std::clamp(c, 0, n - 1);  // non-periodic out-of-box particles go to the edge cells
}
}  // namespace

void NeighbourList::build(const std::vector<Vec3>& x, const std::vector<double>& r, const Domain& domain, double skin) {
  const std::size_t n = x.size();
  skin_ = skin;
  ++builds_;
  x_at_build_ = x;
  pair_i_.clear();
  pair_j_.clear();
  offsets_.assign(n + 1, 0);
  cell_of_.resize(n);
  if (n == 0) return;

  double r_max = 0.0;
  for (double ri : r) r_max = std::max(r_max, ri);
  const double cell_size = 2.0 * r_max + skin;
  const Vec3 len = domain.length();
  std::array<int, 3> nc{};
  std::array<double, 3> inv{};
  for (int k = 0; k < 3; ++k) {
    nc[k] = std::max(1, static_cast<int>(std::floor(len[k] / cell_size)));
    // Cap the cell count so memory stays bounded for huge, sparse domains.
    nc[k] = std::min(nc[k], 1024);
    inv[k] = nc[k] / len[k];
  }
  const std::size_t ncell = static_cast<std::size_t>(nc[0]) * nc[1] * nc[2];

  // Counting sort of particles by cell.
  cell_start_.assign(ncell + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const int cx = cell_coord(x[i].x(), domain.lo.x(), inv[0], nc[0]);
    const int cy = cell_coord(x[i].y(), domain.lo.y(), inv[1], nc[1]);
    const int cz = cell_coord(x[i].z(), domain.lo.z(), inv[2], nc[2]);
    cell_of_[i] = static_cast<std::uint32_t>((cz * nc[1] + cy) * nc[0] + cx);
    ++cell_start_[cell_of_[i] + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_particles_.resize(n);
  {
    std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) cell_particles_[fill[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
  }

  // Distinct neighbour cell coordinates along each axis (wrapped when periodic).
  auto neighbours_1d = [&](int c, int k, std::array<int, 3>& out) {
    int m = 0;
    for (int dc = -1; dc <= 1; ++dc) {
      int cc = c + dc;
      if (domain.periodic[k]) {
        cc = (cc + nc[k]) % nc[k];
      } else if (cc < 0 || cc >= nc[k]) {
        continue;
      }
      bool seen = false;
      for (int q = 0; q < m; ++q) seen = seen || out[q] == cc;
      if (!seen) out[m++] = cc;
    }
    return m;
  };

  const bool periodic = domain.periodic[0] || domain.periodic[1] || domain.periodic[2];
  std::vector<std::uint32_t> js;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 xi = x[i];
    const std::uint32_t ci = cell_of_[i];
    const int cx = static_cast<int>(ci % nc[0]);
    const int cy = static_cast<int>((ci / nc[0]) % nc[1]);
    const int cz = static_cast<int>(ci / (static_cast<std::uint32_t>(nc[0]) * nc[1]));
    std::array<int, 3> ax{}, ay{}, az{};
    const int mx = neighbours_1d(cx, 0, ax), my = neighbours_1d(cy, 1, ay), mz = neighbours_1d(cz, 2, az);
    js.clear();
    for (int a = 0; a < mz; ++a) {
      for (int b = 0; b < my; ++b) {
        for (int c = 0; c < mx; ++c) {
          const std::size_t cell = (static_cast<std::size_t>(az[a]) * nc[1] + ay[b]) * nc[0] + ax[c];
          for (std::uint32_t s = cell_start_[cell]; s < cell_start_[cell + 1]; ++s) {
            const std::uint32_t j = cell_particles_[s];
            if (j <= i) continue;
            const double cut = r[i] + r[j] + skin;
            const Vec3 d = periodic ? domain.delta(xi, x[j]) : Vec3(xi - x[j]);
            if (d.squaredNorm() < cut * cut) js.push_back(j);
          }
        }
      }
    }
    std::sort(js.begin(), js.end());
    for (std::uint32_t j : js) {
      pair_i_.push_back(static_cast<std::uint32_t>(i));
      pair_j_.push_back(j);
    }
    offsets_[i + 1] = static_cast<std::uint32_t>(pair_j_.size());
  }
}

bool NeighbourList::needs_rebuild(const std::vector<Vec3>& x, const Domain& domain) const {
  if (x.size() != x_at_build_.size() || builds_ == 0) return true;
  const double lim2 = 0.25 * skin_ * skin_;
  if (!(domain.periodic[0] || domain.periodic[1] || domain.periodic[2])) {
    // No periodic axis: plain differences, and no early exit, so the loop vectorises.
    bool moved = false;
    for (std::size_t i = 0; i < x.size(); ++i) moved |= (x[i] - x_at_build_[i]).squaredNorm() > lim2;
    return moved;
  }
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (domain.delta(x[i], x_at_build_[i]).squaredNorm() > lim2) return true;
  }
  return false;
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> brute_force_pairs(const std::vector<Vec3>& x,
                                                                       const std::vector<double>& r,
                                                                       const Domain& domain, double skin) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  for (std::size_t i = 0; i < x.size(); ++i) {
    for (std::size_t j = i + 1; j < x.size(); ++j) {
      const double cut = r[i] + r[j] + skin;
      if (domain.delta(x[i], x[j]).squaredNorm() < cut * cut) {
        out.emplace_back(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j));
      }
    }
  }
  return out;
}

}  // namespace fl::dem
