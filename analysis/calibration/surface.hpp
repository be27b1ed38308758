// flowlayer — response surfaces of one KPI over a 2-D parameter plane (e.g. [mu_s, mu_r]):
// GridSurface for full-factorial designs (bilinear interpolation between node means) and
// QuadraticSurface for scattered designs (least-squares full quadratic with exact leave-one-out
// error and prediction standard error). Conventions: doc/calibration.md.
#pragma once

#include <Eigen/Dense>

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

namespace fl::calibration {

/// One simulated KPI value at the parameter point (x, y).
struct Sample {
  double x = 0.0;
  double y = 0.0;
  double value = 0.0;
};

/// An axis-aligned rectangle of the parameter plane.
struct Bounds {
  double x_min = 0.0;
  double x_max = 0.0;
  double y_min = 0.0;
  double y_max = 0.0;
};

/// Values on a full-factorial grid: x levels times y levels (strictly increasing, at least two
/// each, spacing may be uneven). Each node holds the mean of its repetitions; between nodes the
/// surface is the bilinear interpolant of the node means in the cell that contains the point.
class GridSurface {
 public:
  /// Every sample must sit on a node (x and y equal to a level within 1e-9 of that axis' span)
  /// and every node needs at least one sample. Throws std::invalid_argument otherwise, or for
  /// levels that are not strictly increasing, fewer than two levels, or non-finite values.
  GridSurface(std::vector<double> x_levels, std::vector<double> y_levels, std::span<const Sample> samples);

  /// Bilinear interpolation of the node means; exact for f = a + b x + c y + d x y. Throws
  /// std::domain_error for a point outside bounds() (ends included).
  [[nodiscard]] double operator()(double x, double y) const;

  [[nodiscard]] const std::vector<double>& x_levels() const { return x_levels_; }
  [[nodiscard]] const std::vector<double>& y_levels() const { return y_levels_; }
  [[nodiscard]] Bounds bounds() const;

  /// Mean of the repetitions at node (x_levels()[i], y_levels()[j]).
  [[nodiscard]] double node_mean(std::size_t i, std::size_t j) const { return mean_(index(i, j)); }
  /// Number of repetitions at the node.
  [[nodiscard]] std::size_t node_count(std::size_t i, std::size_t j) const { return count_[index(i, j)]; }
  /// Sample standard deviation (n - 1) of the node's repetitions over sqrt(n); absent when n < 2.
  [[nodiscard]] std::optional<double> node_standard_error(std::size_t i, std::size_t j) const;

 private:
  [[nodiscard]] Eigen::Index index(std::size_t i, std::size_t j) const;
  std::vector<double> x_levels_;
  std::vector<double> y_levels_;
  Eigen::VectorXd mean_;  ///< node (i, j) at i * ny + j
  Eigen::VectorXd sd_;
  std::vector<std::size_t> count_;
};

/// Least-squares full quadratic f = c0 + c1 u + c2 v + c3 u^2 + c4 u v + c5 v^2 over scattered
/// samples, with u, v the coordinates scaled to [-1, 1] over the samples' bounding box (for the
/// conditioning; the fitted surface is the same quadratic in x, y). Solved by Householder QR.
class QuadraticSurface {
 public:
  static constexpr Eigen::Index kTerms = 6;

  /// Throws std::invalid_argument for fewer than 6 samples, non-finite values, or a design that
  /// does not determine a quadratic (rank-deficient, e.g. all points on one line or conic).
  explicit QuadraticSurface(std::span<const Sample> samples);

  /// The fitted quadratic at any point (extrapolates outside bounds()).
  [[nodiscard]] double operator()(double x, double y) const;

  /// Bounding box of the samples.
  [[nodiscard]] Bounds bounds() const { return bounds_; }
  [[nodiscard]] std::size_t size() const { return static_cast<std::size_t>(residuals_.size()); }

  /// Residuals y_i - f(x_i) of the fit.
  [[nodiscard]] const Eigen::VectorXd& residuals() const { return residuals_; }
  /// Diagonal h_ii of the hat matrix X (X^T X)^-1 X^T.
  [[nodiscard]] const Eigen::VectorXd& leverages() const { return leverage_; }

  /// Leave-one-out residuals e_i / (1 - h_ii): sample i minus the fit without sample i (exact for
  /// linear least squares). Absent when a sample has h_ii = 1 (the fit without it is undetermined).
  [[nodiscard]] std::optional<Eigen::VectorXd> loo_residuals() const;
  /// Root mean square of loo_residuals(); absent when they are.
  [[nodiscard]] std::optional<double> loo_rms() const;

  /// Residual standard deviation sqrt(RSS / (n - 6)); absent when n = 6.
  [[nodiscard]] std::optional<double> residual_sd() const;
  /// Standard error of the fitted mean at (x, y): residual_sd() * sqrt(phi^T (X^T X)^-1 phi) with
  /// phi the quadratic's terms at the point; absent when residual_sd() is.
  [[nodiscard]] std::optional<double> standard_error(double x, double y) const;

 private:
  [[nodiscard]] Eigen::Matrix<double, kTerms, 1> terms(double x, double y) const;
  Bounds bounds_;
  double cx_ = 0.0, cy_ = 0.0, hx_ = 1.0, hy_ = 1.0;  ///< u = (x - cx) / hx, v = (y - cy) / hy
  Eigen::Matrix<double, kTerms, 1> coef_;
  Eigen::Matrix<double, kTerms, kTerms> r_;  ///< upper-triangular R of X = Q R
  Eigen::VectorXd residuals_;
  Eigen::VectorXd leverage_;
};

}  // namespace fl::calibration
