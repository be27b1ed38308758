// flowlayer campaign — the calibration's plots (the paper's Figs. 8-10), as gnuplot script bodies
// (after kpi::script_head) and as PNG + SVG files:
//   contour      : one per case and KPI over the two factors: the grid surface (bilinear between
//                  the nodes' means) evaluated by the library on an n x n grid and shown as a
//                  colour map with gnuplot's contour lines of it, the design points, and with a
//                  measured target the KPI's 95 % CI region (the Boost.Geometry polygons of
//                  calibrate(), shaded) and gnuplot's contours at its bounds lo and hi;
//   intersection : every complete KPI's CI region, their intersection (black), the candidate
//                  sets (the parts' centroids), the midpoint (the largest part's centroid,
//                  labelled) and reference points (e.g. the paper's sets) when given.
// No user string (case, KPI, factor, source, label) is data or script text: each is a gnuplot
// single-quoted literal (kpi::gp_string) in a title, label or key, all set noenhanced.
#pragma once

#include "sim/campaign/calibrate.hpp"
#include "sim/campaign/plot_files.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace fl::sim::campaign {

/// A point to mark on the intersection plot, e.g. a parameter set of the paper.
struct ReferencePoint {
  double x = 0.0, y = 0.0;
  std::string label;
};

/// The distinct [x, y] sets of a measured file (datasets/measured schema) whose entries carry
/// numeric conditions named like the two factors (e.g. mu_s, mu_r in
/// reference_paper_simulations.toml), in file order, labelled "reference X = x, Y = y".
std::vector<ReferencePoint> reference_points(const std::filesystem::path& measured, const std::string& x_factor,
                                             const std::string& y_factor);

/// `band` is the case and KPI's region of calibrate() (nullptr: no measured target). Throws
/// std::invalid_argument when the surface is absent (an incomplete grid).
std::string contour_script(const CaseSurface& s, const std::string& x_factor, const std::string& y_factor,
                           const CaseRegion* band, std::size_t grid = 101);
/// The regions of complete grids only; `surfaces` give the plot's range.
std::string intersection_script(const Calibration& c, const std::vector<CaseSurface>& surfaces,
                                const std::vector<ReferencePoint>& references);

/// OUT/contour-CASE-KPI.{png,svg,pdf} (`formats`) for every surface with a complete grid, with
/// its band when `c` has a region for it; returns the images.
std::vector<std::filesystem::path> write_contour_plots(const std::vector<CaseSurface>& surfaces,
                                                       const std::string& x_factor, const std::string& y_factor,
                                                       const Calibration* c, const std::filesystem::path& out,
                                                       const std::vector<kpi::ImageFormat>& formats = kReportFormats);
/// OUT/intersection.{png,svg,pdf} (`formats`).
std::vector<std::filesystem::path> write_intersection_plot(
    const Calibration& c, const std::vector<CaseSurface>& surfaces, const std::vector<ReferencePoint>& references,
    const std::filesystem::path& out, const std::vector<kpi::ImageFormat>& formats = kReportFormats);

}  // namespace fl::sim::campaign
