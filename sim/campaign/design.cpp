#include "sim/campaign/design.hpp"

#include "analysis/io/error.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>

namespace fl::sim {

namespace {

[[noreturn]] void fail(const std::string& factor, const std::string& message, const std::string& value = {}) {
  throw InputError("", 0, factor, message, value);
}

std::string text(double x) { return fmt::format("{}", x); }

void require_finite(double x, const std::string& factor) {
  if (!std::isfinite(x)) fail(factor, "must be a finite number", text(x));
}

void require_unique(const std::vector<std::string>& names) {
  std::set<std::string> seen;
  for (const std::string& n : names) {
    if (n.empty()) fail(n, "a factor needs a name");
    if (!seen.insert(n).second) fail(n, "is named twice in the design");
  }
}

template <class F>
std::vector<std::string> names_of(const std::vector<F>& factors) {
  std::vector<std::string> names;
  names.reserve(factors.size());
  for (const F& f : factors) names.push_back(f.name);
  return names;
}

void require_range(const RangeFactor& f) {
  require_finite(f.lo, f.name);
  require_finite(f.hi, f.name);
  if (f.lo > f.hi) fail(f.name, "needs lo <= hi", text(f.lo) + " > " + text(f.hi));
}

/// Uniform in 0..bound (inclusive) from the raw draws of `rng`, by rejection: no modulo bias and
/// no dependence on a standard library's distributions.
std::uint64_t uniform_upto(std::mt19937_64& rng, std::uint64_t bound) {
  const std::uint64_t range = bound + 1;  // bound < n <= SIZE_MAX, never wraps to 0 here
  const std::uint64_t limit =
      std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % range;
  std::uint64_t x = rng();
  while (x >= limit) x = rng();
  return x % range;
}

}  // namespace

std::vector<double> linear_levels(double lo, double hi, std::size_t count, const std::string& factor) {
  require_range(RangeFactor{factor, lo, hi});
  if (count == 0) fail(factor, "needs at least one level", "0");
  std::vector<double> levels(count);
  for (std::size_t k = 0; k < count; ++k)
    levels[k] = count == 1 ? lo : lo + (hi - lo) * static_cast<double>(k) / static_cast<double>(count - 1);
  if (count > 1) levels.back() = hi;
  return levels;
}

std::vector<DesignPoint> full_factorial(const std::vector<LevelFactor>& factors) {
  if (factors.empty()) fail("", "a design needs at least one factor");
  require_unique(names_of(factors));
  std::size_t total = 1;
  for (const LevelFactor& f : factors) {
    if (f.levels.empty()) fail(f.name, "needs at least one level", "0");
    for (const double x : f.levels) require_finite(x, f.name);
    total *= f.levels.size();
  }
  std::vector<DesignPoint> points;
  points.reserve(total);
  std::vector<std::size_t> index(factors.size(), 0);
  for (std::size_t p = 0; p < total; ++p) {
    DesignPoint point;
    for (std::size_t k = 0; k < factors.size(); ++k) point[factors[k].name] = factors[k].levels[index[k]];
    points.push_back(std::move(point));
    for (std::size_t k = factors.size(); k-- > 0;) {  // the last factor fastest
      if (++index[k] < factors[k].levels.size()) break;
      index[k] = 0;
    }
  }
  return points;
}

std::array<std::array<int, 7>, 8> plackett_burman8() {
  std::array<std::array<int, 7>, 8> m{};
  for (std::size_t r = 0; r < 7; ++r)
    for (std::size_t j = 0; j < 7; ++j) m[r][j] = kPlackettBurman8Generator[(j + 7 - r) % 7];
  m[7].fill(-1);
  return m;
}

std::vector<std::vector<int>> plackett_burman_matrix(std::size_t n_factors, const std::vector<std::size_t>& columns) {
  if (n_factors == 0) fail("", "a design needs at least one factor");
  if (n_factors > 7) fail("", "a Plackett-Burman design of 8 runs takes at most 7 factors", std::to_string(n_factors));
  std::vector<std::size_t> cols = columns;
  if (cols.empty())
    for (std::size_t k = 0; k < n_factors; ++k) cols.push_back(k);
  if (cols.size() != n_factors)
    fail("columns", fmt::format("must name one column for each of the {} factors", n_factors),
         std::to_string(cols.size()));
  std::set<std::size_t> seen;
  for (const std::size_t c : cols) {
    if (c > 6) fail("columns", "must be columns 0..6 of the 8-run matrix", std::to_string(c));
    if (!seen.insert(c).second) fail("columns", "names a column twice", std::to_string(c));
  }
  const auto m = plackett_burman8();
  std::vector<std::vector<int>> out(8, std::vector<int>(n_factors));
  for (std::size_t r = 0; r < 8; ++r)
    for (std::size_t k = 0; k < n_factors; ++k) out[r][k] = m[r][cols[k]];
  return out;
}

std::vector<DesignPoint> plackett_burman(const std::vector<RangeFactor>& factors,
                                         const std::vector<std::size_t>& columns) {
  require_unique(names_of(factors));
  for (const RangeFactor& f : factors) require_range(f);
  const auto m = plackett_burman_matrix(factors.size(), columns);
  std::vector<DesignPoint> points;
  for (const auto& row : m) {
    DesignPoint p;
    for (std::size_t k = 0; k < factors.size(); ++k) p[factors[k].name] = row[k] > 0 ? factors[k].hi : factors[k].lo;
    points.push_back(std::move(p));
  }
  return points;
}

std::vector<DesignPoint> latin_hypercube(const std::vector<RangeFactor>& factors, std::size_t n, std::uint64_t seed) {
  if (factors.empty()) fail("", "a design needs at least one factor");
  require_unique(names_of(factors));
  for (const RangeFactor& f : factors) require_range(f);
  if (n == 0) fail("samples", "a Latin hypercube needs at least one point", "0");
  std::mt19937_64 rng(seed);
  std::vector<DesignPoint> points(n);
  std::vector<std::size_t> perm(n);
  for (const RangeFactor& f : factors) {
    for (std::size_t k = 0; k < n; ++k) perm[k] = k;
    for (std::size_t i = n - 1; i > 0; --i) std::swap(perm[i], perm[uniform_upto(rng, i)]);
    for (std::size_t k = 0; k < n; ++k) {
      const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
      points[k][f.name] = f.lo + (f.hi - f.lo) * (static_cast<double>(perm[k]) + u) / static_cast<double>(n);
    }
  }
  return points;
}

std::vector<DesignPoint> explicit_points(const std::vector<std::string>& names,
                                         const std::vector<std::vector<double>>& rows) {
  if (names.empty()) fail("", "a design needs at least one factor");
  require_unique(names);
  if (rows.empty()) fail("points", "an explicit design needs at least one point");
  std::vector<DesignPoint> points;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    if (rows[r].size() != names.size())
      fail("points", fmt::format("point {} must give one value for each of the {} factors", r + 1, names.size()),
           std::to_string(rows[r].size()));
    DesignPoint p;
    for (std::size_t k = 0; k < names.size(); ++k) {
      require_finite(rows[r][k], names[k]);
      p[names[k]] = rows[r][k];
    }
    points.push_back(std::move(p));
  }
  return points;
}

}  // namespace fl::sim
