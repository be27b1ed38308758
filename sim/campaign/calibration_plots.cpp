#include "sim/campaign/calibration_plots.hpp"

#include "analysis/kpi/measured.hpp"
#include "analysis/kpi/plot.hpp"
#include "sim/campaign/plot_files.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <stdexcept>

namespace fl::sim::campaign {

namespace fs = std::filesystem;
namespace cal = fl::calibration;
using kpi::gp_string;

namespace {

constexpr std::array<const char*, 8> kColours = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728",
                                                 "#9467bd", "#8c564b", "#e377c2", "#17becf"};

std::string num(double v) { return fmt::format("{:.9g}", v); }

template <class Ring>
void ring_rows(const Ring& ring, std::string& s) {
  for (const auto& p : ring) s += num(p.x()) + " " + num(p.y()) + "\n";
}

/// One closed path per polygon: the outer ring, then each hole and back to the outer ring's first
/// point. Boost's rings run opposite ways (outer clockwise, holes counter-clockwise) and the
/// bridges have no width, so a fill leaves the holes empty. Polygons are separated by blank lines.
std::string fill_block(const std::string& name, const cal::MultiPolygon& mp) {
  std::string s = "$" + name + " << EOD\n";
  for (const auto& poly : mp) {
    ring_rows(poly.outer(), s);
    for (const auto& hole : poly.inners()) {
      ring_rows(hole, s);
      s += num(poly.outer().front().x()) + " " + num(poly.outer().front().y()) + "\n";
    }
    s += "\n";
  }
  return s + "EOD\n";
}

/// Every ring (outer and holes) as a line, separated by blank lines.
std::string edge_block(const std::string& name, const cal::MultiPolygon& mp) {
  std::string s = "$" + name + " << EOD\n";
  for (const auto& poly : mp) {
    ring_rows(poly.outer(), s);
    s += "\n";
    for (const auto& hole : poly.inners()) {
      ring_rows(hole, s);
      s += "\n";
    }
  }
  return s + "EOD\n";
}

std::string axes(const std::string& xf, const std::string& yf, const cal::Bounds& b) {
  return fmt::format("set xlabel {} noenhanced\nset ylabel {} noenhanced\nset xrange [{}:{}]\nset yrange [{}:{}]\n",
                     gp_string(xf), gp_string(yf), num(b.x_min), num(b.x_max), num(b.y_min), num(b.y_max));
}

/// The surface on an n x n grid over its bounds, x rows separated by blank lines (gnuplot's grid).
std::string grid_block(const CaseSurface& g, std::size_t n) {
  const cal::Bounds b = g.bounds();
  std::string s = "$grid << EOD\n";
  for (std::size_t i = 0; i < n; ++i) {
    const double x =
        i + 1 == n ? b.x_max : b.x_min + (b.x_max - b.x_min) * static_cast<double>(i) / static_cast<double>(n - 1);
    for (std::size_t j = 0; j < n; ++j) {
      const double y =
          j + 1 == n ? b.y_max : b.y_min + (b.y_max - b.y_min) * static_cast<double>(j) / static_cast<double>(n - 1);
      s += num(x) + " " + num(y) + " " + num(g(x, y)) + "\n";
    }
    s += "\n";
  }
  return s + "EOD\n";
}

std::string points_block(const std::string& name, const std::vector<cal::Point>& pts) {
  std::string s = "$" + name + " << EOD\n";
  for (const auto& p : pts) s += num(p.x()) + " " + num(p.y()) + "\n";
  return s + "EOD\n";
}

/// gnuplot's contour lines of $grid at `levels` into datablock $name.
std::string contour_table(const std::string& name, const std::string& levels) {
  return fmt::format(
      "set view map\nset contour base\nunset surface\nset cntrparam levels {}\nset table ${}\n"
      "splot $grid using 1:2:3 with lines notitle\nunset table\nunset contour\nset surface\n",
      levels, name);
}

cal::Bounds bounds_of(const std::vector<CaseSurface>& surfaces) {
  cal::Bounds b{INFINITY, -INFINITY, INFINITY, -INFINITY};
  for (const auto& s : surfaces)
    for (const auto& p : s.design) {
      b.x_min = std::min(b.x_min, p.x());
      b.x_max = std::max(b.x_max, p.x());
      b.y_min = std::min(b.y_min, p.y());
      b.y_max = std::max(b.y_max, p.y());
    }
  if (!(b.x_min < b.x_max)) b = {0.0, 1.0, b.y_min, b.y_max};
  if (!(b.y_min < b.y_max)) b = {b.x_min, b.x_max, 0.0, 1.0};
  return b;
}

bool complete(const CaseRegion& r) { return r.has_surface(); }

}  // namespace

