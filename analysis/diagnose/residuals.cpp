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

}  // namespace fl::diagnose
