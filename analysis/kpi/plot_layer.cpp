// flowlayer — `plot layer`: h(t) and I(t) per velocity interval (see plot.hpp, doc/plots.md), as
// one curve per interval (up to 8 intervals) or as heat maps over time x interval; both panels
// share one x range and one plot area.
#include "analysis/io/error.hpp"
#include "analysis/kpi/csv_table.hpp"
#include "analysis/kpi/plot.hpp"
#include "analysis/kpi/plot_text.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

namespace fl::kpi {

namespace fs = std::filesystem;

namespace {

using detail::num;

constexpr std::size_t kMaxLines = 8;  // the shared style's line colours

bool same(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max({1.0, std::abs(a), std::abs(b)}); }

struct Series {
  double vmin, vmax;
  std::vector<std::array<double, 3>> rows;  // t, h, I
};

struct LayerData {
  std::vector<Series> series;  // sorted by (vmin, vmax), rows by time
  double imin = INFINITY, imax = -INFINITY, tmin = INFINITY, tmax = -INFINITY;
};

void check_row(const CsvTable& t, std::size_t r, std::size_t ch, std::size_t ci, std::size_t cr) {
  const std::string& regime = t.rows[r][cr];
  const std::optional<double> h = t.optional_number(r, ch), in = t.optional_number(r, ci);
  if (regime != "undefined" && (!h || !in)) {
    throw InputError(t.path, t.row_line[r], !h ? "h" : "I", "is empty but the regime is '" + regime + "'");
  }
  if (h && *h < 0.0) throw InputError(t.path, t.row_line[r], "h", "must be >= 0", t.rows[r][ch]);
  if (in && !(*in > 0.0) && regime != "undefined") {
    throw InputError(t.path, t.row_line[r], "I", "must be > 0 (log scale)", t.rows[r][ci]);
  }
}

LayerData read_layer(const fs::path& csv, const PlotOptions& o) {
  const CsvTable t = read_csv_table(csv);
  const std::size_t ct = t.column("time"), c0 = t.column("vmin"), c1 = t.column("vmax"), ch = t.column("h"),
                    ci = t.column("I"), cr = t.column("regime");
  LayerData d;
  std::map<std::pair<std::string, std::string>, std::size_t> index;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const double time = t.number(r, ct), vmin = t.number(r, c0), vmax = t.number(r, c1);
    check_row(t, r, ch, ci, cr);
    if (!o.intervals.empty()) {
      const bool wanted = std::any_of(o.intervals.begin(), o.intervals.end(),
                                      [&](const auto& iv) { return same(iv.first, vmin) && same(iv.second, vmax); });
      if (!wanted) continue;
    }
    const auto key = std::make_pair(t.rows[r][c0], t.rows[r][c1]);
    auto it = index.find(key);
    if (it == index.end()) {
      it = index.emplace(key, d.series.size()).first;
      d.series.push_back(Series{vmin, vmax, {}});
    }
    const std::optional<double> h = t.optional_number(r, ch), in = t.optional_number(r, ci);
    const double iv = in && *in > 0.0 ? *in : NAN;
    if (std::isfinite(iv)) {
      d.imin = std::min(d.imin, iv);
      d.imax = std::max(d.imax, iv);
    }
    d.tmin = std::min(d.tmin, time);
    d.tmax = std::max(d.tmax, time);
    d.series[it->second].rows.push_back({time, h ? *h : NAN, iv});
  }
  if (d.series.empty()) {
    throw InputError(t.path, 0, o.intervals.empty() ? "" : "--intervals",
                     o.intervals.empty() ? "no data rows" : "none of the requested intervals is in the file");
  }
  std::sort(d.series.begin(), d.series.end(),
            [](const Series& a, const Series& b) { return a.vmin != b.vmin ? a.vmin < b.vmin : a.vmax < b.vmax; });
  for (auto& s : d.series)
    std::stable_sort(s.rows.begin(), s.rows.end(), [](const auto& a, const auto& b) { return a[0] < b[0]; });
  return d;
}

std::string label(const Series& s) { return num(s.vmin) + "-" + num(s.vmax); }

/// The I axis (or colour) range: the regime bounds a decade beyond, and the data.
std::pair<double, double> i_range(const LayerData& d, const PlotOptions& o) {
  const double lo = std::min(o.quasi_static_below / 10.0, std::isfinite(d.imin) ? d.imin / 2.0 : INFINITY);
  const double hi = std::max(o.gaseous_above * 10.0, std::isfinite(d.imax) ? d.imax * 2.0 : -INFINITY);
  return {lo, hi};
}

/// One x range and one plot area (margins at fixed screen positions) for both panels.
std::string shared_frame(double x0, double x1) {
  if (!(x1 > x0)) {
    x0 -= 0.5;
    x1 += 0.5;
  }
  return fmt::format("set xrange [{}:{}]\nset lmargin at screen 0.10\nset rmargin at screen 0.80\n", num(x0), num(x1));
}

std::string lines_script(const LayerData& d, const PlotOptions& o, std::string s) {
  for (std::size_t k = 0; k < d.series.size(); ++k) {
    s += fmt::format("# interval {}: t [s], h [m], I [-]\n$d{} << EOD\n", label(d.series[k]), k);
    for (const auto& row : d.series[k].rows) s += fmt::format("{} {} {}\n", num(row[0]), num(row[1]), num(row[2]));
    s += "EOD\n";
  }
  const auto plot_cmd = [&](const std::string& using_expr) {
    std::string p = "plot ";
    for (std::size_t k = 0; k < d.series.size(); ++k) {
      p += fmt::format("{}$d{} using {} with linespoints pt 7 ps 0.5 lw 1.5 title '{}'", k ? ", \\\n     " : "", k,
                       using_expr, label(d.series[k]));
    }
    return p + "\n";
  };
  const auto [lo, hi] = i_range(d, o);
  s += shared_frame(d.tmin, d.tmax);
  s += "set multiplot layout 2,1\n";
  s += "set key outside right top title 'v/v_{max}'\n";
  s += "set xlabel 't [s]'\nset ylabel 'h [mm]'\nset yrange [0:*]\n";
  s += plot_cmd("1:($2*1e3)");
  s += "unset title\n";
  s += fmt::format("set logscale y\nset yrange [{}:{}]\nset ylabel 'I [-]'\nset format y '10^{{%L}}'\n", num(lo),
                   num(hi));
  s += fmt::format(
      "set object 1 rect from graph 0, first {0} to graph 1, first {1} fc rgb '#e6f2e6' fs solid 1.0 "
      "noborder behind\n",
      num(o.quasi_static_below), num(o.gaseous_above));
  for (const auto& [k, v] : {std::pair{1, o.quasi_static_below}, {2, o.gaseous_above}})
    s += fmt::format(
        "set arrow {0} from graph 0, first {1} to graph 1, first {1} nohead dt 2 lw 1.5 lc rgb 'black' front\n", k,
        num(v));
  s += fmt::format("set label 1 'gaseous' at graph 0.01, first {} left front\n", num(o.gaseous_above * 2.0));
  s += fmt::format("set label 2 'dense' at graph 0.01, first {} left front\n",
                   num(std::sqrt(o.quasi_static_below * o.gaseous_above)));
  s += fmt::format("set label 3 'quasi-static' at graph 0.01, first {} left front\n", num(o.quasi_static_below / 2.0));
  s += plot_cmd("1:3");
  s += "unset multiplot\n";
  return s;
}

/// The frame times and, for each, the cell's left and right edges (half-way to its neighbours).
std::map<double, std::pair<double, double>> time_cells(const LayerData& d) {
  std::vector<double> times;
  for (const auto& s : d.series)
    for (const auto& r : s.rows) times.push_back(r[0]);
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  std::map<double, std::pair<double, double>> cells;
  for (std::size_t i = 0; i < times.size(); ++i) {
    const double left = i > 0 ? 0.5 * (times[i] - times[i - 1]) : -1.0;
    const double right = i + 1 < times.size() ? 0.5 * (times[i + 1] - times[i]) : -1.0;
    const double l = left > 0.0 ? left : (right > 0.0 ? right : 0.5), r = right > 0.0 ? right : l;
    cells[times[i]] = {times[i] - l, times[i] + r};
  }
  return cells;
}

/// y tics: the interval labels, at most about 14 of them.
std::string interval_tics(const LayerData& d) {
  const std::size_t n = d.series.size(), step = (n + 13) / 14;
  std::string t = "set ytics (";
  for (std::size_t k = 0; k < n; k += step) t += fmt::format("{}'{}' {}", k ? ", " : "", label(d.series[k]), k);
  return t + ") font ',8'\n";
}

std::string heatmap_script(const LayerData& d, const PlotOptions& o, std::string s) {
  const auto cells = time_cells(d);
  s += "# cells: t [s], interval row, cell from [s], cell to [s], h [mm], I [-]; the rows' intervals:\n";
  for (std::size_t k = 0; k < d.series.size(); ++k) s += fmt::format("#   row {}: v/v_max {}\n", k, label(d.series[k]));
  s += "$cells << EOD\n";
  for (std::size_t k = 0; k < d.series.size(); ++k) {
    for (const auto& row : d.series[k].rows) {
      const auto& [a, b] = cells.at(row[0]);
      s += fmt::format("{} {} {} {} {} {}\n", num(row[0]), k, num(a), num(b), num(row[1] * 1e3), num(row[2]));
    }
  }
  s += "EOD\n";
  const auto [lo, hi] = i_range(d, o);
  const auto cell = [](const char* colour) {
    return fmt::format(
        "plot $cells using 1:2:3:4:($2-0.5):($2+0.5):({}) with boxxyerror fs solid 1.0 noborder "
        "fc palette notitle\n",
        colour);
  };
  s += shared_frame(cells.begin()->second.first, cells.rbegin()->second.second);
  s += fmt::format("set yrange [-0.5:{}]\n", static_cast<double>(d.series.size()) - 0.5);
  s += interval_tics(d);
  s += "set grid noytics\nset multiplot layout 2,1\n";
  s += "set xlabel 't [s]'\nset ylabel 'interval v/v_{max}'\nset cblabel 'h [mm]'\nset cbrange [0:*]\n";
  s += cell("$5");
  s += "unset title\n";
  s += fmt::format("set logscale cb\nset cbrange [{}:{}]\nset format cb '10^{{%L}}'\n", num(lo), num(hi));
  s += fmt::format("set cblabel 'I [-]  (dense: {} to {})'\n", num(o.quasi_static_below), num(o.gaseous_above));
  s += cell("$6");
  s += "unset multiplot\n";
  return s;
}

}  // namespace

std::string layer_script(const fs::path& csv, const PlotOptions& o) {
  const LayerData d = read_layer(csv, o);
  const bool heat =
      o.layer_style == LayerStyle::Heatmap || (o.layer_style == LayerStyle::Auto && d.series.size() > kMaxLines);
  std::string s = detail::preamble("layer", csv, o,
                                   heat ? "Flowing layer: h and I over time and normalised-velocity interval"
                                        : "Flowing layer: h(t) and I(t) per normalised-velocity interval");
  return heat ? heatmap_script(d, o, std::move(s)) : lines_script(d, o, std::move(s));
}

}  // namespace fl::kpi
