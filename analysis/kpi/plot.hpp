// flowlayer — plots through gnuplot (Debian package gnuplot-nox), for `flowlayer plot`:
//   layer   : h(t) and I(t) per normalised-velocity interval from `flowlayer layer` CSV, like the
//             paper's Fig. 13 (log-scale I, regime bands at 1e-3 and 0.3);
//   quiver  : velocity arrows of the flowing particles and the non-flowing ones in black from
//             `flowlayer quiver` CSV, like Fig. 12;
//   surface : the averaged free surface (+- sigma band, cubic and piecewise-linear fits) from the
//             profile CSV of `flowlayer kpi drum --profile-out`;
//   heap    : heap surfaces with their fitted lines from `flowlayer kpi ledge|incline
//             --profile-out` (one panel per surface; the fit's bins filled, context bins open).
// Each plot writes a self-contained gnuplot script (data in datablocks) next to the PNG as
// PNG.gp, so it can be edited and re-run (`gnuplot PNG.gp`). PNG and script are written under
// temporary names in the output's directory and renamed only when gnuplot succeeds. Forms and examples: doc/plots.md.
#pragma once

#include "analysis/kpi/plot_style.hpp"

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace fl::kpi {

/// The gnuplot executable: $FLOWLAYER_GNUPLOT when set, else `gnuplot` on PATH. nullopt if none.
std::optional<std::filesystem::path> find_gnuplot();

/// layer: one curve per interval, one heat map row per interval, or lines up to 8 intervals.
enum class LayerStyle { Auto, Lines, Heatmap };

struct PlotOptions {
  std::string title;                                      ///< empty: a default title
  int width = 1000, height = 800;                         ///< [px] (PDF: 100 px per inch)
  std::optional<ImageFormat> format;                      ///< empty: by the output's extension, else PNG
  std::vector<std::pair<double, double>> intervals;       ///< layer: intervals to draw (empty: all)
  double quasi_static_below = 1e-3, gaseous_above = 0.3;  ///< layer: regime bands
  LayerStyle layer_style = LayerStyle::Auto;              ///< layer: lines or heat map
  std::optional<double> arrow_scale;                      ///< quiver: [s] arrow length = v * scale; default auto
  std::optional<double> reference_speed;                  ///< quiver: [m/s] reference arrow; default 1, 2, 5 x 10^k
  std::optional<double> drum_radius;                      ///< quiver: [m] draw the drum's outline
  double drum_center_x = 0.0, drum_center_z = 0.0;        ///< quiver: [m] the drum's axis in the view
  std::optional<double> time;                             ///< quiver: [s] the frame's time, shown on the plot
};

struct PlotFiles {
  std::filesystem::path png;     ///< the image (a PNG, or an SVG from render_script)
  std::filesystem::path script;  ///< the image's path + ".gp"
};

/// Write `script` (from script_head on) and run gnuplot on it in the image's directory, on names
/// of flowlayer's own; the image and image.gp replace their old versions only when gnuplot
/// succeeds. The script's terminal makes the image's format (script_head). Throws as the plot_*
/// functions do.
PlotFiles render_script(const std::string& script, const std::filesystem::path& image);

/// Each writes the image in the format of o.format or the image's extension (resolve_format);
/// each reads and checks the CSV (fl::InputError with file, line, column, value), writes the
/// script and runs gnuplot. Throws std::runtime_error naming the Debian package when gnuplot is
/// missing, and std::runtime_error with gnuplot's message when it fails.
PlotFiles plot_layer(const std::filesystem::path& csv, const std::filesystem::path& png, const PlotOptions& o = {});
PlotFiles plot_quiver(const std::filesystem::path& csv, const std::filesystem::path& png, const PlotOptions& o = {});
PlotFiles plot_surface(const std::filesystem::path& csv, const std::filesystem::path& png, const PlotOptions& o = {});
PlotFiles plot_heap(const std::filesystem::path& csv, const std::filesystem::path& png, const PlotOptions& o = {});

/// Every user string that reaches a script (titles, labels, column names, paths) goes through
/// this: a gnuplot single-quoted literal (no backquote or macro expansion inside), ' doubled,
/// a line break shown as \n, other control characters as '?'. Titles and labels built from it are
/// set `noenhanced`, so '_', '^' and '{' print as themselves. The output path never reaches the
/// script: gnuplot runs in the output's directory on names of flowlayer's own.
std::string gp_string(const std::string& s);

/// The script alone (no gnuplot run), for tests and for --script-only.
std::string layer_script(const std::filesystem::path& csv, const PlotOptions& o = {});
std::string quiver_script(const std::filesystem::path& csv, const PlotOptions& o = {});
std::string surface_script(const std::filesystem::path& csv, const PlotOptions& o = {});
std::string heap_script(const std::filesystem::path& csv, const PlotOptions& o = {});

}  // namespace fl::kpi
