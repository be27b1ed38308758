// Response surfaces against analytic functions: a bilinear function is reproduced by GridSurface
// anywhere, a quadratic by QuadraticSurface; node means and standard errors by hand; the exact
// leave-one-out residuals against refits without each point and the prediction standard error
// against s^2 phi^T (X^T X)^-1 phi, both computed here with plain normal equations.
#include "analysis/calibration/surface.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

namespace {

using fl::calibration::GridSurface;
using fl::calibration::QuadraticSurface;
using fl::calibration::Sample;

double bilinear(double x, double y) { return 1.5 - 2.0 * x + 0.75 * y + 0.4 * x * y; }
double quadratic(double x, double y) { return 2.0 - x + 3.0 * y + 0.5 * x * x - 1.2 * x * y + 0.8 * y * y; }

std::vector<Sample> grid_samples(const std::vector<double>& xs, const std::vector<double>& ys,
                                 double (*f)(double, double)) {
  std::vector<Sample> s;
  for (double x : xs) {
    for (double y : ys) s.push_back({x, y, f(x, y)});
  }
  return s;
}

/// Scattered design points in [0.2, 0.9] x [0.05, 0.5] (a fixed pseudo-random draw).
std::vector<Sample> scattered(int n, double (*f)(double, double), double noise) {
  std::mt19937 gen(12345);
  std::uniform_real_distribution<double> ux(0.2, 0.9), uy(0.05, 0.5), un(-1.0, 1.0);
  std::vector<Sample> s;
  for (int k = 0; k < n; ++k) {
    const double x = ux(gen), y = uy(gen);
    s.push_back({x, y, f(x, y) + noise * un(gen)});
  }
  return s;
}

/// Row of raw (unscaled) quadratic terms, as the test's own least squares uses them.
Eigen::Matrix<double, 6, 1> raw_terms(double x, double y) {
  Eigen::Matrix<double, 6, 1> phi;
  phi << 1.0, x, y, x * x, x * y, y * y;
  return phi;
}

/// Ordinary least squares by the normal equations, skipping sample `skip` (-1: none).
Eigen::Matrix<double, 6, 1> normal_equations_fit(const std::vector<Sample>& s, int skip) {
  Eigen::Matrix<double, 6, 6> xtx = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> xty = Eigen::Matrix<double, 6, 1>::Zero();
  for (int k = 0; k < static_cast<int>(s.size()); ++k) {
    if (k == skip) continue;
    const auto phi = raw_terms(s[static_cast<std::size_t>(k)].x, s[static_cast<std::size_t>(k)].y);
    xtx += phi * phi.transpose();
    xty += phi * s[static_cast<std::size_t>(k)].value;
  }
  return xtx.ldlt().solve(xty);
}

TEST(GridSurface, ReproducesABilinearFunctionAnywhereOnAnUnevenGrid) {
  const std::vector<double> xs{0.0, 0.3, 1.1, 2.0};
  const std::vector<double> ys{-1.0, 0.5, 0.7, 3.0};
  const auto samples = grid_samples(xs, ys, bilinear);
  const GridSurface g(xs, ys, samples);
  for (double x : {0.0, 0.1, 0.3, 0.77, 1.1, 1.999, 2.0}) {
    for (double y : {-1.0, -0.2, 0.5, 0.6, 2.2, 3.0}) EXPECT_NEAR(g(x, y), bilinear(x, y), 1e-13) << x << " " << y;
  }
  const auto b = g.bounds();
  EXPECT_EQ(b.x_min, 0.0);
  EXPECT_EQ(b.x_max, 2.0);
  EXPECT_EQ(b.y_min, -1.0);
  EXPECT_EQ(b.y_max, 3.0);
  EXPECT_THROW((void)g(2.0001, 0.0), std::domain_error);
  EXPECT_THROW((void)g(0.5, -1.5), std::domain_error);
}

TEST(GridSurface, InterpolatesBilinearlyNotQuadratically) {
  // f = x^2 on levels {0, 1}: the bilinear interpolant at x = 0.5 is 0.5, not 0.25.
  const std::vector<Sample> s{{0.0, 0.0, 0.0}, {1.0, 0.0, 1.0}, {0.0, 1.0, 0.0}, {1.0, 1.0, 1.0}};
  const GridSurface g({0.0, 1.0}, {0.0, 1.0}, s);
  EXPECT_DOUBLE_EQ(g(0.5, 0.3), 0.5);
}

TEST(GridSurface, NodeMeanAndStandardErrorOfRepetitions) {
  // Node (0, 0) has repetitions {1, 2, 4}: mean 7/3, sd sqrt(((4/3)^2 + (1/3)^2 + (5/3)^2) / 2)
  // = sqrt(7/3), standard error sqrt(7/3) / sqrt(3) = sqrt(7) / 3. The other nodes have one value.
  const std::vector<Sample> s{{0.0, 0.0, 1.0}, {0.0, 0.0, 2.0}, {0.0, 0.0, 4.0},
                              {1.0, 0.0, 5.0}, {0.0, 2.0, 6.0}, {1.0, 2.0, 7.0}};
  const GridSurface g({0.0, 1.0}, {0.0, 2.0}, s);
  EXPECT_EQ(g.node_count(0, 0), 3u);
  EXPECT_EQ(g.node_count(1, 1), 1u);
  EXPECT_DOUBLE_EQ(g.node_mean(0, 0), 7.0 / 3.0);
  ASSERT_TRUE(g.node_standard_error(0, 0).has_value());
  EXPECT_NEAR(*g.node_standard_error(0, 0), std::sqrt(7.0) / 3.0, 1e-15);
  EXPECT_FALSE(g.node_standard_error(1, 0).has_value());
  EXPECT_DOUBLE_EQ(g(0.0, 0.0), 7.0 / 3.0);
  // Centre: the mean of the four node means.
  EXPECT_DOUBLE_EQ(g(0.5, 1.0), (7.0 / 3.0 + 5.0 + 6.0 + 7.0) / 4.0);
}

TEST(GridSurface, RejectsOffGridSamplesMissingNodesAndBadLevels) {
  const std::vector<Sample> off{{0.0, 0.0, 1.0}, {1.0, 0.0, 1.0}, {0.0, 1.0, 1.0}, {1.0, 1.0, 1.0}, {0.5, 1.0, 1.0}};
  EXPECT_THROW(GridSurface({0.0, 1.0}, {0.0, 1.0}, off), std::invalid_argument);
  const std::vector<Sample> missing{{0.0, 0.0, 1.0}, {1.0, 0.0, 1.0}, {0.0, 1.0, 1.0}};
  EXPECT_THROW(GridSurface({0.0, 1.0}, {0.0, 1.0}, missing), std::invalid_argument);
  const std::vector<Sample> full{{0.0, 0.0, 1.0}, {1.0, 0.0, 1.0}, {0.0, 1.0, 1.0}, {1.0, 1.0, 1.0}};
  EXPECT_THROW(GridSurface({1.0, 0.0}, {0.0, 1.0}, full), std::invalid_argument);
  EXPECT_THROW(GridSurface({0.0}, {0.0, 1.0}, full), std::invalid_argument);
}

TEST(QuadraticSurface, ReproducesAQuadraticExactlyWithZeroLooError) {
  const auto s = scattered(15, quadratic, 0.0);
  const QuadraticSurface q(s);
  EXPECT_EQ(q.size(), 15u);
  for (double x : {0.2, 0.43, 0.9, 1.5, -0.3}) {  // inside and outside the design's box
    for (double y : {0.05, 0.31, 0.5, -0.4, 1.0}) EXPECT_NEAR(q(x, y), quadratic(x, y), 1e-11) << x << " " << y;
  }
  ASSERT_TRUE(q.loo_rms().has_value());
  EXPECT_LT(*q.loo_rms(), 1e-12);
  ASSERT_TRUE(q.residual_sd().has_value());
  EXPECT_LT(*q.residual_sd(), 1e-12);
  // Leverages: trace of the hat matrix = number of terms.
  EXPECT_NEAR(q.leverages().sum(), 6.0, 1e-12);
}

TEST(QuadraticSurface, LooResidualsMatchRefitsWithoutEachPoint) {
  const auto s = scattered(20, quadratic, 0.05);
  const QuadraticSurface q(s);
  const auto loo = q.loo_residuals();
  ASSERT_TRUE(loo.has_value());
  double sum_sq = 0.0;
  for (int i = 0; i < static_cast<int>(s.size()); ++i) {
    const auto& p = s[static_cast<std::size_t>(i)];
    const double brute = p.value - raw_terms(p.x, p.y).dot(normal_equations_fit(s, i));
    EXPECT_NEAR((*loo)(i), brute, 1e-9) << i;
    sum_sq += brute * brute;
  }
  const double brute_rms = std::sqrt(sum_sq / static_cast<double>(s.size()));
  ASSERT_TRUE(q.loo_rms().has_value());
  EXPECT_NEAR(*q.loo_rms(), brute_rms, 1e-10);
  EXPECT_GT(brute_rms, 0.01);  // the noise is visible: this is not the exact case again
}

TEST(QuadraticSurface, StandardErrorIsResidualSdTimesQuadraticFormOfTheInverseGram) {
  const auto s = scattered(20, quadratic, 0.05);
  const QuadraticSurface q(s);
  const auto coef = normal_equations_fit(s, -1);
  Eigen::Matrix<double, 6, 6> xtx = Eigen::Matrix<double, 6, 6>::Zero();
  double rss = 0.0;
  for (const auto& p : s) {
    const auto phi = raw_terms(p.x, p.y);
    xtx += phi * phi.transpose();
    const double r = p.value - phi.dot(coef);
    rss += r * r;
  }
  const double s2 = rss / (20.0 - 6.0);
  ASSERT_TRUE(q.residual_sd().has_value());
  EXPECT_NEAR(*q.residual_sd(), std::sqrt(s2), 1e-12);
  const Eigen::Matrix<double, 6, 6> inv = xtx.inverse();
  for (double x : {0.25, 0.5, 0.85}) {
    for (double y : {0.1, 0.3, 0.45}) {
      const auto phi = raw_terms(x, y);
      const double expected = std::sqrt(s2 * phi.dot(inv * phi));
      const auto se = q.standard_error(x, y);
      ASSERT_TRUE(se.has_value());
      EXPECT_NEAR(*se, expected, 1e-9 * expected) << x << " " << y;
      EXPECT_NEAR(q(x, y), phi.dot(coef), 1e-10);
    }
  }
}

TEST(QuadraticSurface, SixPointsInterpolateAndLeaveNoLooOrSd) {
  const auto s = scattered(6, quadratic, 0.0);
  const QuadraticSurface q(s);
  for (const auto& p : s) EXPECT_NEAR(q(p.x, p.y), p.value, 1e-11);
  EXPECT_FALSE(q.loo_rms().has_value());  // every h_ii = 1
  EXPECT_FALSE(q.residual_sd().has_value());
  EXPECT_FALSE(q.standard_error(0.5, 0.2).has_value());
}

TEST(QuadraticSurface, RejectsDesignsThatDoNotDetermineAQuadratic) {
  std::vector<Sample> line;
  for (int k = 0; k < 10; ++k) line.push_back({0.1 * k, 0.2 * k + 0.05 * (k % 2), 1.0});  // two parallel lines
  EXPECT_THROW(QuadraticSurface{line}, std::invalid_argument);
  EXPECT_THROW(QuadraticSurface{scattered(5, quadratic, 0.0)}, std::invalid_argument);
}

}  // namespace
