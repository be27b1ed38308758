// flowlayer campaign — `campaign report DIR --out R`: every file of a report.
//   runs.csv, summary.csv                 always (report.hpp);
//   main_effects.csv, plots/pareto-*      for a plackett_burman campaign (screening.hpp);
//   plots/contour-*                       for a two-factor design with complete grids;
//   calibration.md/json, plots/intersection.* with measured files to compare with (calibrate.hpp);
//   report.md                             the records, the main effects section, the plots.
// Plots are PNG and SVG (or the formats asked for: PNG, SVG, PDF) through gnuplot; without gnuplot (or with `plots`
// false) they are left out and `plots_note` says why. DIR/campaign.toml (the copy `campaign run` keeps) gives the
// design's kind.
#pragma once

#include "sim/campaign/calibrate.hpp"
#include "sim/campaign/plot_files.hpp"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace fl::sim::campaign {

struct ReportOptions {
  std::vector<std::filesystem::path> compare;      ///< measured files (targets of the calibration)
  std::optional<std::filesystem::path> reference;  ///< a measured file whose parameter sets are marked
  bool plots = true;
  std::vector<kpi::ImageFormat> formats = kReportFormats;  ///< of every plot
  double alpha = 0.05;                                     ///< of the main effects' significance
};

struct ReportResult {
  std::size_t records = 0, missing = 0;
  std::vector<std::filesystem::path> files;  ///< every file written, in order
  std::optional<Calibration> calibration;
  std::string plots_note;  ///< why there are no plots; empty when they were drawn
  std::string markdown;    ///< report.md
};

ReportResult write_report(const std::filesystem::path& dir, const std::filesystem::path& out,
                          const ReportOptions& o = {});

}  // namespace fl::sim::campaign
