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
  ++builds_;
  const std::size_t n = x.size();
  if (!(outer_factor_ > 1.0) || n == 0) {
    search(x, r, domain, skin, threads);
    outer_valid_ = false;
    return;
  }
  // Two levels: the grid search builds an outer list with outer_factor_ times the skin; while
  // every particle is within (outer skin - skin) / 2 of its place at that search (and the radii
  // are the same), any pair within r_i + r_j + skin now is in the outer list, so filtering the
  // outer list by the pair test gives exactly the list the search would (the same pairs, rows
  // sorted the same). The cell indices (for cell-ordered storage) are the skin's grid's.
  const double outer_skin = outer_factor_ * skin;
  const double lim = 0.5 * (outer_skin - skin) * (1.0 - 1e-9);  // (the margin covers rounding)
  const bool periodic = domain.periodic[0] || domain.periodic[1] || domain.periodic[2];
  bool valid =
      outer_valid_ && outer_skin_ == outer_skin && outer_x_.size() == n && outer_domain_ == domain && outer_r_ == r;
  if (valid) {
    bool moved = false;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 d = periodic ? domain.delta(x[i], outer_x_[i]) : Vec3(x[i] - outer_x_[i]);
      moved |= !(d.squaredNorm() < lim * lim);  // (a NaN position counts as moved)
    }
    valid = !moved;
  }
  if (!valid) {
    search(x, r, domain, outer_skin, threads);
    outer_off_.swap(offsets_);
    outer_j_.swap(pair_j_);
    outer_x_ = x;
    outer_r_ = r;
    outer_skin_ = outer_skin;
    outer_domain_ = domain;
    outer_valid_ = true;
    ++outer_builds_;
  }
  skin_ = skin;
  x_at_build_ = x;
  assign_cells(x, domain, grid_for(r, domain, skin));
  // The filter: a keep flag per outer pair, then the rows.
  const std::size_t nouter = outer_j_.size();
  keep_.resize(nouter);
  offsets_.assign(n + 1, 0);
  const std::uint32_t* ooff = outer_off_.data();
  const std::uint32_t* oj = outer_j_.data();
  std::uint8_t* keep = keep_.data();
  std::uint32_t* off = offsets_.data();
  const int nblocks = blocks_for(n, threads);
  const auto ni = static_cast<std::int64_t>(n);
#pragma omp parallel for num_threads(nblocks) schedule(static)
  for (std::int64_t ii = 0; ii < ni; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    std::uint32_t cnt = 0;
    const double ri_skin = r[i] + skin;
    for (std::uint32_t k = ooff[i]; k < ooff[i + 1]; ++k) {
      const std::uint32_t j = oj[k];
      const double cut = ri_skin + r[j];
      const Vec3 d = periodic ? domain.delta(x[i], x[j]) : Vec3(x[i] - x[j]);
      const bool in = d.squaredNorm() < cut * cut;
      keep[k] = in ? 1 : 0;
      cnt += in ? 1 : 0;
    }
    off[i + 1] = cnt;
  }
  for (std::size_t i = 0; i < n; ++i) off[i + 1] += off[i];
  pair_j_.resize(off[n]);
  pair_i_.resize(off[n]);
  std::uint32_t* pj = pair_j_.data();
  std::uint32_t* pi = pair_i_.data();
#pragma omp parallel for num_threads(nblocks) schedule(static)
  for (std::int64_t ii = 0; ii < ni; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    std::uint32_t q = off[i];
    for (std::uint32_t k = ooff[i]; k < ooff[i + 1]; ++k) {
      if (!keep[k]) continue;
      pj[q] = oj[k];
      pi[q++] = static_cast<std::uint32_t>(i);
    }
  }
}

