// flowlayer — response surfaces over a 2-D parameter plane (see surface.hpp).
#include "analysis/calibration/surface.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace fl::calibration {

namespace {

void check_levels(const std::vector<double>& levels, const char* axis) {
  if (levels.size() < 2) throw std::invalid_argument(std::string("GridSurface: fewer than two ") + axis + " levels");
  for (std::size_t k = 0; k < levels.size(); ++k) {
    if (!std::isfinite(levels[k]))
      throw std::invalid_argument(std::string("GridSurface: non-finite ") + axis + " level");
    if (k > 0 && !(levels[k] > levels[k - 1])) {
      throw std::invalid_argument(std::string("GridSurface: ") + axis + " levels are not strictly increasing");
    }
  }
}

/// Index of the level equal to v within tol; throws when there is none.
std::size_t level_index(const std::vector<double>& levels, double v, double tol, const char* axis) {
  const auto it = std::lower_bound(levels.begin(), levels.end(), v - tol);
  if (it == levels.end() || std::abs(*it - v) > tol) {
    throw std::invalid_argument(std::string("GridSurface: sample ") + axis + " = " + std::to_string(v) +
                                " is not on a grid level");
  }
  return static_cast<std::size_t>(it - levels.begin());
}

/// Index k of the cell [levels[k], levels[k + 1]] holding v (the last cell for v = the last level).
std::size_t cell_index(const std::vector<double>& levels, double v) {
  const auto it = std::upper_bound(levels.begin(), levels.end(), v);
  const auto k = static_cast<std::size_t>(it - levels.begin());
  return std::min(k == 0 ? 0 : k - 1, levels.size() - 2);
}

}  // namespace

GridSurface::GridSurface(std::vector<double> x_levels, std::vector<double> y_levels, std::span<const Sample> samples)
    : x_levels_(std::move(x_levels)), y_levels_(std::move(y_levels)) {
  check_levels(x_levels_, "x");
  check_levels(y_levels_, "y");
  const std::size_t nodes = x_levels_.size() * y_levels_.size();
  const auto n_nodes = static_cast<Eigen::Index>(nodes);
  mean_ = Eigen::VectorXd::Zero(n_nodes);
  sd_ = Eigen::VectorXd::Zero(n_nodes);
  count_.assign(nodes, 0);
  const double tol_x = 1e-9 * (x_levels_.back() - x_levels_.front());
  const double tol_y = 1e-9 * (y_levels_.back() - y_levels_.front());

  // Two passes per node (mean, then squared deviations) for the sample standard deviation.
  std::vector<Eigen::Index> node_of(samples.size());
  for (std::size_t s = 0; s < samples.size(); ++s) {
    const Sample& p = samples[s];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.value)) {
      throw std::invalid_argument("GridSurface: non-finite sample");
    }
    node_of[s] = index(level_index(x_levels_, p.x, tol_x, "x"), level_index(y_levels_, p.y, tol_y, "y"));
    mean_(node_of[s]) += p.value;
    ++count_[static_cast<std::size_t>(node_of[s])];
  }
  for (std::size_t k = 0; k < nodes; ++k) {
    if (count_[k] == 0) {
      throw std::invalid_argument("GridSurface: node (" + std::to_string(x_levels_[k / y_levels_.size()]) + ", " +
                                  std::to_string(y_levels_[k % y_levels_.size()]) + ") has no sample");
    }
    mean_(static_cast<Eigen::Index>(k)) /= static_cast<double>(count_[k]);
  }
  for (std::size_t s = 0; s < samples.size(); ++s) {
    const double d = samples[s].value - mean_(node_of[s]);
    sd_(node_of[s]) += d * d;
  }
  for (std::size_t k = 0; k < nodes; ++k) {
    const auto e = static_cast<Eigen::Index>(k);
    sd_(e) = count_[k] > 1 ? std::sqrt(sd_(e) / static_cast<double>(count_[k] - 1)) : 0.0;
  }
}

Eigen::Index GridSurface::index(std::size_t i, std::size_t j) const {
  if (i >= x_levels_.size() || j >= y_levels_.size()) throw std::out_of_range("GridSurface: node index out of range");
  return static_cast<Eigen::Index>(i * y_levels_.size() + j);
}

Bounds GridSurface::bounds() const {
  return {x_levels_.front(), x_levels_.back(), y_levels_.front(), y_levels_.back()};
}

std::optional<double> GridSurface::node_standard_error(std::size_t i, std::size_t j) const {
  const std::size_t n = node_count(i, j);
  if (n < 2) return std::nullopt;
  return sd_(index(i, j)) / std::sqrt(static_cast<double>(n));
}