std::vector<ReferencePoint> reference_points(const fs::path& measured, const std::string& xf, const std::string& yf) {
  const kpi::MeasuredData d = kpi::load_measured(measured);
  std::vector<ReferencePoint> out;
  for (const auto& k : d.kpis) {
    if (!k.conditions.count(xf) || !k.conditions.count(yf)) continue;
    const double x = k.conditions.at(xf), y = k.conditions.at(yf);
    const bool seen = std::any_of(out.begin(), out.end(), [&](const auto& p) { return p.x == x && p.y == y; });
    if (!seen) out.push_back({x, y, fmt::format("reference {} = {}, {} = {}", xf, x, yf, y)});
  }
  return out;
}

std::string contour_script(const CaseSurface& s, const std::string& xf, const std::string& yf, const CaseRegion* band,
                           std::size_t grid) {
  if (!s.defined()) throw std::invalid_argument("contour_script: " + s.case_name + " " + s.kpi + " has no surface yet");
  const std::string loo = s.loo_rms() ? fmt::format("{:.3g}", *s.loo_rms()) : std::string("undetermined");
  const std::string fitted =
      s.surface ? std::string()
                : fmt::format(" ({}, leave-one-out RMS {})", s.fitted ? "quadratic fit" : "Gaussian process", loo);
  std::string out = fmt::format("set title {} noenhanced\n",
                                gp_string(fmt::format("{} ({}): response surface over [{}, {}]{}{}", s.kpi, s.case_name,
                                                      xf, yf, fitted, band ? " and the measured 95 % CI" : "")));
  out += grid_block(s, std::max<std::size_t>(grid, 2));
  out += points_block("design", s.design);
  out += contour_table("contours", "auto 10");
  const bool shaded = band != nullptr && !band->region.empty();
  if (band != nullptr) {
    out += contour_table("bounds", fmt::format("discrete {}, {}", num(band->target.lo), num(band->target.hi)));
    if (shaded) out += fill_block("band", band->region);
  }
  out += axes(xf, yf, s.bounds());
  out += fmt::format("set cblabel {} noenhanced\n", gp_string(s.kpi));
  out += "set key outside bottom center horizontal noenhanced\nset grid front\n";
  out += "plot $grid using 1:2:3 with image notitle";
  if (shaded)
    out +=
        ", \\\n     $band using 1:2 with filledcurves closed fs transparent solid 0.45 noborder lc rgb 'white' "
        "title 'inside the measured 95 % CI'";
  out += ", \\\n     $contours using 1:2 with lines lw 1 lc rgb '#303030' title 'contours'";
  out +=
      ", \\\n     $contours using 1:2:(sprintf('%.3g', $3)) every 40 with labels font ',8' textcolor rgb "
      "'#303030' notitle";
  if (band != nullptr)
    out += fmt::format(
        ", \\\n     $bounds using 1:2 with lines lw 2.5 lc rgb '#d62728' title {}",
        gp_string(fmt::format("measured 95 % CI bounds {:.4g} .. {:.4g}", band->target.lo, band->target.hi)));
  out += ", \\\n     $design using 1:2 with points pt 7 ps 1.3 lc rgb 'black' title 'design points'\n";
  return out;
}

