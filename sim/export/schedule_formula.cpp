#include "sim/export/schedule_formula.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace fl::sim::exporting {

namespace {

std::string num(double x) { return fmt::format("{:.17g}", x); }

/// The ramp from t0 to t1, clamped: 0 before t0, t - t0 inside, t1 - t0 after.
std::string clamped_ramp(const std::string& t, double t0, double t1) {
  return fmt::format("(({0}>{1})*({0}<{2})*({0}-{1})+({0}>={2})*{3})", t, num(t0), num(t1), num(t1 - t0));
}

/// Its integral from 0 (t0 >= 0): (t - t0)^2/2 inside, (t1-t0)^2/2 + (t1-t0)(t - t1) after.
std::string clamped_ramp_integral(const std::string& t, double t0, double t1) {
  const double L = t1 - t0;
  return fmt::format("(({0}>{1})*({0}<{2})*0.5*({0}-{1})*({0}-{1})+({0}>={2})*({3}+{4}*({0}-{2})))", t, num(t0),
                     num(t1), num(0.5 * L * L), num(L));
}

template <class Ramp, class Jump>
std::string assemble(const dem::Schedule& s, const std::string& lead, Ramp ramp, Jump jump) {
  const auto& p = s.points();
  std::string f = lead;
  for (std::size_t k = 0; k + 1 < p.size(); ++k) {
    const auto [t0, v0] = p[k];
    const auto [t1, v1] = p[k + 1];
    if (v1 == v0) continue;
    if (t1 == t0)
      f += fmt::format("+({})*{}", num(v1 - v0), jump(t0));
    else
      f += fmt::format("+({})*{}", num((v1 - v0) / (t1 - t0)), ramp(t0, t1));
  }
  return f;
}

}  // namespace

std::string schedule_value_formula(const dem::Schedule& s, const std::string& t) {
  if (s.points().empty()) return "0";
  return assemble(
      s, "(" + num(s.points().front().second) + ")", [&](double t0, double t1) { return clamped_ramp(t, t0, t1); },
      [&](double t0) { return fmt::format("({}>={})", t, num(t0)); });
}

std::string schedule_integral_formula(const dem::Schedule& s, const std::string& t) {
  if (s.points().empty()) return "0";
  for (const auto& [tk, vk] : s.points())
    if (tk < 0.0) throw std::invalid_argument("schedule time " + num(tk) + " s is before 0");
  return assemble(
      s, "(" + num(s.points().front().second) + ")*" + t,
      [&](double t0, double t1) { return clamped_ramp_integral(t, t0, t1); },
      [&](double t0) { return fmt::format("({0}>={1})*({0}-{1})", t, num(t0)); });
}

}  // namespace fl::sim::exporting
