// sim/campaign: designs of experiments (counts, the Plackett–Burman matrix against the paper's
// Table B.2 and its orthogonality, Latin hypercube strata and determinism, errors).
#include "analysis/io/error.hpp"
#include "sim/campaign/design.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <vector>

namespace fl::sim::test {
namespace {

// ---------------------------------------------------------------------------------------------
// Designs

TEST(Design, FullFactorialCountsAndOrder) {
  const auto pts = full_factorial({{"a", linear_levels(0.05, 0.95, 5)}, {"b", linear_levels(0.001, 0.95, 5)}});
  ASSERT_EQ(pts.size(), 25u);
  std::set<std::pair<double, double>> unique;
  for (const auto& p : pts) unique.insert({p.at("a"), p.at("b")});
  EXPECT_EQ(unique.size(), 25u);
  // The first factor slowest, the last fastest.
  EXPECT_EQ(pts[0].at("a"), 0.05);
  EXPECT_EQ(pts[0].at("b"), 0.001);
  EXPECT_EQ(pts[1].at("a"), 0.05);
  EXPECT_EQ(pts[1].at("b"), 0.001 + (0.95 - 0.001) * 1.0 / 4.0);
  EXPECT_EQ(pts[5].at("a"), 0.05 + (0.95 - 0.05) * 1.0 / 4.0);
  EXPECT_EQ(pts[24].at("a"), 0.95);
  EXPECT_EQ(pts[24].at("b"), 0.95);
  EXPECT_EQ(full_factorial({{"a", {1, 2}}, {"b", {1, 2, 3}}, {"c", {7}}}).size(), 6u);
}

TEST(Design, LinearLevels) {
  const std::vector<double> l = linear_levels(0.05, 0.95, 5), want = {0.05, 0.275, 0.5, 0.725, 0.95};
  ASSERT_EQ(l.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) EXPECT_NEAR(l[k], want[k], 1e-15);
  EXPECT_EQ(l.front(), 0.05);
  EXPECT_EQ(l.back(), 0.95);
  EXPECT_EQ(linear_levels(2.0, 2.0, 1), std::vector<double>{2.0});
  EXPECT_EQ(linear_levels(1.0, 3.0, 1), std::vector<double>{1.0});
}

/// Table B.2 of the paper, typed from it (columns: NaBH4-glass e, mu_r, mu_s, NaBH4-NaBH4 e,
/// mu_r, mu_s; runs 1-8).
const std::vector<std::vector<int>> kTableB2 = {
    {1, 1, 1, -1, 1, -1},  {-1, -1, 1, 1, 1, 1},  {1, -1, -1, -1, 1, 1}, {1, 1, -1, 1, -1, 1},
    {1, -1, 1, 1, -1, -1}, {-1, 1, -1, 1, 1, -1}, {-1, 1, 1, -1, -1, 1}, {-1, -1, -1, -1, -1, -1},
};

TEST(Design, PlackettBurmanIsTableB2) {
  const std::vector<std::size_t> cols(kTableB2Columns.begin(), kTableB2Columns.end());
  EXPECT_EQ(plackett_burman_matrix(6, cols), kTableB2);
}

TEST(Design, PlackettBurmanIsCyclicAndOrthogonal) {
  const auto m = plackett_burman8();
  for (std::size_t j = 0; j < 7; ++j) EXPECT_EQ(m[0][j], kPlackettBurman8Generator[j]);
  for (std::size_t r = 1; r < 7; ++r)
    for (std::size_t j = 0; j < 7; ++j) EXPECT_EQ(m[r][j], m[r - 1][(j + 6) % 7]) << r << "," << j;
  for (std::size_t j = 0; j < 7; ++j) EXPECT_EQ(m[7][j], -1);
  for (std::size_t a = 0; a < 7; ++a) {
    int sum = 0;
    for (std::size_t r = 0; r < 8; ++r) sum += m[r][a];
    EXPECT_EQ(sum, 0) << "column " << a << " is not balanced";
    for (std::size_t b = a + 1; b < 7; ++b) {
      int dot = 0;
      for (std::size_t r = 0; r < 8; ++r) dot += m[r][a] * m[r][b];
      EXPECT_EQ(dot, 0) << "columns " << a << ", " << b;
    }
  }
  // The published matrix itself: balanced and orthogonal.
  for (std::size_t a = 0; a < 6; ++a)
    for (std::size_t b = a; b < 6; ++b) {
      int dot = 0, sum = 0;
      for (std::size_t r = 0; r < 8; ++r) dot += kTableB2[r][a] * kTableB2[r][b], sum += kTableB2[r][a];
      EXPECT_EQ(dot, a == b ? 8 : 0);
      EXPECT_EQ(sum, 0);
    }
}

TEST(Design, PlackettBurmanPoints) {
  const auto pts = plackett_burman({{"e", 0.25, 0.75}, {"mu_r", 0.001, 0.5}});
  ASSERT_EQ(pts.size(), 8u);
  const auto m = plackett_burman8();
  for (std::size_t r = 0; r < 8; ++r) {
    EXPECT_EQ(pts[r].at("e"), m[r][0] > 0 ? 0.75 : 0.25);
    EXPECT_EQ(pts[r].at("mu_r"), m[r][1] > 0 ? 0.5 : 0.001);
  }
}

TEST(Design, LatinHypercubeStrataAndDeterminism) {
  const std::vector<RangeFactor> fs = {{"x", 0.0, 1.0}, {"y", -2.0, 6.0}, {"z", 0.001, 0.95}};
  const std::size_t n = 17;
  const auto a = latin_hypercube(fs, n, 42);
  ASSERT_EQ(a.size(), n);
  for (const RangeFactor& f : fs) {
    std::vector<int> hits(n, 0);
    for (const auto& p : a) {
      const double x = p.at(f.name);
      ASSERT_GE(x, f.lo);
      ASSERT_LT(x, f.hi);
      ++hits[static_cast<std::size_t>(std::floor((x - f.lo) / (f.hi - f.lo) * static_cast<double>(n)))];
    }
    for (std::size_t s = 0; s < n; ++s) EXPECT_EQ(hits[s], 1) << f.name << " stratum " << s;
  }
  EXPECT_EQ(latin_hypercube(fs, n, 42), a);
  EXPECT_NE(latin_hypercube(fs, n, 43), a);
  EXPECT_EQ(latin_hypercube(fs, 1, 5).size(), 1u);
}

TEST(Design, ExplicitPoints) {
  const auto pts = explicit_points({"a", "b"}, {{1.0, 2.0}, {3.0, 4.0}, {5.0, 6.0}});
  ASSERT_EQ(pts.size(), 3u);
  EXPECT_EQ(pts[2].at("a"), 5.0);
  EXPECT_EQ(pts[2].at("b"), 6.0);
}

TEST(Design, ImpossibleDesignsAreInputErrors) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)full_factorial({{"a", {}}}), InputError);
  EXPECT_THROW((void)full_factorial({}), InputError);
  EXPECT_THROW((void)full_factorial({{"a", {1.0, nan}}}), InputError);
  EXPECT_THROW((void)full_factorial({{"a", {1.0}}, {"a", {2.0}}}), InputError);
  EXPECT_THROW((void)linear_levels(0.0, 1.0, 0, "a"), InputError);
  EXPECT_THROW((void)linear_levels(1.0, 0.0, 3, "a"), InputError);
  EXPECT_THROW((void)linear_levels(nan, 1.0, 3, "a"), InputError);
  EXPECT_THROW((void)plackett_burman_matrix(8), InputError);
  EXPECT_NO_THROW((void)plackett_burman_matrix(7));
  EXPECT_THROW((void)plackett_burman_matrix(2, {0, 7}), InputError);
  EXPECT_THROW((void)plackett_burman_matrix(2, {1, 1}), InputError);
  EXPECT_THROW((void)plackett_burman_matrix(2, {1}), InputError);
  EXPECT_THROW((void)plackett_burman({{"a", 1.0, 0.0}}), InputError);
  EXPECT_THROW((void)latin_hypercube({{"a", 0.0, 1.0}}, 0, 1), InputError);
  EXPECT_THROW((void)latin_hypercube({{"a", 0.0, nan}}, 3, 1), InputError);
  EXPECT_THROW((void)explicit_points({"a"}, {{1.0, 2.0}}), InputError);
  EXPECT_THROW((void)explicit_points({"a"}, {{nan}}), InputError);
  try {
    (void)linear_levels(1.0, 0.0, 3, "mu_s");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "mu_s");
    EXPECT_NE(e.value().find('1'), std::string::npos);
  }
}

}  // namespace
}  // namespace fl::sim::test
