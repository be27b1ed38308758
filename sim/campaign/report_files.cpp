#include "sim/campaign/report_files.hpp"

#include "analysis/kpi/plot.hpp"
#include "sim/campaign/calibration_plots.hpp"
#include "sim/campaign/campaign_file.hpp"
#include "sim/campaign/json_file.hpp"
#include "sim/campaign/pareto_plot.hpp"
#include "sim/campaign/report.hpp"
#include "sim/campaign/screening.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <set>

namespace fl::sim::campaign {

namespace fs = std::filesystem;

namespace {

struct Writer {
  fs::path out;
  ReportResult& result;
  void text(const std::string& name, const std::string& content) {
    write_text_atomic(out / name, content);
    result.files.push_back(out / name);
  }
  void images(std::vector<fs::path> files) {
    for (auto& f : files) result.files.push_back(std::move(f));
  }
};

std::optional<Campaign> campaign_of(const fs::path& dir) {
  const fs::path file = dir / "campaign.toml";
  if (!fs::exists(file)) return std::nullopt;
  return read_campaign_file(file);
}

std::size_t factor_count(const std::vector<Record>& records) {
  std::set<std::string> f;
  for (const auto& r : records)
    for (const auto& [k, v] : r.factors) f.insert(k);
  return f.size();
}

std::string plots_section(const ReportResult& r, const fs::path& out) {
  std::string s = "\n## Plots\n\n";
  if (!r.plots_note.empty()) return s + r.plots_note + "\n";
  // One line per plot: its first image, and the other formats it was drawn in.
  std::vector<std::pair<fs::path, std::vector<std::string>>> plots;
  for (const auto& f : r.files) {
    if (!kpi::format_of_extension(f)) continue;
    fs::path stem = f;
    stem.replace_extension();
    if (plots.empty() || plots.back().first.stem() != stem.filename()) {
      plots.push_back({f, {}});
    } else {
      plots.back().second.push_back(f.extension().string());
    }
  }
  for (const auto& [first, others] : plots)
    s += fmt::format("- {}{}\n", fs::relative(first, out).string(),
                     others.empty() ? "" : fmt::format(" (also {})", fmt::join(others, ", ")));
  return plots.empty() ? s + "None: no complete two-factor grid and no Plackett–Burman design.\n" : s;
}

}  // namespace

ReportResult write_report(const fs::path& dir, const fs::path& out, const ReportOptions& o) {
  ReportResult result;
  Writer w{out, result};
  const auto records = load_records(dir, &result.missing);
  result.records = records.size();
  fs::create_directories(out);
  w.text("runs.csv", runs_csv(records));
  w.text("summary.csv", summary_csv(records));
  const bool gnuplot = o.plots && kpi::find_gnuplot().has_value();
  if (!o.plots) result.plots_note = "Plots not drawn (asked for none).";
  if (o.plots && !gnuplot)
    result.plots_note = "Plots not drawn: gnuplot was not found (Debian package gnuplot-nox, or $FLOWLAYER_GNUPLOT).";
  const fs::path plots = out / "plots";
  if (gnuplot) fs::create_directories(plots);

  std::string md = fmt::format("# Campaign report: {}\n\n{} records, {} runs without one.\n", dir.filename().string(),
                               result.records, result.missing);
  const auto campaign = campaign_of(dir);
  if (campaign && campaign->design.kind == DesignKind::PlackettBurman) {
    const auto s = screen(*campaign, records, o.alpha);
    w.text("main_effects.csv", main_effects_csv(s));
    md += "\n" + screening_markdown(s);
    if (gnuplot) w.images(write_pareto_plots(s, plots, o.formats));
  }
  const SurfaceFit fit = campaign ? surface_fit_for(campaign->design.kind) : SurfaceFit::Grid;
  if (!o.compare.empty()) {
    result.calibration = calibrate(records, targets_from(dir, records, o.compare), fit);
    w.text("calibration.md", calibration_markdown(*result.calibration));
    w.text("calibration.json", calibration_json(*result.calibration));
  }
  if (gnuplot && factor_count(records) == 2) {
    const auto surfaces = case_surfaces(records, fit);
    const auto [xf, yf] = two_factors(records);
    w.images(
        write_contour_plots(surfaces, xf, yf, result.calibration ? &*result.calibration : nullptr, plots, o.formats));
    if (result.calibration) {
      const auto refs = o.reference ? reference_points(*o.reference, xf, yf) : std::vector<ReferencePoint>{};
      w.images(write_intersection_plot(*result.calibration, surfaces, refs, plots, o.formats));
    }
  }
  md += plots_section(result, out);
  result.markdown = md;
  w.text("report.md", md);
  return result;
}

}  // namespace fl::sim::campaign