double GridSurface::operator()(double x, double y) const {
  if (!(x >= x_levels_.front() && x <= x_levels_.back() && y >= y_levels_.front() && y <= y_levels_.back())) {
    throw std::domain_error("GridSurface: point (" + std::to_string(x) + ", " + std::to_string(y) +
                            ") outside the grid");
  }
  const std::size_t i = cell_index(x_levels_, x);
  const std::size_t j = cell_index(y_levels_, y);
  const double tx = (x - x_levels_[i]) / (x_levels_[i + 1] - x_levels_[i]);
  const double ty = (y - y_levels_[j]) / (y_levels_[j + 1] - y_levels_[j]);
  const double f00 = node_mean(i, j), f10 = node_mean(i + 1, j);
  const double f01 = node_mean(i, j + 1), f11 = node_mean(i + 1, j + 1);
  return (1.0 - tx) * ((1.0 - ty) * f00 + ty * f01) + tx * ((1.0 - ty) * f10 + ty * f11);
}

QuadraticSurface::QuadraticSurface(std::span<const Sample> samples) {
  const auto n = static_cast<Eigen::Index>(samples.size());
  if (n < kTerms) throw std::invalid_argument("QuadraticSurface: a quadratic needs at least 6 samples");
  bounds_ = {samples[0].x, samples[0].x, samples[0].y, samples[0].y};
  for (const Sample& p : samples) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.value)) {
      throw std::invalid_argument("QuadraticSurface: non-finite sample");
    }
    bounds_.x_min = std::min(bounds_.x_min, p.x);
    bounds_.x_max = std::max(bounds_.x_max, p.x);
    bounds_.y_min = std::min(bounds_.y_min, p.y);
    bounds_.y_max = std::max(bounds_.y_max, p.y);
  }
  if (!(bounds_.x_max > bounds_.x_min) || !(bounds_.y_max > bounds_.y_min)) {
    throw std::invalid_argument("QuadraticSurface: the samples span no area");
  }
  cx_ = 0.5 * (bounds_.x_min + bounds_.x_max);
  cy_ = 0.5 * (bounds_.y_min + bounds_.y_max);
  hx_ = 0.5 * (bounds_.x_max - bounds_.x_min);
  hy_ = 0.5 * (bounds_.y_max - bounds_.y_min);

  Eigen::MatrixXd design(n, kTerms);
  Eigen::VectorXd values(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Sample& p = samples[static_cast<std::size_t>(i)];
    design.row(i) = terms(p.x, p.y).transpose();
    values(i) = p.value;
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> pivoted(design);
  if (pivoted.rank() < kTerms) {
    throw std::invalid_argument("QuadraticSurface: the design does not determine a quadratic (rank " +
                                std::to_string(pivoted.rank()) + " < 6)");
  }
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(design);
  r_ = qr.matrixQR().topRows(kTerms).triangularView<Eigen::Upper>();
  const Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(n, kTerms);  // thin Q
  coef_ = r_.triangularView<Eigen::Upper>().solve(q.transpose() * values);
  residuals_ = values - design * coef_;
  leverage_ = q.rowwise().squaredNorm();
}

Eigen::Matrix<double, QuadraticSurface::kTerms, 1> QuadraticSurface::terms(double x, double y) const {
  const double u = (x - cx_) / hx_;
  const double v = (y - cy_) / hy_;
  Eigen::Matrix<double, kTerms, 1> phi;
  phi << 1.0, u, v, u * u, u * v, v * v;
  return phi;
}

double QuadraticSurface::operator()(double x, double y) const { return terms(x, y).dot(coef_); }

std::optional<Eigen::VectorXd> QuadraticSurface::loo_residuals() const {
  // h_ii = 1 up to rounding: the sample alone fixes a direction of the fit.
  constexpr double kUnitLeverage = 1e-10;
  Eigen::VectorXd loo(residuals_.size());
  for (Eigen::Index i = 0; i < residuals_.size(); ++i) {
    const double one_minus_h = 1.0 - leverage_(i);
    if (one_minus_h < kUnitLeverage) return std::nullopt;
    loo(i) = residuals_(i) / one_minus_h;
  }
  return loo;
}

std::optional<double> QuadraticSurface::loo_rms() const {
  const auto loo = loo_residuals();
  if (!loo) return std::nullopt;
  return std::sqrt(loo->squaredNorm() / static_cast<double>(loo->size()));
}

std::optional<double> QuadraticSurface::residual_sd() const {
  const Eigen::Index dof = residuals_.size() - kTerms;
  if (dof <= 0) return std::nullopt;
  return std::sqrt(residuals_.squaredNorm() / static_cast<double>(dof));
}

std::optional<double> QuadraticSurface::standard_error(double x, double y) const {
  const auto s = residual_sd();
  if (!s) return std::nullopt;
  // phi^T (X^T X)^-1 phi = phi^T R^-1 R^-T phi = |R^-T phi|^2.
  const Eigen::Matrix<double, kTerms, 1> w = r_.transpose().triangularView<Eigen::Lower>().solve(terms(x, y));
  return *s * w.norm();
}

}  // namespace fl::calibration