NeighbourList::Grid NeighbourList::grid_for(const std::vector<double>& r, const Domain& domain, double skin) {
  Grid g;
  const std::size_t n = r.size();
  for (double ri : r) g.r_max = std::max(g.r_max, ri);
  g.max_cut = 2.0 * g.r_max + skin;
  const Vec3 len = domain.length();
  for (int k = 0; k < 3; ++k) {
    // (in double first: a huge domain or a zero cutoff must not overflow the int)
    const double want = g.max_cut > 0.0 ? std::floor(len[k] / (0.5 * g.max_cut)) : 1.0;
    g.nc[k] = static_cast<int>(std::clamp(want, 1.0, 1.0e6));
  }
  // Bound the grid by the particle count (a huge, sparse domain would otherwise allocate
  // millions of empty cells): coarsen all axes until there are at most 8 cells per particle.
  const double cell_budget = std::max(64.0, 8.0 * static_cast<double>(n));
  for (int iter = 0; iter < 64; ++iter) {
    const double total = static_cast<double>(g.nc[0]) * g.nc[1] * g.nc[2];
    if (total <= cell_budget) break;
    const double f = std::cbrt(total / cell_budget);
    for (int k = 0; k < 3; ++k) g.nc[k] = std::max(1, static_cast<int>(std::floor(g.nc[k] / f)));
  }
  for (int k = 0; k < 3; ++k) {
    g.inv[k] = g.nc[k] / len[k];
    g.csize[k] = len[k] / g.nc[k];
    g.reach[k] = std::clamp(static_cast<int>(std::ceil(g.max_cut / g.csize[k])), 1, 3);  // 2, or 3 by rounding
  }
  return g;
}

void NeighbourList::assign_cells(const std::vector<Vec3>& x, const Domain& domain, const Grid& g) {
  cell_of_.resize(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const int cx = cell_coord(x[i].x(), domain.lo.x(), g.inv[0], g.nc[0]);
    const int cy = cell_coord(x[i].y(), domain.lo.y(), g.inv[1], g.nc[1]);
    const int cz = cell_coord(x[i].z(), domain.lo.z(), g.inv[2], g.nc[2]);
    cell_of_[i] = static_cast<std::uint32_t>((cz * g.nc[1] + cy) * g.nc[0] + cx);
  }
}

