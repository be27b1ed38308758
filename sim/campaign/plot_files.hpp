// flowlayer campaign — the report's image files: a safe, unique file name stem per plot and one
// script body rendered twice, as PNG and as SVG (analysis/kpi/plot.hpp: gnuplot in the output's
// directory on names of flowlayer's own, the image replaced only when gnuplot succeeds).
#pragma once

#include <filesystem>
#include <set>
#include <string>
#include <vector>

namespace fl::sim::campaign {

/// The parts joined by '-', every character but letters, digits, '_' and '-' made '_'; made
/// unique within `used` by a suffix -2, -3, ... (and added to it).
std::string plot_stem(const std::vector<std::string>& parts, std::set<std::string>& used);

/// DIR/STEM.png and DIR/STEM.svg (each with its .gp script) from one body: the text after the
/// script head (title, datablocks, plots). Returns the two images.
std::vector<std::filesystem::path> render_png_svg(const std::string& body, const std::filesystem::path& dir,
                                                  const std::string& stem, int width = 1000, int height = 800);

}  // namespace fl::sim::campaign
