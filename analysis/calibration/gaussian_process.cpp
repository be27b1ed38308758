// flowlayer — Gaussian-process regression over a 2-D parameter plane (see gaussian_process.hpp).
#include "analysis/calibration/gaussian_process.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace fl::calibration {

namespace {

constexpr double kJitter = 1e-10;
constexpr double kFlatSignal = 1e-12;

void check_inputs(std::span<const Sample> samples, const Bounds& box) {
  if (samples.empty()) throw std::invalid_argument("GaussianProcess: no samples");
  if (!(box.x_max > box.x_min) || !(box.y_max > box.y_min)) throw std::invalid_argument("GaussianProcess: empty box");
  for (const Sample& s : samples)
    if (!std::isfinite(s.x) || !std::isfinite(s.y) || !std::isfinite(s.value))
      throw std::invalid_argument("GaussianProcess: non-finite sample");
}

/// The trend's terms at (x, y): 1, u, v with u, v the coordinates in box units.
Eigen::Vector3d trend_terms(double x, double y, const Bounds& box) {
  return {1.0, (x - box.x_min) / (box.x_max - box.x_min), (y - box.y_min) / (box.y_max - box.y_min)};
}

/// Least-squares plane c0 + c1 u + c2 v through the samples (column-pivoting QR); the mean
/// alone when fewer than 3 samples or the samples lie on a line.
Eigen::Vector3d trend_of(std::span<const Sample> samples, const Bounds& box) {
  const auto n = static_cast<Eigen::Index>(samples.size());
  Eigen::MatrixXd x(n, 3);
  Eigen::VectorXd y(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Sample& s = samples[static_cast<std::size_t>(i)];
    x.row(i) = trend_terms(s.x, s.y, box).transpose();
    y(i) = s.value;
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(x);
  if (n >= 3 && qr.rank() == 3) return qr.solve(y);
  return {y.mean(), 0.0, 0.0};
}

/// exp(-(dx / lx)^2 / 2 - (dy / ly)^2 / 2) with dx, dy in box units.
double correlation(const Sample& a, double x, double y, const Bounds& box, double lx, double ly) {
  const double dx = (a.x - x) / (box.x_max - box.x_min) / lx;
  const double dy = (a.y - y) / (box.y_max - box.y_min) / ly;
  return std::exp(-0.5 * (dx * dx + dy * dy));
}

/// The correlation matrix C of the samples plus (ratio + jitter) on the diagonal.
Eigen::MatrixXd correlation_matrix(std::span<const Sample> s, const Bounds& box, double lx, double ly, double ratio) {
  const auto n = static_cast<Eigen::Index>(s.size());
  Eigen::MatrixXd c(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j <= i; ++j)
      c(i, j) = c(j, i) = correlation(s[static_cast<std::size_t>(i)], s[static_cast<std::size_t>(j)].x,
                                      s[static_cast<std::size_t>(j)].y, box, lx, ly);
  c.diagonal().array() += ratio + kJitter;
  return c;
}

/// The samples' residuals from the trend.
Eigen::VectorXd centred(std::span<const Sample> s, const Bounds& box, const Eigen::Vector3d& trend) {
  Eigen::VectorXd r(static_cast<Eigen::Index>(s.size()));
  for (std::size_t i = 0; i < s.size(); ++i)
    r(static_cast<Eigen::Index>(i)) = s[i].value - trend.dot(trend_terms(s[i].x, s[i].y, box));
  return r;
}

double log_determinant(const Eigen::LLT<Eigen::MatrixXd>& llt) {
  return 2.0 * llt.matrixLLT().diagonal().array().log().sum();
}

struct Profiled {
  double log_likelihood = -std::numeric_limits<double>::infinity();
  double signal_variance = 0.0;
};

/// The likelihood with sigma_f^2 at its maximum for given length scales and noise ratio.
Profiled profile(std::span<const Sample> s, const Bounds& box, const Eigen::VectorXd& r, double lx, double ly,
                 double ratio) {
  const Eigen::LLT<Eigen::MatrixXd> llt(correlation_matrix(s, box, lx, ly, ratio));
  if (llt.info() != Eigen::Success) return {};
  const auto n = static_cast<double>(s.size());
  const double sf2 = std::max(r.dot(llt.solve(r)) / n, kFlatSignal);
  const double ll = -0.5 * n * std::log(2.0 * std::numbers::pi * sf2) - 0.5 * log_determinant(llt) - 0.5 * n;
  return {ll, sf2};
}

void check_options(const GpFitOptions& o) {
  if (o.lengths.empty() || o.noise_ratios.empty()) throw std::invalid_argument("fit_hyperparameters: empty grid");
  const auto bad = [](double v) { return !(v > 0.0) || !std::isfinite(v); };
  if (std::any_of(o.lengths.begin(), o.lengths.end(), bad) ||
      std::any_of(o.noise_ratios.begin(), o.noise_ratios.end(), bad))
    throw std::invalid_argument("fit_hyperparameters: a length scale or noise ratio is not positive");
}

}  // namespace

GaussianProcess::GaussianProcess(std::span<const Sample> samples, const Bounds& box, const GpHyperparameters& h)
    : samples_(samples.begin(), samples.end()), box_(box), h_(h) {
  check_inputs(samples, box);
  if (!(h.length_x > 0.0) || !(h.length_y > 0.0) || !(h.signal_variance > 0.0) || !(h.noise_variance >= 0.0))
    throw std::invalid_argument("GaussianProcess: hyperparameters must be positive");
  trend_ = trend_of(samples, box);
  const double ratio = h.noise_variance / h.signal_variance;
  llt_.compute(h.signal_variance * correlation_matrix(samples, box, h.length_x, h.length_y, ratio));
  if (llt_.info() != Eigen::Success)
    throw std::invalid_argument("GaussianProcess: kernel matrix not positive definite");
  const Eigen::VectorXd r = centred(samples, box, trend_);
  alpha_ = llt_.solve(r);
  const auto n = static_cast<double>(samples.size());
  log_likelihood_ = -0.5 * r.dot(alpha_) - 0.5 * log_determinant(llt_) - 0.5 * n * std::log(2.0 * std::numbers::pi);
}

Eigen::VectorXd GaussianProcess::kernel_column(double x, double y) const {
  Eigen::VectorXd k(static_cast<Eigen::Index>(samples_.size()));
  for (std::size_t i = 0; i < samples_.size(); ++i)
    k(static_cast<Eigen::Index>(i)) =
        h_.signal_variance * correlation(samples_[i], x, y, box_, h_.length_x, h_.length_y);
  return k;
}

double GaussianProcess::mean(double x, double y) const {
  return trend_.dot(trend_terms(x, y, box_)) + kernel_column(x, y).dot(alpha_);
}

double GaussianProcess::variance(double x, double y) const {
  const Eigen::VectorXd k = kernel_column(x, y);
  return std::max(0.0, h_.signal_variance - k.dot(llt_.solve(k)));
}

GpHyperparameters fit_hyperparameters(std::span<const Sample> samples, const Bounds& box, const GpFitOptions& o) {
  check_inputs(samples, box);
  check_options(o);
  const Eigen::VectorXd r = centred(samples, box, trend_of(samples, box));
  GpHyperparameters best;
  double best_ll = -std::numeric_limits<double>::infinity();
  for (const double lx : o.lengths)
    for (const double ly : o.lengths)
      for (const double ratio : o.noise_ratios) {
        const Profiled p = profile(samples, box, r, lx, ly, ratio);
        if (p.log_likelihood > best_ll) {
          best_ll = p.log_likelihood;
          best = {lx, ly, p.signal_variance, ratio * p.signal_variance};
        }
      }
  if (!std::isfinite(best_ll)) throw std::invalid_argument("fit_hyperparameters: no kernel matrix is factorisable");
  return best;
}

GaussianProcess fit_gaussian_process(std::span<const Sample> samples, const Bounds& box, const GpFitOptions& o) {
  return GaussianProcess(samples, box, fit_hyperparameters(samples, box, o));
}

}  // namespace fl::calibration