void NeighbourList::search(const std::vector<Vec3>& x, const std::vector<double>& r, const Domain& domain, double skin,
                           int threads) {
  const std::size_t n = x.size();
  skin_ = skin;
  x_at_build_ = x;
  pair_i_.clear();
  pair_j_.clear();
  offsets_.assign(n + 1, 0);
  cell_of_.resize(n);
  if (n == 0) return;

  // Cells of half the largest cutoff (2 r_max + skin) / 2, searched to +-2 cells and pruned per
  // particle: a cell whose box is farther from x_i than r_i + r_max + skin is skipped. In a
  // polydisperse bed this tests ~4x fewer candidates than a 27-cell stencil of full-size cells.
  const Grid grid = grid_for(r, domain, skin);
  const double r_max = grid.r_max;
  const std::array<int, 3>& nc = grid.nc;
  const std::array<int, 3>& reach = grid.reach;
  const std::array<double, 3>& csize = grid.csize;
  const std::size_t ncell = static_cast<std::size_t>(nc[0]) * nc[1] * nc[2];

  // Counting sort of particles by cell.
  assign_cells(x, domain, grid);
  cell_start_.assign(ncell + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++cell_start_[cell_of_[i] + 1];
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

  // The search runs over the particles in cell order (a copy of positions and radii sorted by
  // cell, ascending index within a cell: the counting sort above). Particle a (sorted position
  // sa) looks only at the cells of the stencil that come at or after its own cell in cell
  // order, and in its own cell only at the particles after it, so each pair is met once. Along x
  // the kept cells of a stencil row are consecutive cells whose particles are contiguous in the
  // sorted copy: one range per (z, y) row instead of one search per cell. A pair is kept with
  // the same test as before (i < j by index: (r_i + skin) + r_j against |x_i - x_j|), then the
  // pairs are put into rows by their lower index and each row is sorted, so the list does not
  // depend on the search order or the thread count.
  const bool periodic = domain.periodic[0] || domain.periodic[1] || domain.periodic[2];
  const std::uint32_t* cp = cell_particles_.data();
  const std::uint32_t* cs = cell_start_.data();
  xs_.resize(n);
  rs_.resize(n);
  for (std::size_t q = 0; q < n; ++q) {
    xs_[q] = x[cp[q]];
    rs_[q] = r[cp[q]];
  }
  const Vec3* xs = xs_.data();
  const double* rs = rs_.data();
  const int nblocks = blocks_for(n, threads);
  block_pairs_.resize(static_cast<std::size_t>(nblocks));
  block_count_.assign(static_cast<std::size_t>(nblocks), 0);
#pragma omp parallel for num_threads(nblocks) schedule(static, 1)
  for (int b = 0; b < nblocks; ++b) {
    const std::size_t q0 = n * static_cast<std::size_t>(b) / static_cast<std::size_t>(nblocks);
    const std::size_t q1 = n * static_cast<std::size_t>(b + 1) / static_cast<std::size_t>(nblocks);
    // The block's pairs go to out[0, cnt): every candidate is written and counted only when it
    // passes (no unpredictable branch); out only grows (its tail is scratch).
    std::vector<std::uint64_t>& out = block_pairs_[static_cast<std::size_t>(b)];
    std::size_t cnt = 0;
    for (std::size_t qa = q0; qa < q1; ++qa) {
      const std::uint32_t ia = cp[qa];
      const Vec3 xa = xs[qa];
      const double ra = rs[qa];
      const double ra_skin = ra + skin;
      const double reach_a = ra_skin + r_max;
      const double reach2 = reach_a * reach_a;
      const std::uint32_t ca = cell_of_[ia];
      const int cx = static_cast<int>(ca % nc[0]);
      const int cy = static_cast<int>((ca / nc[0]) % nc[1]);
      const int cz = static_cast<int>(ca / (static_cast<std::uint32_t>(nc[0]) * nc[1]));
      const std::size_t row_a = static_cast<std::size_t>(cz) * nc[1] + cy;
      // Candidates in sorted positions [q, q_end): the pair test, kept as (lower index, higher).
      const auto scan = [&](std::size_t q, std::size_t q_end) {
        if (q >= q_end) return;
        if (cnt + (q_end - q) > out.size()) out.resize(std::max(2 * out.size(), cnt + (q_end - q) + 4096));
        std::uint64_t* o = out.data();
        for (; q < q_end; ++q) {
          const std::uint32_t ib = cp[q];
          const double rb = rs[q];
          const bool a_first = ia < ib;
          const double cut = a_first ? ra_skin + rb : (rb + skin) + ra;
          const Vec3 d = periodic ? (a_first ? domain.delta(xa, xs[q]) : domain.delta(xs[q], xa))
                                  : (a_first ? Vec3(xa - xs[q]) : Vec3(xs[q] - xa));
          const std::uint64_t lo = a_first ? ia : ib, hi = a_first ? ib : ia;
          o[cnt] = lo << 32 | hi;
          cnt += d.squaredNorm() < cut * cut ? 1 : 0;
        }
      };
      if (!periodic) {
        // No periodic axis: the cells of the +-reach stencil are found by index arithmetic,
        // and along x the kept cells of a row are one run around a's column (the gaps grow
        // away from it), counted from its two ends. The same cells as the general path below.
        const double f[3] = {xa.x() - domain.lo.x() - cx * csize[0], xa.y() - domain.lo.y() - cy * csize[1],
                             xa.z() - domain.lo.z() - cz * csize[2]};
        const int cc[3] = {cx, cy, cz};
        // gap2[k][dc + 3]: the squared gap along axis k to the cells at offset dc (|dc| <= 3).
        double gap2[3][7];
        for (int k = 0; k < 3; ++k) {
          for (int dc = -3; dc <= 3; ++dc) {
            double gap = 0.0;
            if (dc < 0) gap = f[k] + (-dc - 1) * csize[k];
            if (dc > 0) gap = (csize[k] - f[k]) + (dc - 1) * csize[k];
            gap = std::max(0.0, gap);
            gap2[k][dc + 3] = gap * gap;
          }
        }
        // The cells within reach along an axis, given the squared gap g2 already spent on the
        // others: the in-reach cells are the nearest ones on each side (the gaps grow away from
        // a's cell), so each side's extent is a count of passing tests, not a search.
        // th_lo[k][m - 1]: the cell at offset -m along k is within reach when g2 is below it
        // (-inf beyond the grid or the stencil); th_hi the same at +m.
        double th_lo[3][3], th_hi[3][3];
        for (int k = 0; k < 3; ++k) {
          for (int m = 1; m <= 3; ++m) {
            th_lo[k][m - 1] = m <= std::min(reach[k], cc[k]) ? reach2 - gap2[k][3 - m] : -HUGE_VAL;
            th_hi[k][m - 1] = m <= std::min(reach[k], nc[k] - 1 - cc[k]) ? reach2 - gap2[k][3 + m] : -HUGE_VAL;
          }
        }
        const auto extent = [&](int k, double g2, int& lo, int& hi) {
          lo = -(static_cast<int>(g2 < th_lo[k][0]) + static_cast<int>(g2 < th_lo[k][1]) +
                 static_cast<int>(g2 < th_lo[k][2]));
          hi = static_cast<int>(g2 < th_hi[k][0]) + static_cast<int>(g2 < th_hi[k][1]) +
               static_cast<int>(g2 < th_hi[k][2]);
        };
        int z0, z1;
        extent(2, 0.0, z0, z1);
        for (int dz = z0; dz <= z1; ++dz) {
          const double gz2 = gap2[2][dz + 3];
          int y0, y1;
          extent(1, gz2, y0, y1);
          for (int dy = y0; dy <= y1; ++dy) {
            const std::size_t row = static_cast<std::size_t>(cz + dz) * nc[1] + static_cast<std::size_t>(cy + dy);
            if (row < row_a) continue;  // the cells of this row come before a's cell
            const double gyz2 = gz2 + gap2[1][dy + 3];
            int lo, hi;
            extent(0, gyz2, lo, hi);
            const std::size_t base = row * nc[0];
            std::size_t q = cs[base + static_cast<std::size_t>(cx + lo)];
            if (row == row_a) q = qa + 1;  // a's cell from after a, then the cells after it
            scan(q, cs[base + static_cast<std::size_t>(cx + hi) + 1]);
          }
        }
        continue;
      }
      const Axis ax = axis_cells(cx, 0, xa.x() - domain.lo.x() - cx * csize[0]);
      const Axis ay = axis_cells(cy, 1, xa.y() - domain.lo.y() - cy * csize[1]);
      const Axis az = axis_cells(cz, 2, xa.z() - domain.lo.z() - cz * csize[2]);
      for (int za = 0; za < az.m; ++za) {
        const double gz2 = az.gap[static_cast<std::size_t>(za)] * az.gap[static_cast<std::size_t>(za)];
        if (gz2 >= reach2) continue;
        for (int ya = 0; ya < ay.m; ++ya) {
          const std::size_t row = static_cast<std::size_t>(az.cell[static_cast<std::size_t>(za)]) * nc[1] +
                                  ay.cell[static_cast<std::size_t>(ya)];
          if (row < row_a) continue;  // the cells of this row come before a's cell
          const double gyz2 = gz2 + ay.gap[static_cast<std::size_t>(ya)] * ay.gap[static_cast<std::size_t>(ya)];
          if (gyz2 >= reach2) continue;
          const std::size_t base = row * nc[0];
          // Runs of consecutive kept cells along x (two where a periodic x axis wraps).
          int first = -1, last = -1;
          const auto flush = [&]() {
            if (first < 0) return;
            std::size_t q = cs[base + static_cast<std::size_t>(first)];
            const std::size_t q_end = cs[base + static_cast<std::size_t>(last) + 1];
            if (row == row_a) {
              if (last < cx) return;        // before a's cell
              if (first <= cx) q = qa + 1;  // a's cell from after a, then the cells after it
            }
            scan(q, q_end);
          };
          for (int xc = 0; xc < ax.m; ++xc) {
            const double g = ax.gap[static_cast<std::size_t>(xc)];
            if (gyz2 + g * g >= reach2) continue;
            const int c = ax.cell[static_cast<std::size_t>(xc)];
            if (first >= 0 && c == last + 1) {
              last = c;
            } else {
              flush();
              first = last = c;
            }
          }
          flush();
        }
      }
    }
    block_count_[static_cast<std::size_t>(b)] = cnt;
  }
  // Rows by the lower index, each sorted by the higher one.
  for (std::size_t b = 0; b < block_pairs_.size(); ++b)
    for (std::size_t k = 0; k < block_count_[b]; ++k) ++offsets_[(block_pairs_[b][k] >> 32) + 1];
  for (std::size_t i = 0; i < n; ++i) offsets_[i + 1] += offsets_[i];
  const std::size_t npairs = offsets_[n];
  pair_j_.resize(npairs);
  pair_i_.resize(npairs);
  cell_fill_.assign(offsets_.begin(), offsets_.end() - 1);
  for (std::size_t b = 0; b < block_pairs_.size(); ++b) {
    for (std::size_t k = 0; k < block_count_[b]; ++k) {
      const std::uint64_t pr = block_pairs_[b][k];
      pair_j_[cell_fill_[pr >> 32]++] = static_cast<std::uint32_t>(pr & 0xffffffffu);
    }
  }
  const auto ni = static_cast<std::int64_t>(n);
  std::uint32_t* pj = pair_j_.data();
  std::uint32_t* pi = pair_i_.data();
  const std::uint32_t* off = offsets_.data();
#pragma omp parallel for num_threads(nblocks) schedule(static)
  for (std::int64_t ii = 0; ii < ni; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    std::sort(pj + off[i], pj + off[i + 1]);
    std::fill(pi + off[i], pi + off[i + 1], static_cast<std::uint32_t>(i));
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
