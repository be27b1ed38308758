#include "analysis/calibration/main_effects.hpp"

#include <boost/math/distributions/students_t.hpp>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <numeric>
#include <stdexcept>
#include <utility>

namespace fl::calibration {

namespace {

double median(std::vector<double> v) {
  const std::size_t n = v.size();
  std::sort(v.begin(), v.end());
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double t_quantile(double p, double dof) { return boost::math::quantile(boost::math::students_t(dof), p); }

double two_sided_p(double t, double dof) {
  if (!std::isfinite(t)) return 0.0;
  return 2.0 * boost::math::cdf(boost::math::complement(boost::math::students_t(dof), std::abs(t)));
}

void check(std::span<const Contrast> contrasts, std::span<const std::vector<double>> responses) {
  for (const auto& c : contrasts) {
    if (c.signs.size() != responses.size())
      throw std::invalid_argument("main_effects: contrast " + c.name + " has a sign per run of another design");
    if (std::any_of(c.signs.begin(), c.signs.end(), [](int s) { return s != 1 && s != -1; }))
      throw std::invalid_argument("main_effects: contrast " + c.name + " has a sign not +-1");
  }
  for (const auto& r : responses)
    for (const double v : r)
      if (!std::isfinite(v)) throw std::invalid_argument("main_effects: a response is not finite");
}

Effect effect_of(const Contrast& c, std::span<const std::vector<double>> responses) {
  Effect e;
  e.name = c.name;
  e.assigned = c.assigned;
  double sum_plus = 0.0, sum_minus = 0.0;
  for (std::size_t r = 0; r < responses.size(); ++r)
    for (const double v : responses[r]) {
      (c.signs[r] > 0 ? sum_plus : sum_minus) += v;
      ++(c.signs[r] > 0 ? e.n_plus : e.n_minus);
    }
  if (e.n_plus == 0 || e.n_minus == 0)
    throw std::invalid_argument("main_effects: contrast " + c.name + " has no observation at one of its levels");
  e.effect = sum_plus / static_cast<double>(e.n_plus) - sum_minus / static_cast<double>(e.n_minus);
  return e;
}

/// Sum of squares about the run means and its degrees of freedom, sum (n_r - 1).
std::pair<double, double> pure_error(std::span<const std::vector<double>> responses) {
  double ss = 0.0, dof = 0.0;
  for (const auto& r : responses) {
    if (r.size() < 2) continue;
    const double mean = std::accumulate(r.begin(), r.end(), 0.0) / static_cast<double>(r.size());
    ss += std::accumulate(r.begin(), r.end(), 0.0, [&](double a, double v) { return a + (v - mean) * (v - mean); });
    dof += static_cast<double>(r.size() - 1);
  }
  return {ss, dof};
}

void judge(Effect& e, double se, double dof, double alpha) {
  e.se = se;
  e.t = se > 0.0 ? e.effect / se : (e.effect == 0.0 ? 0.0 : std::copysign(INFINITY, e.effect));
  e.p = e.effect == 0.0 && se == 0.0 ? 1.0 : two_sided_p(e.t, dof);
  e.threshold = t_quantile(1.0 - alpha / 2.0, dof) * se;
  e.significant = std::abs(e.effect) > e.threshold;
}

}  // namespace

LenthPse lenth_pse(std::span<const double> contrasts, double alpha) {
  if (contrasts.size() < 2) throw std::invalid_argument("lenth_pse: needs two contrasts or more");
  std::vector<double> a;
  for (const double c : contrasts) {
    if (!std::isfinite(c)) throw std::invalid_argument("lenth_pse: a contrast is not finite");
    a.push_back(std::abs(c));
  }
  LenthPse l;
  l.s0 = 1.5 * median(a);
  std::vector<double> inactive;
  std::copy_if(a.begin(), a.end(), std::back_inserter(inactive), [&](double v) { return v < 2.5 * l.s0; });
  l.pse = inactive.empty() ? 0.0 : 1.5 * median(inactive);
  const auto m = static_cast<double>(a.size());
  l.dof = m / 3.0;
  l.me = t_quantile(1.0 - alpha / 2.0, l.dof) * l.pse;
  l.sme = t_quantile((1.0 + std::pow(1.0 - alpha, 1.0 / m)) / 2.0, l.dof) * l.pse;
  return l;
}

MainEffects main_effects(std::span<const Contrast> contrasts, std::span<const std::vector<double>> responses,
                         double alpha) {
  check(contrasts, responses);
  MainEffects out;
  out.alpha = alpha;
  for (const auto& r : responses) out.observations += r.size();
  for (const auto& c : contrasts) out.effects.push_back(effect_of(c, responses));
  const auto [ss, dof] = pure_error(responses);
  if (dof > 0.0) {
    out.method = Significance::PooledT;
    out.dof = dof;
    out.sd = std::sqrt(ss / dof);
    for (auto& e : out.effects)
      judge(e, out.sd * std::sqrt(1.0 / static_cast<double>(e.n_plus) + 1.0 / static_cast<double>(e.n_minus)), dof,
            alpha);
    return out;
  }
  std::vector<double> values(out.effects.size());
  std::transform(out.effects.begin(), out.effects.end(), values.begin(), [](const Effect& e) { return e.effect; });
  const LenthPse l = lenth_pse(values, alpha);
  out.method = Significance::Lenth;
  out.dof = l.dof;
  out.sd = l.pse;
  out.sme = l.sme;
  for (auto& e : out.effects) judge(e, l.pse, l.dof, alpha);
  return out;
}

}  // namespace fl::calibration
