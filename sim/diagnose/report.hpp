// flowlayer diagnose — the report of a diagnosis: report.md for people, report.json for programs
// (ranked causes with name, score, parameter, estimate; residuals before and after; the gain) and
// a plot of the residuals before and after (PNG and SVG, each with its gnuplot script).
#pragma once

#include "analysis/kpi/plot.hpp"
#include "sim/diagnose/study.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

namespace fl::sim::diagnose {

[[nodiscard]] nlohmann::json report_json(const Diagnosis& d);
[[nodiscard]] std::string report_markdown(const Diagnosis& d);
/// The gnuplot script of the residual plot (z before and after per observable, the ±1 band).
[[nodiscard]] std::string residual_plot_script(const Diagnosis& d, kpi::ImageFormat format);

/// Write report.md, report.json and residuals.png and .svg (each + .gp, when gnuplot is installed; otherwise
/// the report says so) into `out`, each atomically. Returns the files written.
std::vector<std::filesystem::path> write_report(const Diagnosis& d, const std::filesystem::path& out);

}  // namespace fl::sim::diagnose
