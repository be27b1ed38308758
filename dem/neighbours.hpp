// flowlayer DEM — neighbour search: linked cells plus a Verlet skin, periodic on any axis.
//
// The list is a half list (each unordered pair once, i < j) in CSR order (sorted by i, then
// j), with a pair's periodic image chosen by the minimum-image convention at use. A pair is
// listed when |x_i - x_j| < r_i + r_j + skin at build time; the list stays valid until some
// particle has moved more than skin/2 since the build (needs_rebuild()).
#pragma once

#include "dem/vec.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

namespace fl::dem {

struct Domain {
  Vec3 lo = Vec3::Constant(-1.0);
  Vec3 hi = Vec3::Constant(1.0);
  std::array<bool, 3> periodic{false, false, false};
  [[nodiscard]] Vec3 length() const { return hi - lo; }
  [[nodiscard]] bool operator==(const Domain& o) const { return lo == o.lo && hi == o.hi && periodic == o.periodic; }
  /// Minimum-image displacement a - b.
  [[nodiscard]] Vec3 delta(const Vec3& a, const Vec3& b) const {
    Vec3 d = a - b;
    for (int k = 0; k < 3; ++k) {
      if (periodic[k]) {
        const double len = hi[k] - lo[k];
        if (d[k] > 0.5 * len) {
          d[k] -= len;
        } else if (d[k] < -0.5 * len) {
          d[k] += len;
        }
      }
    }
    return d;
  }
  /// Wrap a position into the box along periodic axes.
  void wrap(Vec3& x) const {
    for (int k = 0; k < 3; ++k) {
      if (periodic[k]) {
        const double len = hi[k] - lo[k];
        while (x[k] >= hi[k]) x[k] -= len;
        while (x[k] < lo[k]) x[k] += len;
      }
    }
  }
  void validate() const;
};

class NeighbourList {
 public:
  /// Build from positions and radii. cutoff for a pair is r_i + r_j + skin. Up to `threads`
  /// OpenMP threads share the rows; the list does not depend on their number.
  void build(const std::vector<Vec3>& x, const std::vector<double>& r, const Domain& domain, double skin,
             int threads = 1);
  /// True when the list may have missed a pair: max displacement since build > skin/2,
  /// or the particle count changed.
  [[nodiscard]] bool needs_rebuild(const std::vector<Vec3>& x, const Domain& domain) const;

  [[nodiscard]] std::size_t pair_count() const { return pair_j_.size(); }
  [[nodiscard]] const std::vector<std::uint32_t>& pair_i() const { return pair_i_; }
  [[nodiscard]] const std::vector<std::uint32_t>& pair_j() const { return pair_j_; }
  /// CSR offsets: pairs of i are [offsets()[i], offsets()[i+1]).
  [[nodiscard]] const std::vector<std::uint32_t>& offsets() const { return offsets_; }
  /// Linear cell index of each particle at the last build (for cell-ordered storage).
  [[nodiscard]] const std::vector<std::uint32_t>& cell_of() const { return cell_of_; }
  [[nodiscard]] double skin() const { return skin_; }
  /// Positions at the last build (the reference of needs_rebuild()).
  [[nodiscard]] const std::vector<Vec3>& build_positions() const { return x_at_build_; }
  [[nodiscard]] std::size_t builds() const { return builds_; }
  /// Set the build counter (a restored checkpoint continues its re-sort schedule).
  void set_builds(std::size_t n) { builds_ = n; }
  /// Two-level lists: the grid search runs with `factor` times the skin (> 1), and the builds
  /// in between filter that outer list while this gives exactly the list a search would (see
  /// build()); 1 = a grid search at every build.
  void set_outer_factor(double factor) {
    outer_factor_ = factor;
    outer_valid_ = false;
  }
  /// The particles were renumbered (re-sorted, removed, added, restored): the outer list's
  /// indices mean other particles now, so the next build searches the grid again.
  void forget_outer() { outer_valid_ = false; }
  /// Grid searches for the outer list so far (two-level lists only).
  [[nodiscard]] std::size_t outer_builds() const { return outer_builds_; }
  /// Pairs in the outer list (0 without two-level lists): its memory, 5 bytes a pair.
  [[nodiscard]] std::size_t outer_pair_count() const { return outer_valid_ ? outer_j_.size() : 0; }

 private:
  struct Grid {
    double r_max = 0.0, max_cut = 0.0;
    std::array<int, 3> nc{}, reach{};
    std::array<double, 3> inv{}, csize{};
  };
  static Grid grid_for(const std::vector<double>& r, const Domain& domain, double skin);
  /// cell_of_ for positions x on grid g (the search's counting sort and the filter's cells).
  void assign_cells(const std::vector<Vec3>& x, const Domain& domain, const Grid& g);
  /// Threads for the list's parallel loops: one per 2000 particles, at most `threads`.
  static int blocks_for(std::size_t n, int threads) {
    return std::max(1, std::min(threads, static_cast<int>(n / 2000) + 1));
  }
  void search(const std::vector<Vec3>& x, const std::vector<double>& r, const Domain& domain, double skin, int threads);
  double outer_factor_ = 1.0;
  bool outer_valid_ = false;
  double outer_skin_ = 0.0;
  std::size_t outer_builds_ = 0;
  std::vector<std::uint32_t> outer_off_, outer_j_;
  std::vector<Vec3> outer_x_;
  std::vector<double> outer_r_;
  Domain outer_domain_;
  std::vector<std::uint8_t> keep_;  ///< scratch: which outer pairs the filter keeps
  std::vector<std::uint32_t> pair_i_, pair_j_, offsets_, cell_of_;
  std::vector<Vec3> x_at_build_;
  double skin_ = 0.0;
  std::size_t builds_ = 0;
  // Scratch reused across builds (no per-build allocation once warm).
  std::vector<std::uint32_t> cell_start_, cell_particles_, cell_fill_;
  std::vector<Vec3> xs_;                                 ///< positions in cell order (the search's copy)
  std::vector<double> rs_;                               ///< radii in cell order
  std::vector<std::vector<std::uint64_t>> block_pairs_;  ///< pairs (i << 32 | j) found by each thread
  std::vector<std::size_t> block_count_;                 ///< how many of block_pairs_[b] are pairs
};

/// All pairs with |x_i - x_j| < r_i + r_j + skin by an N^2 search (minimum image): the
/// reference the cell list is tested against.
std::vector<std::pair<std::uint32_t, std::uint32_t>> brute_force_pairs(const std::vector<Vec3>& x,
                                                                       const std::vector<double>& r,
                                                                       const Domain& domain, double skin);

}  // namespace fl::dem
