// flowlayer — KPI statistics (see stats.hpp).
#include "analysis/kpi/stats.hpp"

#include <boost/math/distributions/students_t.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

namespace fl::kpi {

double student_t_quantile(double p, double dof) {
  if (!(p > 0.0 && p < 1.0))
    throw std::invalid_argument("student_t_quantile: p must be in (0, 1), got " + std::to_string(p));
  if (!(dof > 0.0) || !std::isfinite(dof)) {
    throw std::invalid_argument("student_t_quantile: degrees of freedom must be > 0, got " + std::to_string(dof));
  }
  const boost::math::students_t dist(dof);
  return boost::math::quantile(dist, p);
}

MeanCI mean_ci(std::span<const double> values, double level) {
  if (values.empty()) throw std::invalid_argument("mean_ci: no values");
  if (!(level > 0.0 && level < 1.0)) throw std::invalid_argument("mean_ci: level must be in (0, 1)");
  MeanCI r;
  r.n = values.size();
  r.level = level;
  double sum = 0.0;
  for (double v : values) {
    if (!std::isfinite(v)) throw std::invalid_argument("mean_ci: non-finite value");
    sum += v;
  }
  const auto n = static_cast<double>(r.n);
  r.mean = sum / n;
  if (r.n < 2) return r;
  double ss = 0.0;
  for (double v : values) ss += (v - r.mean) * (v - r.mean);
  r.sd = std::sqrt(ss / (n - 1.0));
  r.half_width = student_t_quantile(0.5 * (1.0 + level), n - 1.0) * r.sd / std::sqrt(n);
  return r;
}

double relative_error(double simulated, double reference) {
  if (reference == 0.0) throw std::invalid_argument("relative_error: reference value is 0");
  return std::abs(simulated - reference) / std::abs(reference);
}

double relative_error_ci(double sim_mean, double sim_half, double ref_mean, double ref_half) {
  const double s_lo = sim_mean - std::abs(sim_half), s_hi = sim_mean + std::abs(sim_half);
  const double r_lo = ref_mean - std::abs(ref_half), r_hi = ref_mean + std::abs(ref_half);
  if (s_lo > r_hi) return relative_error(s_lo, r_hi);
  if (s_hi < r_lo) return relative_error(s_hi, r_lo);
  return 0.0;
}

bool within_ci(double value, double ref_mean, double ref_half) {
  return value >= ref_mean - std::abs(ref_half) && value <= ref_mean + std::abs(ref_half);
}

bool ci_overlap(double a_mean, double a_half, double b_mean, double b_half) {
  return a_mean - std::abs(a_half) <= b_mean + std::abs(b_half) &&
         b_mean - std::abs(b_half) <= a_mean + std::abs(a_half);
}

Agreement agreement(double sim_mean, std::optional<double> sim_half, double ref_mean, double ref_half) {
  Agreement a;
  a.used_overlap = sim_half.has_value();
  a.agrees = sim_half ? ci_overlap(sim_mean, *sim_half, ref_mean, ref_half) : within_ci(sim_mean, ref_mean, ref_half);
  a.relative_error = relative_error(sim_mean, ref_mean);
  a.relative_error_ci = relative_error_ci(sim_mean, sim_half.value_or(0.0), ref_mean, ref_half);
  return a;
}

}  // namespace fl::kpi
