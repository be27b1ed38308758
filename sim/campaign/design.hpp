// flowlayer sim — designs of experiments: the list of points (factor -> value) a campaign runs.
//
// Full factorial (every combination of every factor's levels), Plackett–Burman two-level
// screening (N = 8), Latin hypercube (seeded, portable) and an explicit list of points. An
// impossible design (no levels, lo > hi, a value that is not finite, more factors than a
// Plackett–Burman design has columns) is an fl::InputError naming the factor and the value; the
// campaign reader (campaign_file.hpp) re-throws it naming the campaign file.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace fl::sim {

/// One point of a design: factor name -> value.
using DesignPoint = std::map<std::string, double>;

/// A factor with its levels (full factorial).
struct LevelFactor {
  std::string name;
  std::vector<double> levels;
};

/// A factor with a range (Latin hypercube) or two levels (Plackett–Burman: lo = level -1,
/// hi = level +1).
struct RangeFactor {
  std::string name;
  double lo = 0.0, hi = 0.0;
};

/// `count` levels from lo to hi, equally spaced: lo + (hi - lo) * k / (count - 1), the last
/// exactly hi; count 1 gives {lo}. lo > hi, count 0 or a value that is not finite is an
/// fl::InputError naming `factor`.
[[nodiscard]] std::vector<double> linear_levels(double lo, double hi, std::size_t count,
                                                const std::string& factor = "");

/// Every combination of the factors' levels, the first factor varying slowest (row-major), so
/// the point count is the product of the level counts. No factors, a factor without levels, a
/// repeated name or a level that is not finite is an fl::InputError.
[[nodiscard]] std::vector<DesignPoint> full_factorial(const std::vector<LevelFactor>& factors);

/// Plackett & Burman (1946), N = 8: the generator row + + + - + - - (`kPlackettBurman8Generator`),
/// run r (r = 0..6) that row shifted cyclically right r places (entry j of run r is
/// generator[(j - r) mod 7]), run 7 all -1. 8 runs x 7 columns, each column balanced (four +1,
/// four -1) and every pair of columns orthogonal.
inline constexpr std::array<int, 7> kPlackettBurman8Generator = {1, 1, 1, -1, 1, -1, -1};
[[nodiscard]] std::array<std::array<int, 7>, 8> plackett_burman8();

/// The columns of plackett_burman8() that carry the six factors of the paper's Table B.2, in its
/// order (NaBH4-glass e, mu_r, mu_s, NaBH4-NaBH4 e, mu_r, mu_s): with them the cyclic matrix is
/// Table B.2 exactly, run for run (column 6 is left unused).
inline constexpr std::array<std::size_t, 6> kTableB2Columns = {4, 0, 1, 5, 2, 3};

/// The +-1 matrix of a Plackett–Burman N = 8 design for `n_factors` factors: 8 rows, factor k on
/// column columns[k] of plackett_burman8() (columns empty: 0, 1, 2, ...). More than 7 factors,
/// a column out of 0..6, a repeated column or a `columns` of another length is an
/// fl::InputError.
[[nodiscard]] std::vector<std::vector<int>> plackett_burman_matrix(std::size_t n_factors,
                                                                   const std::vector<std::size_t>& columns = {});

/// The 8 points of plackett_burman_matrix: level -1 -> lo, +1 -> hi of each factor.
[[nodiscard]] std::vector<DesignPoint> plackett_burman(const std::vector<RangeFactor>& factors,
                                                       const std::vector<std::size_t>& columns = {});

/// Latin hypercube of `n` points over [lo, hi] of each factor: each factor's range cut into n
/// equal strata, each stratum holding exactly one point. Algorithm (portable, a function of the
/// seed alone): one std::mt19937_64 seeded with `seed`; for each factor in order, a permutation
/// of 0..n-1 by Fisher–Yates (for i = n-1 down to 1, j = uniform in 0..i by rejection sampling
/// on the raw 64-bit draws, swap), then for each point k in order u = (draw >> 11) * 2^-53 in
/// [0, 1) and value = lo + (hi - lo) * (perm[k] + u) / n. n = 0, lo > hi or a value that is not
/// finite is an fl::InputError.
[[nodiscard]] std::vector<DesignPoint> latin_hypercube(const std::vector<RangeFactor>& factors, std::size_t n,
                                                       std::uint64_t seed);

/// An explicit list: row k gives point k, values in the order of `names`. No names, no rows, a
/// row of another length, a repeated name or a value that is not finite is an fl::InputError.
[[nodiscard]] std::vector<DesignPoint> explicit_points(const std::vector<std::string>& names,
                                                       const std::vector<std::vector<double>>& rows);

}  // namespace fl::sim
