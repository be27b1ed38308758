// flowlayer campaign — the Pareto plot of a screening's main effects (like the paper's Fig. B.2):
// bars of |effect| sorted descending (blue: positive effect, orange: negative, grey: a matrix
// column that carries no factor), the significance threshold of each bar (t_{1-alpha/2, dof} se:
// Lenth's margin of error ME, or the pooled t test's) as a line, Lenth's simultaneous margin SME
// dashed, and on the right axis the cumulative share of sum |effect| with its 80 % line. Factor,
// case and KPI names are gnuplot single-quoted literals (kpi::gp_string) in tics, key and title.
#pragma once

#include "sim/campaign/plot_files.hpp"
#include "sim/campaign/screening.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace fl::sim::campaign {

/// The body after kpi::script_head; std::invalid_argument when the screening has no effects.
std::string pareto_script(const Screening& s);

/// OUT/pareto-CASE-KPI.{png,svg,pdf} (`formats`) for every screening with effects; returns the
/// images.
std::vector<std::filesystem::path> write_pareto_plots(const std::vector<Screening>& s, const std::filesystem::path& out,
                                                      const std::vector<kpi::ImageFormat>& formats = kReportFormats);

}  // namespace fl::sim::campaign
