// flowlayer campaign — the report's image files: a safe, unique file name stem per plot and one
// script body rendered in each asked-for format, PNG, SVG or PDF, with the head every flowlayer
// plot shares (analysis/kpi/plot_style.hpp; analysis/kpi/plot.hpp: gnuplot in the output's
// directory on names of flowlayer's own, the image replaced only when gnuplot succeeds).
#pragma once

#include "analysis/kpi/plot_style.hpp"

#include <filesystem>
#include <set>
#include <string>
#include <vector>

namespace fl::sim::campaign {

/// The parts joined by '-', every character but letters, digits, '_' and '-' made '_'; made
/// unique within `used` by a suffix -2, -3, ... (and added to it).
std::string plot_stem(const std::vector<std::string>& parts, std::set<std::string>& used);

/// The reports' image formats unless others are asked for: PNG and SVG.
inline const std::vector<kpi::ImageFormat> kReportFormats = {kpi::ImageFormat::Png, kpi::ImageFormat::Svg};

/// DIR/STEM.png, .svg, .pdf — one per format in `formats`, each with its .gp script — from one
/// body: the text after the script head (title, datablocks, plots). Returns the images.
std::vector<std::filesystem::path> render_images(const std::string& body, const std::filesystem::path& dir,
                                                 const std::string& stem,
                                                 const std::vector<kpi::ImageFormat>& formats = kReportFormats,
                                                 int width = 1000, int height = 800);

}  // namespace fl::sim::campaign
