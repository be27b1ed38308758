// flowlayer — least-squares fits (see fit.hpp).
#include "analysis/kpi/fit.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fl::kpi {

namespace {
struct Pairs {
  std::vector<double> x, z;
};
Pairs finite_pairs(std::span<const double> x, std::span<const double> z) {
  if (x.size() != z.size()) throw std::invalid_argument("fit: x and z differ in length");
  Pairs p;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (std::isfinite(x[i]) && std::isfinite(z[i])) {
      p.x.push_back(x[i]);
      p.z.push_back(z[i]);
    }
  }
  return p;
}
}  // namespace

LineFit fit_line(std::span<const double> x, std::span<const double> z) {
  const Pairs p = finite_pairs(x, z);
  const auto n = static_cast<double>(p.x.size());
  if (p.x.size() < 2) throw std::invalid_argument("fit_line: fewer than two finite points");
  double mx = 0.0, mz = 0.0;
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    mx += p.x[i];
    mz += p.z[i];
  }
  mx /= n;
  mz /= n;
  double sxx = 0.0, sxz = 0.0;
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    sxx += (p.x[i] - mx) * (p.x[i] - mx);
    sxz += (p.x[i] - mx) * (p.z[i] - mz);
  }
  if (sxx == 0.0) throw std::invalid_argument("fit_line: all x are equal");
  LineFit f;
  f.slope = sxz / sxx;
  f.intercept = mz - f.slope * mx;
  double ss = 0.0;
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    const double r = p.z[i] - (f.intercept + f.slope * p.x[i]);
    ss += r * r;
  }
  f.rmse = std::sqrt(ss / n);
  return f;
}

std::vector<double> fit_polynomial(std::span<const double> x, std::span<const double> z, int order) {
  if (order < 0) throw std::invalid_argument("fit_polynomial: negative order");
  const Pairs p = finite_pairs(x, z);
  const auto m = static_cast<Eigen::Index>(p.x.size());
  const Eigen::Index k = order + 1;
  if (m < k) throw std::invalid_argument("fit_polynomial: too few finite points");
  // Scale x to [-1, 1] for conditioning, then convert the coefficients back.
  const auto [lo, hi] = std::minmax_element(p.x.begin(), p.x.end());
  const double c0 = 0.5 * (*lo + *hi);
  const double s = std::max(0.5 * (*hi - *lo), 1e-300);
  Eigen::MatrixXd A(m, k);
  Eigen::VectorXd b(m);
  for (Eigen::Index i = 0; i < m; ++i) {
    const double t = (p.x[static_cast<std::size_t>(i)] - c0) / s;
    double pw = 1.0;
    for (Eigen::Index j = 0; j < k; ++j) {
      A(i, j) = pw;
      pw *= t;
    }
    b(i) = p.z[static_cast<std::size_t>(i)];
  }
  const Eigen::VectorXd a = A.colPivHouseholderQr().solve(b);
  // sum_j a_j ((x - c0)/s)^j expanded in powers of x.
  std::vector<double> c(static_cast<std::size_t>(k), 0.0);
  std::vector<double> binom(static_cast<std::size_t>(k), 0.0);
  for (Eigen::Index j = 0; j < k; ++j) {
    // ((x - c0)/s)^j = s^-j sum_i C(j,i) x^i (-c0)^(j-i)
    double cji = 1.0;
    for (Eigen::Index i = 0; i <= j; ++i) {
      if (i > 0) cji = cji * static_cast<double>(j - i + 1) / static_cast<double>(i);
      c[static_cast<std::size_t>(i)] +=
          a(j) * cji * std::pow(-c0, static_cast<double>(j - i)) / std::pow(s, static_cast<double>(j));
    }
  }
  return c;
}

double eval_polynomial(std::span<const double> c, double x) {
  double v = 0.0;
  for (std::size_t j = c.size(); j-- > 0;) v = v * x + c[j];
  return v;
}

double PiecewiseLinear::operator()(double x) const {
  if (knot_x.size() < 2) return knot_z.empty() ? NAN : knot_z.front();
  std::size_t k = 0;
  while (k + 2 < knot_x.size() && x > knot_x[k + 1]) ++k;
  const double t = (x - knot_x[k]) / (knot_x[k + 1] - knot_x[k]);
  return knot_z[k] + t * (knot_z[k + 1] - knot_z[k]);
}

double PiecewiseLinear::slope(std::size_t k) const {
  return (knot_z.at(k + 1) - knot_z.at(k)) / (knot_x.at(k + 1) - knot_x.at(k));
}

PiecewiseLinear fit_piecewise_linear(std::span<const double> x, std::span<const double> z, int segments) {
  if (segments < 1) throw std::invalid_argument("fit_piecewise_linear: segments must be >= 1");
  const Pairs p = finite_pairs(x, z);
  if (p.x.size() < 2) throw std::invalid_argument("fit_piecewise_linear: fewer than two finite points");
  const auto [lo, hi] = std::minmax_element(p.x.begin(), p.x.end());
  const double x0 = *lo, x1 = *hi;
  if (!(x1 > x0)) throw std::invalid_argument("fit_piecewise_linear: all x are equal");
  const auto ns = static_cast<std::size_t>(segments);
  const double w = (x1 - x0) / static_cast<double>(segments);
  PiecewiseLinear f;
  for (std::size_t k = 0; k <= ns; ++k) f.knot_x.push_back(x0 + w * static_cast<double>(k));
  f.knot_x.back() = x1;
  // Hat basis: z(x) = sum_k z_k phi_k(x).
  const auto m = static_cast<Eigen::Index>(p.x.size());
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(m, static_cast<Eigen::Index>(ns + 1));
  Eigen::VectorXd b(m);
  std::vector<int> count(ns, 0);
  for (Eigen::Index i = 0; i < m; ++i) {
    const double xi = p.x[static_cast<std::size_t>(i)];
    auto k = static_cast<std::size_t>(std::floor((xi - x0) / w));
    k = std::min(k, ns - 1);
    const double t = (xi - f.knot_x[k]) / (f.knot_x[k + 1] - f.knot_x[k]);
    A(i, static_cast<Eigen::Index>(k)) = 1.0 - t;
    A(i, static_cast<Eigen::Index>(k + 1)) = t;
    b(i) = p.z[static_cast<std::size_t>(i)];
    ++count[k];
  }
  for (std::size_t k = 0; k < ns; ++k) {
    if (count[k] == 0)
      throw std::invalid_argument("fit_piecewise_linear: a segment holds no point; use fewer segments");
  }
  const Eigen::VectorXd zk = A.colPivHouseholderQr().solve(b);
  f.knot_z.assign(zk.data(), zk.data() + zk.size());
  double ss = 0.0;
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    const double r = p.z[i] - f(p.x[i]);
    ss += r * r;
  }
  f.rmse = std::sqrt(ss / static_cast<double>(p.x.size()));
  return f;
}

}  // namespace fl::kpi
