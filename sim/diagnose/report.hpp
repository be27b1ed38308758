// flowlayer diagnose — the report of a diagnosis: report.md for people, report.json for programs
// (ranked causes with name, score, parameter, estimate; residuals before and after; the gain) and
// a plot of the residuals before and after (PNG and SVG, each with its gnuplot script).
#pragma once

#include "sim/diagnose/study.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

namespace fl::sim::diagnose {

[[nodiscard]] nlohmann::json report_json(const Diagnosis& d);
[[nodiscard]] std::string report_markdown(const Diagnosis& d);
/// The residual plot after the script head (z before and after per observable, the ±1 band),
/// rendered as PNG and SVG by campaign::render_images.
[[nodiscard]] std::string residual_plot_body(const Diagnosis& d);

/// Write report.md, report.json and residuals.png and .svg (each + .gp, when gnuplot is installed; otherwise
/// the report says so) into `out`, each atomically. Returns the files written.
std::vector<std::filesystem::path> write_report(const Diagnosis& d, const std::filesystem::path& out);

}  // namespace fl::sim::diagnose
