#include "analysis/diagnose/attribution.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace fl::diagnose {

namespace {

std::size_t base_index(const CauseResponse& r) {
  if (r.values.size() != r.at.size())
    throw std::invalid_argument("cause " + r.cause + ": " + std::to_string(r.values.size()) + " values but " +
                                std::to_string(r.at.size()) + " estimates");
  for (std::size_t k = 0; k < r.values.size(); ++k)
    if (r.values[k] == r.base_value) return k;
  throw std::invalid_argument("cause " + r.cause + ": the base value is not among the sampled values");
}

bool in(const std::vector<std::string>& names, const std::string& n) {
  return names.empty() || std::find(names.begin(), names.end(), n) != names.end();
}

/// chi² of the residuals after the change predicted at p, over the names in `use`.
double chi2_at(const std::vector<Residual>& base, const CauseResponse& r, double p,
               const std::vector<std::string>& use) {
  double sum = 0.0;
  for (const Residual& x : base) {
    if (!in(use, x.name)) continue;
    const double z = (x.residual - predicted_change(r, x.name, p).value_or(0.0)) / x.combined_ci;
    sum += z * z;
  }
  return sum;
}

double best_value(const std::vector<Residual>& base, const CauseResponse& r, const std::vector<std::string>& use) {
  const auto [lo, hi] = std::minmax_element(r.values.begin(), r.values.end());
  constexpr int kSteps = 400;
  std::vector<double> candidates = r.values;
  if (!r.discrete)
    for (int k = 0; k <= kSteps; ++k) candidates.push_back(*lo + (*hi - *lo) * k / kSteps);
  double best = r.base_value, best_chi2 = chi2_at(base, r, r.base_value, use);
  for (const double p : candidates) {
    const double c = chi2_at(base, r, p, use);
    if (c < best_chi2) {
      best_chi2 = c;
      best = p;
    }
  }
  return best;
}

void classify(const std::vector<Residual>& base, const CauseResponse& r, Attribution& a) {
  for (const Residual& x : base) {
    const double z = (x.residual - predicted_change(r, x.name, a.estimate).value_or(0.0)) / x.combined_ci;
    a.predicted_z[x.name] = z;
    const bool before = x.flagged(), after = std::abs(z) > 1.0;
    if (before && !after) a.explains.push_back(x.name);
    if (before && after) a.leaves.push_back(x.name);
    if (!before && after) a.breaks.push_back(x.name);
  }
}

}  // namespace

std::optional<double> predicted_change(const CauseResponse& r, const std::string& name, double p) {
  const std::size_t b = base_index(r);
  const auto base_it = r.at[b].find(name);
  if (base_it == r.at[b].end()) return std::nullopt;
  std::vector<std::size_t> order(r.values.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return r.values[i] < r.values[j]; });
  for (std::size_t k = 0; k + 1 < order.size(); ++k) {
    const double x0 = r.values[order[k]], x1 = r.values[order[k + 1]];
    if (p < x0 || p > x1) continue;
    const auto y0 = r.at[order[k]].find(name), y1 = r.at[order[k + 1]].find(name);
    if (y0 == r.at[order[k]].end() || y1 == r.at[order[k + 1]].end()) return std::nullopt;
    const double w = x1 == x0 ? 0.0 : (p - x0) / (x1 - x0);
    return (1.0 - w) * y0->second.mean + w * y1->second.mean - base_it->second.mean;
  }
  if (order.size() == 1 && p == r.values[0]) return 0.0;
  return std::nullopt;
}

std::vector<Attribution> attribute(const std::vector<Residual>& base, const std::vector<CauseResponse>& responses,
                                   const std::vector<std::string>& fit) {
  std::vector<Attribution> out;
  const double before = chi2(base);
  for (const CauseResponse& r : responses) {
    base_index(r);
    Attribution a;
    a.cause = r.cause;
    a.parameter = r.parameter;
    a.base_value = r.base_value;
    a.estimate = best_value(base, r, {});
    a.fit_estimate = best_value(base, r, fit);
    a.chi2_before = before;
    a.chi2_predicted = chi2_at(base, r, a.estimate, {});
    a.score = before > 0.0 ? 1.0 - a.chi2_predicted / before : 0.0;
    classify(base, r, a);
    out.push_back(std::move(a));
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const Attribution& x, const Attribution& y) { return x.score > y.score; });
  return out;
}

std::vector<std::string> indistinguishable(const std::vector<Attribution>& ranking, double dchi2) {
  constexpr double kRemoves = 1e-9;  // a score above rounding: interpolating "no change" is not exact
  std::vector<std::string> out;
  if (ranking.empty() || ranking.front().score <= kRemoves) return out;
  const double top = ranking.front().chi2_predicted;
  for (const Attribution& a : ranking)
    if (a.score > kRemoves && a.chi2_predicted - top <= dchi2) out.push_back(a.cause);
  return out;
}

}  // namespace fl::diagnose
