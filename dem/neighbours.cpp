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

void NeighbourList::build(const std::vector<Vec3>& x, const std::vector<double>& r, const Domain& domain, double skin,
                          int threads) {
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
  // Cells of half the largest cutoff (2 r_max + skin) / 2, searched to +-2 cells and pruned per
  // particle: a cell whose box is farther from x_i than r_i + r_max + skin is skipped. In a
  // polydisperse bed this tests ~4x fewer candidates than a 27-cell stencil of full-size cells.
  const double max_cut = 2.0 * r_max + skin;
  const Vec3 len = domain.length();
  std::array<int, 3> nc{};
  for (int k = 0; k < 3; ++k) {
    // (in double first: a huge domain or a zero cutoff must not overflow the int)
    const double want = max_cut > 0.0 ? std::floor(len[k] / (0.5 * max_cut)) : 1.0;
    nc[k] = static_cast<int>(std::clamp(want, 1.0, 1.0e6));
  }
  // Bound the grid by the particle count (a huge, sparse domain would otherwise allocate
  // millions of empty cells): coarsen all axes until there are at most 8 cells per particle.
  const double cell_budget = std::max(64.0, 8.0 * static_cast<double>(n));
  for (int iter = 0; iter < 64; ++iter) {
    const double total = static_cast<double>(nc[0]) * nc[1] * nc[2];
    if (total <= cell_budget) break;
    const double f = std::cbrt(total / cell_budget);
    for (int k = 0; k < 3; ++k) nc[k] = std::max(1, static_cast<int>(std::floor(nc[k] / f)));
  }
  std::array<double, 3> inv{}, csize{};
  std::array<int, 3> reach{};
  for (int k = 0; k < 3; ++k) {
    inv[k] = nc[k] / len[k];
    csize[k] = len[k] / nc[k];
    reach[k] = std::clamp(static_cast<int>(std::ceil(max_cut / csize[k])), 1, 3);  // 2, or 3 by rounding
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
  cell_fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) cell_particles_[cell_fill_[cell_of_[i]]++] = static_cast<std::uint32_t>(i);

  // The cells along axis k within reach of a particle in cell c at offset f from the cell's
  // low face, each with its gap (a lower bound of the distance along k to any particle listed
  // in it; out-of-box particles sit in the edge cells, beyond their outer face). A periodic
  // axis too short for distinct offsets lists each of its cells once, with gap 0.
  struct Axis {
    std::array<int, 7> cell{};
    std::array<double, 7> gap{};
    int m = 0;
  };
  auto axis_cells = [&](int c, int k, double f) {
    Axis out;
    if (domain.periodic[k] && 2 * reach[k] + 1 > nc[k]) {
      for (int cc = 0; cc < nc[k]; ++cc) {
        out.cell[static_cast<std::size_t>(out.m)] = cc;
        out.gap[static_cast<std::size_t>(out.m++)] = 0.0;
      }
      return out;
    }
    for (int dc = -reach[k]; dc <= reach[k]; ++dc) {
      int cc = c + dc;
      if (domain.periodic[k]) {
        cc = (cc + nc[k]) % nc[k];
      } else if (cc < 0 || cc >= nc[k]) {
        continue;
      }
      double gap = 0.0;
      if (dc < 0) gap = f + (-dc - 1) * csize[k];
      if (dc > 0) gap = (csize[k] - f) + (dc - 1) * csize[k];
      out.cell[static_cast<std::size_t>(out.m)] = cc;
      out.gap[static_cast<std::size_t>(out.m++)] = std::max(0.0, gap);
    }
    return out;
  };

  // Rows in contiguous blocks, one per thread; each block's pairs are gathered in row order,
  // so the list is the same for any thread count. Within a cell the particles are in
  // ascending index order (the counting sort above), so the candidates j > i of a cell start
  // at an upper_bound.
  const bool periodic = domain.periodic[0] || domain.periodic[1] || domain.periodic[2];
  const int nblocks = std::max(1, std::min(threads, static_cast<int>(n / 2000) + 1));
  block_j_.resize(static_cast<std::size_t>(nblocks));
  const std::uint32_t* cp = cell_particles_.data();
  const std::uint32_t* cs = cell_start_.data();
#pragma omp parallel for num_threads(nblocks) schedule(static, 1)
  for (int b = 0; b < nblocks; ++b) {
    const std::size_t i0 = n * static_cast<std::size_t>(b) / static_cast<std::size_t>(nblocks);
    const std::size_t i1 = n * static_cast<std::size_t>(b + 1) / static_cast<std::size_t>(nblocks);
    std::vector<std::uint32_t>& out = block_j_[static_cast<std::size_t>(b)];
    out.clear();
    std::vector<std::uint32_t> js;
    for (std::size_t i = i0; i < i1; ++i) {
      const Vec3 xi = x[i];
      const double ri_skin = r[i] + skin;
      const double reach_i = ri_skin + r_max;
      const double reach2 = reach_i * reach_i;
      const auto ii = static_cast<std::uint32_t>(i);
      const std::uint32_t ci = cell_of_[i];
      const int cx = static_cast<int>(ci % nc[0]);
      const int cy = static_cast<int>((ci / nc[0]) % nc[1]);
      const int cz = static_cast<int>(ci / (static_cast<std::uint32_t>(nc[0]) * nc[1]));
      const Axis ax = axis_cells(cx, 0, xi.x() - domain.lo.x() - cx * csize[0]);
      const Axis ay = axis_cells(cy, 1, xi.y() - domain.lo.y() - cy * csize[1]);
      const Axis az = axis_cells(cz, 2, xi.z() - domain.lo.z() - cz * csize[2]);
      js.clear();
      for (int a = 0; a < az.m; ++a) {
        const double gz2 = az.gap[static_cast<std::size_t>(a)] * az.gap[static_cast<std::size_t>(a)];
        if (gz2 >= reach2) continue;
        for (int bb = 0; bb < ay.m; ++bb) {
          const double gyz2 = gz2 + ay.gap[static_cast<std::size_t>(bb)] * ay.gap[static_cast<std::size_t>(bb)];
          if (gyz2 >= reach2) continue;
          const std::size_t row = (static_cast<std::size_t>(az.cell[static_cast<std::size_t>(a)]) * nc[1] +
                                   ay.cell[static_cast<std::size_t>(bb)]) *
                                  nc[0];
          for (int c = 0; c < ax.m; ++c) {
            const double g = ax.gap[static_cast<std::size_t>(c)];
            if (gyz2 + g * g >= reach2) continue;
            const std::size_t cell = row + ax.cell[static_cast<std::size_t>(c)];
            const std::uint32_t* last = cp + cs[cell + 1];
            for (const std::uint32_t* s = std::upper_bound(cp + cs[cell], last, ii); s < last; ++s) {
              const std::uint32_t j = *s;
              const double cut = ri_skin + r[j];
              const Vec3 d = periodic ? domain.delta(xi, x[j]) : Vec3(xi - x[j]);
              if (d.squaredNorm() < cut * cut) js.push_back(j);
            }
          }
        }
      }
      std::sort(js.begin(), js.end());
      out.insert(out.end(), js.begin(), js.end());
      offsets_[i + 1] = static_cast<std::uint32_t>(js.size());  // row length; prefix-summed below
    }
  }
  for (std::size_t i = 0; i < n; ++i) offsets_[i + 1] += offsets_[i];
  pair_j_.resize(offsets_[n]);
  pair_i_.resize(offsets_[n]);
  std::size_t at = 0;
  for (const auto& out : block_j_) {
    std::copy(out.begin(), out.end(), pair_j_.begin() + static_cast<std::ptrdiff_t>(at));
    at += out.size();
  }
  for (std::size_t i = 0; i < n; ++i)
    std::fill(pair_i_.begin() + offsets_[i], pair_i_.begin() + offsets_[i + 1], static_cast<std::uint32_t>(i));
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
