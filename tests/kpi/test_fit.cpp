// Least-squares fits (analysis/kpi/fit.hpp) on exact polynomials and piecewise-linear data.
#include "analysis/kpi/fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace fl::kpi {
namespace {

TEST(FitLine, ExactLineIgnoringNaN) {
  std::vector<double> x, z;
  for (int i = 0; i < 20; ++i) {
    x.push_back(i);
    z.push_back(i == 7 ? NAN : 3.0 - 0.5 * i);
  }
  const auto f = fit_line(x, z);
  EXPECT_NEAR(f.slope, -0.5, 1e-12);
  EXPECT_NEAR(f.intercept, 3.0, 1e-12);
  EXPECT_NEAR(f.rmse, 0.0, 1e-12);
}

TEST(FitLine, TooFewPointsThrows) {
  std::vector<double> x{1.0, 2.0}, z{1.0, NAN};
  EXPECT_THROW(fit_line(x, z), std::invalid_argument);
}

TEST(FitPolynomial, RecoversACubicOffCentre) {
  // z = 2 - x + 0.5 x^2 - 0.25 x^3 on x in [10, 12] (conditioning is handled by scaling).
  std::vector<double> x, z;
  for (int i = 0; i <= 50; ++i) {
    const double t = 10.0 + 0.04 * i;
    x.push_back(t);
    z.push_back(2.0 - t + 0.5 * t * t - 0.25 * t * t * t);
  }
  const auto c = fit_polynomial(x, z, 3);
  ASSERT_EQ(c.size(), 4u);
  EXPECT_NEAR(c[0], 2.0, 1e-6);
  EXPECT_NEAR(c[1], -1.0, 1e-6);
  EXPECT_NEAR(c[2], 0.5, 1e-7);
  EXPECT_NEAR(c[3], -0.25, 1e-8);
  EXPECT_NEAR(eval_polynomial(c, 11.0), 2.0 - 11.0 + 60.5 - 332.75, 1e-6);
}

TEST(FitPiecewiseLinear, RecoversKnotsOfAContinuousPiecewiseFunction) {
  // Knots at 0, 1, 2, 3 with values 0, 2, 1, 1: exact for 3 equal segments.
  std::vector<double> x, z;
  for (int i = 0; i <= 300; ++i) {
    const double t = 0.01 * i;
    x.push_back(t);
    z.push_back(t <= 1 ? 2 * t : (t <= 2 ? 2 - (t - 1) : 1.0));
  }
  const auto f = fit_piecewise_linear(x, z, 3);
  ASSERT_EQ(f.knot_z.size(), 4u);
  EXPECT_NEAR(f.knot_z[0], 0.0, 1e-9);
  EXPECT_NEAR(f.knot_z[1], 2.0, 1e-9);
  EXPECT_NEAR(f.knot_z[2], 1.0, 1e-9);
  EXPECT_NEAR(f.knot_z[3], 1.0, 1e-9);
  EXPECT_NEAR(f.slope(0), 2.0, 1e-9);
  EXPECT_NEAR(f(1.5), 1.5, 1e-9);
  EXPECT_NEAR(f.rmse, 0.0, 1e-9);
}

TEST(FitPiecewiseLinear, EmptySegmentThrows) {
  std::vector<double> x{0.0, 0.1, 2.9, 3.0}, z{0, 0, 0, 0};
  EXPECT_THROW(fit_piecewise_linear(x, z, 3), std::invalid_argument);
}

}  // namespace
}  // namespace fl::kpi
