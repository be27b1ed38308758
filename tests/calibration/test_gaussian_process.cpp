// The Gaussian process against analytic cases: with no noise it interpolates its samples and its
// variance vanishes there and grows away from them toward sigma_f^2; one sample gives the closed
// form; the maximum-likelihood length scale of a bowl is longer than that of a wave; bad input
// throws.
#include "analysis/calibration/gaussian_process.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace {

using fl::calibration::Bounds;
using fl::calibration::fit_hyperparameters;
using fl::calibration::GaussianProcess;
using fl::calibration::GpHyperparameters;
using fl::calibration::Sample;

constexpr Bounds kUnit{0.0, 1.0, 0.0, 1.0};

std::vector<Sample> grid(int n, double (*f)(double, double)) {
  std::vector<Sample> s;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x = i / (n - 1.0), y = j / (n - 1.0);
      s.push_back({x, y, f(x, y)});
    }
  return s;
}

double smooth(double x, double y) { return 30.0 + 5.0 * x + 3.0 * y * y; }
double bowl(double x, double y) { return 4.0 * (x - 0.5) * (x - 0.5) + 3.0 * (y - 0.5) * (y - 0.5); }
double wave(double x, double y) { return std::sin(9.0 * x) + std::cos(9.0 * y); }

TEST(GaussianProcess, NoiselessInterpolatesItsSamplesWithZeroVarianceThere) {
  const std::vector<Sample> s = grid(4, smooth);
  const GaussianProcess gp(s, kUnit, {0.4, 0.4, 4.0, 0.0});
  for (const Sample& p : s) {
    EXPECT_NEAR(gp.mean(p.x, p.y), p.value, 1e-5);
    EXPECT_LT(gp.variance(p.x, p.y), 1e-8);
  }
}

TEST(GaussianProcess, VarianceGrowsAwayFromTheDataTowardTheSignalVariance) {
  const std::vector<Sample> s = {{0.2, 0.2, 1.0}, {0.3, 0.25, 2.0}};
  const GaussianProcess gp(s, kUnit, {0.2, 0.2, 2.0, 0.0});
  const double near = gp.variance(0.25, 0.22), mid = gp.variance(0.5, 0.5), far = gp.variance(1.0, 1.0);
  EXPECT_GT(near, 0.0);
  EXPECT_LT(near, mid);
  EXPECT_LT(mid, far);
  // At (1, 1) the nearest sample is 0.7 / 0.2 = 3.5 length scales away in each axis: the
  // correlation exp(-3.5^2) is below 1e-5, so the prior variance 2 is left.
  EXPECT_NEAR(far, 2.0, 1e-4);
  EXPECT_NEAR(gp.mean(1.0, 1.0), 1.5, 1e-4);  // the constant mean (1 + 2) / 2
}

// One sample y0 at p0, kernel s2 rho(p), rho = exp(-d^2 / (2 l^2)): the mean is y0 (the constant
// mean is y0 and the residual 0), the variance s2 - s2 rho^2 / (1 + r) with r = n2 / s2.
TEST(GaussianProcess, OneSampleGivesTheClosedFormVariance) {
  const double s2 = 3.0, n2 = 0.75, l = 0.5;
  const GaussianProcess gp(std::vector<Sample>{{0.5, 0.5, 7.0}}, kUnit, {l, l, s2, n2});
  const double d2 = 0.3 * 0.3 + 0.4 * 0.4;  // to (0.8, 0.9)
  const double rho = std::exp(-d2 / (2.0 * l * l));
  EXPECT_NEAR(gp.mean(0.8, 0.9), 7.0, 1e-12);
  EXPECT_NEAR(gp.variance(0.8, 0.9), s2 - s2 * rho * rho / (1.0 + n2 / s2), 1e-9);
  EXPECT_NEAR(gp.variance(0.5, 0.5), s2 - s2 / (1.0 + n2 / s2), 1e-9);  // noise keeps it above 0
}

TEST(GaussianProcess, BoxScalesTheLengthScales) {
  // The same samples stretched by 10 in x over a box 10 wide give the same surface.
  const std::vector<Sample> a = {{0.1, 0.2, 1.0}, {0.7, 0.4, -1.0}, {0.4, 0.9, 0.5}};
  std::vector<Sample> b = a;
  for (Sample& p : b) p.x *= 10.0;
  const GpHyperparameters h{0.3, 0.3, 1.0, 0.01};
  const GaussianProcess ga(a, kUnit, h), gb(b, Bounds{0.0, 10.0, 0.0, 1.0}, h);
  EXPECT_NEAR(ga.mean(0.55, 0.35), gb.mean(5.5, 0.35), 1e-12);
  EXPECT_NEAR(ga.variance(0.55, 0.35), gb.variance(5.5, 0.35), 1e-12);
}

TEST(GaussianProcess, MaximumLikelihoodLengthIsLongerForABowlThanForAWave) {
  // A bowl (one curvature over the box) against about three half-waves along each axis.
  const GpHyperparameters hs = fit_hyperparameters(grid(9, bowl), kUnit);
  const GpHyperparameters hr = fit_hyperparameters(grid(9, wave), kUnit);
  EXPECT_GT(hs.length_x, hr.length_x);
  EXPECT_GT(hs.length_y, hr.length_y);
  EXPECT_GT(hs.signal_variance, 0.0);
  // Deterministic: the same data give the same choice.
  const GpHyperparameters again = fit_hyperparameters(grid(9, bowl), kUnit);
  EXPECT_EQ(hs.length_x, again.length_x);
  EXPECT_EQ(hs.signal_variance, again.signal_variance);
}

TEST(GaussianProcess, RefusesBadInput) {
  const std::vector<Sample> s = {{0.1, 0.2, 1.0}};
  EXPECT_THROW(GaussianProcess({}, kUnit, {}), std::invalid_argument);
  EXPECT_THROW(GaussianProcess(s, Bounds{0.0, 0.0, 0.0, 1.0}, {}), std::invalid_argument);
  EXPECT_THROW(GaussianProcess(s, kUnit, {0.0, 0.3, 1.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(GaussianProcess(s, kUnit, {0.3, 0.3, 1.0, -1.0}), std::invalid_argument);
  EXPECT_THROW(GaussianProcess(std::vector<Sample>{{0.1, 0.2, NAN}}, kUnit, {}), std::invalid_argument);
  EXPECT_THROW((void)fit_hyperparameters(s, kUnit, {{}, {0.1}}), std::invalid_argument);
  EXPECT_THROW((void)fit_hyperparameters(s, kUnit, {{-0.1}, {0.1}}), std::invalid_argument);
}

}  // namespace
