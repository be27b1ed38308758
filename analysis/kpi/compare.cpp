// flowlayer — comparison table of simulated and measured KPIs (see compare.hpp).
#include "analysis/kpi/compare.hpp"

#include <fmt/format.h>

#include <cmath>

namespace fl::kpi {

namespace {
constexpr const char* kRow = "  {:<34} {:>18}   {:>18}   {:>9}   {:>12}   {}\n";
std::string fmt_num(double v, int prec) { return std::isfinite(v) ? fmt::format("{:.{}g}", v, prec) : "undefined"; }
}  // namespace

std::string format_ci(double mean, std::optional<double> half, int prec, int half_prec) {
  if (!half) return fmt_num(mean, prec);
  return fmt::format("{} ± {}", fmt_num(mean, prec), fmt_num(*half, half_prec));
}

std::string comparison_header(const std::string& file, const MeasuredData& data) {
  return fmt::format("compared with {} ({})\n", file, data.provenance()) +
         fmt::format(kRow, "KPI", "simulated", "measured", "rel. err.", "with the CIs", "agreement");
}

std::string comparison_row(const std::string& label, const MeanCI& sim, const MeasuredKpi& m) {
  const Agreement ag = agreement(sim.mean, sim.half_width, m.mean, m.ci95.value_or(0.0));
  const std::string verdict = m.ci95 ? (ag.agrees ? (ag.used_overlap ? "CI overlap" : "within CI")
                                                  : (ag.used_overlap ? "no CI overlap" : "outside CI"))
                                     : "no measured CI";
  std::string out = fmt::format(kRow, label, format_ci(sim.mean, sim.half_width, 4, 3), format_ci(m.mean, m.ci95, 4, 3),
                                fmt::format("{:.1f} %", 100.0 * ag.relative_error),
                                fmt::format("{:.1f} %", 100.0 * ag.relative_error_ci),
                                verdict + (ag.relative_error < kValidationTolerance ? "; < 5 %" : ""));
  if (m.uncertain)
    out += fmt::format("  {:<34} (the measured entry is marked uncertain: {})\n", "",
                       m.attributes.count("note") ? m.attributes.at("note") : "see the file");
  return out;
}

std::string comparison_missing(const std::string& label, const std::string& why) {
  return fmt::format("  {:<34} {}\n", label, why);
}

}  // namespace fl::kpi
