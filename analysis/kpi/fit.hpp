// flowlayer — least-squares fits used on free surfaces: straight line, polynomial (the cubic of
// the Jenkins granudrum_analysis `polynomial_fit`), and a continuous piecewise-linear fit over the
// whole surface (the paper's future-work suggestion, §2.2, after its ref. [8]).
#pragma once

#include <span>
#include <vector>

namespace fl::kpi {

struct LineFit {
  double intercept = 0.0;
  double slope = 0.0;
  double rmse = 0.0;
};
/// Least squares z = intercept + slope * x over the pairs where both are finite. Throws
/// std::invalid_argument with fewer than two distinct finite x.
LineFit fit_line(std::span<const double> x, std::span<const double> z);

/// Least squares polynomial, coefficients c[0] + c[1] x + ... + c[order] x^order, over finite pairs.
/// Throws std::invalid_argument with fewer than order + 1 finite points.
std::vector<double> fit_polynomial(std::span<const double> x, std::span<const double> z, int order);
double eval_polynomial(std::span<const double> c, double x);

/// Continuous piecewise-linear function through knots (x_k, z_k), x_k increasing.
struct PiecewiseLinear {
  std::vector<double> knot_x;
  std::vector<double> knot_z;
  double rmse = 0.0;
  /// Linear interpolation; outside the knots the end segments are extended.
  [[nodiscard]] double operator()(double x) const;
  /// Slope of segment k (between knots k and k+1).
  [[nodiscard]] double slope(std::size_t k) const;
};
/// Least-squares continuous piecewise-linear fit with `segments` equal-width segments over the
/// finite x range. Throws std::invalid_argument if segments < 1 or a segment holds no point.
PiecewiseLinear fit_piecewise_linear(std::span<const double> x, std::span<const double> z, int segments);

}  // namespace fl::kpi
