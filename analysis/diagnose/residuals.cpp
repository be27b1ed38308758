#include "analysis/diagnose/residuals.hpp"

#include <algorithm>
#include <cmath>

namespace fl::diagnose {

double combined_ci(const kpi::MeanCI& a, const kpi::MeanCI& b) {
  return std::hypot(a.half_width.value_or(0.0), b.half_width.value_or(0.0));
}

std::vector<Residual> residuals(const Estimates& measured, const Estimates& simulated,
                                const std::vector<std::string>& order, std::vector<std::string>* unscaled) {
  std::vector<Residual> out;
  for (const std::string& name : order) {
    const auto m = measured.find(name);
    const auto s = simulated.find(name);
    if (m == measured.end() || s == simulated.end()) continue;
    Residual r;
    r.name = name;
    r.measured = m->second;
    r.simulated = s->second;
    r.residual = r.measured.mean - r.simulated.mean;
    r.combined_ci = combined_ci(r.measured, r.simulated);
    if (!(r.combined_ci > 0.0)) {
      if (unscaled != nullptr) unscaled->push_back(name);
      continue;
    }
    r.z = r.residual / r.combined_ci;
    out.push_back(r);
  }
  return out;
}

double chi2(const std::vector<Residual>& r, const std::vector<std::string>& names) {
  double sum = 0.0;
  for (const Residual& x : r)
    if (names.empty() || std::find(names.begin(), names.end(), x.name) != names.end()) sum += x.z * x.z;
  return sum;
}

Estimates estimates(const std::vector<std::map<std::string, double>>& repetitions, std::size_t min_n) {
  std::map<std::string, std::vector<double>> values;
  for (const auto& rep : repetitions)
    for (const auto& [name, v] : rep)
      if (std::isfinite(v)) values[name].push_back(v);
  Estimates out;
  for (const auto& [name, v] : values)
    if (v.size() >= std::max<std::size_t>(min_n, 1)) out[name] = kpi::mean_ci(v);
  return out;
}

PooledSd pooled_sd(const std::vector<const Estimates*>& models) {
  std::map<std::string, std::pair<double, double>> sums;  // Σ (n - 1) s², Σ (n - 1)
  for (const Estimates* m : models)
    for (const auto& [name, e] : *m) {
      if (e.n < 2) continue;
      const double dof = static_cast<double>(e.n - 1);
      sums[name].first += dof * e.sd * e.sd;
      sums[name].second += dof;
    }
  PooledSd out;
  for (const auto& [name, s] : sums) out[name] = {std::sqrt(s.first / s.second), s.second};
  return out;
}

Estimates with_pooled_ci(const Estimates& e, const PooledSd& pooled) {
  Estimates out = e;
  for (auto& [name, x] : out) {
    const auto p = pooled.find(name);
    if (p == pooled.end() || x.n == 0) continue;
    x.half_width = kpi::student_t_quantile(0.975, p->second.dof) * p->second.sd / std::sqrt(static_cast<double>(x.n));
  }
  return out;
}

}  // namespace fl::diagnose