std::string intersection_script(const Calibration& c, const std::vector<CaseSurface>& surfaces,
                                const std::vector<ReferencePoint>& references) {
  std::string out =
      fmt::format("set title {} noenhanced\n",
                  gp_string(fmt::format("CI regions over [{}, {}], their intersection and the candidate sets",
                                        c.x_factor, c.y_factor)));
  const cal::Bounds b = bounds_of(surfaces);
  out += fmt::format("$box << EOD\n{0} {2}\n{1} {2}\n{1} {3}\n{0} {3}\n{0} {2}\nEOD\n", num(b.x_min), num(b.x_max),
                     num(b.y_min), num(b.y_max));
  std::string plot = "plot $box using 1:2 with lines lw 1 lc rgb '#808080' title 'design range'";
  std::size_t k = 0;
  for (const auto& r : c.regions) {
    if (!complete(r) || r.region.empty()) continue;
    out += fill_block(fmt::format("region{}", k), r.region) + edge_block(fmt::format("edge{}", k), r.region);
    const char* colour = kColours[k % kColours.size()];
    plot += fmt::format(
        ", \\\n     $region{0} using 1:2 with filledcurves closed fs transparent solid 0.3 noborder lc rgb '{1}' "
        "title {2}, \\\n     $edge{0} using 1:2 with lines lw 1.5 lc rgb '{1}' notitle",
        k, colour,
        gp_string(fmt::format("{} {}: {:.4g} .. {:.4g}", r.target.case_name, r.target.kpi, r.target.lo, r.target.hi)));
    ++k;
  }
  if (!c.intersection.empty) {
    out += fill_block("intersection", c.intersection.region);
    plot +=
        ", \\\n     $intersection using 1:2 with filledcurves closed fs solid 0.85 noborder lc rgb 'black' "
        "title 'intersection (every KPI)'";
    std::vector<cal::Point> cands(c.intersection.candidates.size());
    std::transform(c.intersection.candidates.begin(), c.intersection.candidates.end(), cands.begin(),
                   [](const cal::Candidate& cand) { return cand.centroid; });
    out += points_block("candidates", cands);
    plot +=
        ", \\\n     $candidates using 1:2 with points pt 9 ps 1.8 lc rgb '#ff7f0e' title 'candidate sets "
        "(centroids of the parts)'";
    const cal::Point m = *c.intersection.midpoint();
    out += points_block("midpoint", {m});
    out +=
        fmt::format("set label 1 {} at {}, {} offset 1.2, 1.2 front noenhanced textcolor rgb '#d62728'\n",
                    gp_string(fmt::format("midpoint {} = {:.3f}, {} = {:.3f}", c.x_factor, m.x(), c.y_factor, m.y())),
                    num(m.x()), num(m.y()));
    plot +=
        ", \\\n     $midpoint using 1:2 with points pt 3 ps 3 lw 2.5 lc rgb '#d62728' title 'midpoint (centroid "
        "of the largest part)'";
  }
  if (!references.empty()) {
    std::vector<cal::Point> pts;
    int label = 2;
    for (const auto& r : references) {
      pts.emplace_back(r.x, r.y);
      out += fmt::format("set label {} {} at {}, {} offset 1.2, -1.2 front noenhanced textcolor rgb '#1f4e99'\n",
                         label++, gp_string(r.label), num(r.x), num(r.y));
    }
    out += points_block("reference", pts);
    plot += ", \\\n     $reference using 1:2 with points pt 12 ps 2.2 lw 2 lc rgb '#1f4e99' title 'reference'";
  }
  out += axes(c.x_factor, c.y_factor, b);
  out += "set key outside right top noenhanced\n";
  return out + plot + "\n";
}

std::vector<fs::path> write_contour_plots(const std::vector<CaseSurface>& surfaces, const std::string& xf,
                                          const std::string& yf, const Calibration* c, const fs::path& out,
                                          const std::vector<kpi::ImageFormat>& formats) {
  std::vector<fs::path> files;
  std::set<std::string> used;
  for (const auto& s : surfaces) {
    if (!s.defined()) continue;
    const CaseRegion* band = nullptr;
    if (c != nullptr) {
      const auto it = std::find_if(c->regions.begin(), c->regions.end(), [&](const CaseRegion& r) {
        return r.target.case_name == s.case_name && r.target.kpi == s.kpi && complete(r);
      });
      if (it != c->regions.end()) band = &*it;
    }
    const auto images =
        render_images(contour_script(s, xf, yf, band), out, plot_stem({"contour", s.case_name, s.kpi}, used), formats);
    files.insert(files.end(), images.begin(), images.end());
  }
  return files;
}

std::vector<fs::path> write_intersection_plot(const Calibration& c, const std::vector<CaseSurface>& surfaces,
                                              const std::vector<ReferencePoint>& references, const fs::path& out,
                                              const std::vector<kpi::ImageFormat>& formats) {
  return render_images(intersection_script(c, surfaces, references), out, "intersection", formats, 1100, 800);
}

}  // namespace fl::sim::campaign
