#include "sim/campaign/pareto_plot.hpp"

#include "analysis/kpi/plot.hpp"
#include "sim/campaign/plot_files.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

namespace fl::sim::campaign {

namespace fs = std::filesystem;
namespace cal = fl::calibration;
using kpi::gp_string;

namespace {

std::string num(double v) { return std::isfinite(v) ? fmt::format("{:.9g}", v) : std::string("NaN"); }

int colour(const cal::Effect& e) {
  if (!e.assigned) return 0x9a9a9a;
  return e.effect >= 0.0 ? 0x1f77b4 : 0xff7f0e;
}

}  // namespace

std::string pareto_script(const Screening& s) {
  if (!s.effects) throw std::invalid_argument("pareto_script: no effects for " + s.case_name + " " + s.kpi);
  const auto& m = *s.effects;
  std::vector<const cal::Effect*> order(m.effects.size());
  std::transform(m.effects.begin(), m.effects.end(), order.begin(), [](const cal::Effect& e) { return &e; });
  std::stable_sort(order.begin(), order.end(),
                   [](const auto* a, const auto* b) { return std::abs(a->effect) > std::abs(b->effect); });
  double total = 0.0;
  for (const auto* e : order) total += std::abs(e->effect);
  const bool lenth = m.method == cal::Significance::Lenth;
  std::string out = fmt::format("set title {} noenhanced\n",
                                gp_string(fmt::format("Main effects on {} ({}): Pareto plot, {}", s.kpi, s.case_name,
                                                      lenth ? "Lenth's PSE" : "pooled t test")));
  std::string bars = "$bars << EOD\n", thr = "$threshold << EOD\n", cum = "$cumulative << EOD\n", tics;
  double running = 0.0;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const auto* e = order[k];
    const double x = static_cast<double>(k + 1);
    running += std::abs(e->effect);
    bars += fmt::format("{} {} {}\n", num(x), num(std::abs(e->effect)), colour(*e));
    thr += fmt::format("{} {}\n{} {}\n", num(x - 0.5), num(e->threshold), num(x + 0.5), num(e->threshold));
    cum += fmt::format("{} {}\n", num(x), num(total > 0.0 ? 100.0 * running / total : 0.0));
    tics += fmt::format("{}{} {}", k ? ", " : "", gp_string(e->name), k + 1);
  }
  out += bars + "EOD\n" + thr + "EOD\n" + cum + "EOD\n";
  out += fmt::format("set xtics ({}) rotate by -30 left noenhanced\n", tics);
  // Headroom over the bars, the lines and the cumulative share (to 100 % of 145) for the key.
  double top = lenth ? m.sme : 0.0;
  for (const auto* e : order) top = std::max({top, std::abs(e->effect), e->threshold});
  out += fmt::format("set xrange [0.4:{}]\nset yrange [0:{}]\nset y2range [0:145]\nset y2tics 0, 20, 100\n",
                     num(static_cast<double>(order.size()) + 0.6),
                     num(top > 0.0 && std::isfinite(top) ? 1.45 * top : 1.0));
  out += fmt::format("set ylabel {} noenhanced\nset y2label 'cumulative share of sum |effect| [%]'\n",
                     gp_string("|main effect| on " + s.kpi));
  out += "set key top right noenhanced\nset style fill solid 0.85 border rgb '#404040'\nset bmargin 7\n";
  std::string plot =
      "plot $bars using 1:2:(0.7):3 with boxes lc rgb variable title '|effect| (blue +, orange -, grey "
      "unassigned column)'";
  plot += fmt::format(
      ", \\\n     $threshold using 1:2 with lines lw 2 lc rgb '#d62728' title {}",
      gp_string(fmt::format("significance threshold, alpha = {} ({})", m.alpha, lenth ? "Lenth ME" : "t test")));
  if (lenth) plot += fmt::format(", \\\n     {} with lines dt 2 lw 1.5 lc rgb '#d62728' title 'Lenth SME'", num(m.sme));
  plot +=
      ", \\\n     $cumulative using 1:2 axes x1y2 with linespoints pt 7 ps 0.8 lc rgb '#303030' title "
      "'cumulative share', \\\n     80 axes x1y2 with lines dt 3 lc rgb '#303030' title '80 %'\n";
  return out + plot;
}

std::vector<fs::path> write_pareto_plots(const std::vector<Screening>& s, const fs::path& out,
                                         const std::vector<kpi::ImageFormat>& formats) {
  std::vector<fs::path> files;
  std::set<std::string> used;
  for (const auto& x : s) {
    if (!x.effects) continue;
    const auto images = render_images(pareto_script(x), out, plot_stem({"pareto", x.case_name, x.kpi}, used), formats);
    files.insert(files.end(), images.begin(), images.end());
  }
  return files;
}

}  // namespace fl::sim::campaign
