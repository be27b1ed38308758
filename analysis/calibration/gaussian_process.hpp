// flowlayer — Gaussian-process (kriging) regression of one KPI over a 2-D parameter plane:
// squared-exponential kernel with one length scale per axis, a linear trend, Gaussian noise; the
// posterior mean and the predictive variance of the noise-free surface, and the hyperparameters
// by maximum marginal likelihood over a fixed grid (deterministic). Conventions:
// doc/calibration.md, "Adaptive design".
#pragma once

#include "analysis/calibration/surface.hpp"

#include <Eigen/Dense>

#include <span>
#include <vector>

namespace fl::calibration {

/// Hyperparameters. The length scales are in units of the box (the coordinates scaled to [0, 1]);
/// the variances in the KPI's units squared.
struct GpHyperparameters {
  double length_x = 0.3;
  double length_y = 0.3;
  double signal_variance = 1.0;  ///< sigma_f^2: k(p, p) = sigma_f^2
  double noise_variance = 0.0;   ///< sigma_n^2 of one observation (0: interpolation)
};

/// k(p, q) = sigma_f^2 exp(-(dx / l_x)^2 / 2 - (dy / l_y)^2 / 2), dx, dy in box units.
class GaussianProcess {
 public:
  /// Throws std::invalid_argument for no samples, a non-finite value, an empty box or
  /// hyperparameters that are not positive (the noise variance may be 0). A jitter of 1e-10
  /// sigma_f^2 is added to the diagonal so that coincident samples stay factorisable.
  GaussianProcess(std::span<const Sample> samples, const Bounds& box, const GpHyperparameters& h);

  /// Posterior mean of the noise-free surface: t(p) + k(p)^T (K + sigma_n^2 I)^-1 (y - t), with t
  /// the least-squares plane through the samples (their mean for fewer than 3 samples or samples
  /// on a line); the plane is taken as known (its own uncertainty is not in variance()).
  [[nodiscard]] double mean(double x, double y) const;
  /// Posterior variance of the noise-free surface: sigma_f^2 - k(p)^T (K + sigma_n^2 I)^-1 k(p),
  /// at least 0.
  [[nodiscard]] double variance(double x, double y) const;
  /// log p(y - t | hyperparameters): the residuals from the trend.
  [[nodiscard]] double log_marginal_likelihood() const { return log_likelihood_; }

  [[nodiscard]] const GpHyperparameters& hyperparameters() const { return h_; }
  [[nodiscard]] const Bounds& box() const { return box_; }
  [[nodiscard]] const std::vector<Sample>& samples() const { return samples_; }

 private:
  [[nodiscard]] Eigen::VectorXd kernel_column(double x, double y) const;
  std::vector<Sample> samples_;
  Bounds box_;
  GpHyperparameters h_;
  Eigen::Vector3d trend_ = Eigen::Vector3d::Zero();  ///< the plane t: c0 + c1 u + c2 v, u, v in box units
  Eigen::LLT<Eigen::MatrixXd> llt_;
  Eigen::VectorXd alpha_;  ///< (K + sigma_n^2 I)^-1 (y - m)
  double log_likelihood_ = 0.0;
};

/// The grid the hyperparameters are chosen from. Length scales are tried on `lengths` for each
/// axis, the noise as a fraction of the signal variance (noise_ratios: sigma_n^2 / sigma_f^2); for
/// each pair of length scales and each ratio sigma_f^2 is its maximum-likelihood value
/// (y - t)^T C^-1 (y - t) / n, C the kernel matrix over sigma_f^2. The largest likelihood wins,
/// ties to the first in the order lengths x, lengths y, ratios.
struct GpFitOptions {
  std::vector<double> lengths = {0.15, 0.2, 0.3, 0.45, 0.7, 1.0, 1.5};
  std::vector<double> noise_ratios = {1e-4, 1e-3, 1e-2, 3e-2, 0.1};
};

/// The maximum-likelihood hyperparameters on the grid of `options`. Throws as GaussianProcess, and
/// std::invalid_argument for an empty grid or a length or ratio that is not positive. All samples
/// equal: sigma_f^2 is taken as 1e-12 (the surface is that constant).
GpHyperparameters fit_hyperparameters(std::span<const Sample> samples, const Bounds& box,
                                      const GpFitOptions& options = {});

/// GaussianProcess with fit_hyperparameters.
GaussianProcess fit_gaussian_process(std::span<const Sample> samples, const Bounds& box,
                                     const GpFitOptions& options = {});

}  // namespace fl::calibration
