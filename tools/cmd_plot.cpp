// flowlayer CLI — `plot layer|quiver|surface|heap`: gnuplot PNGs (and their editable .gp scripts)
// of the layer, quiver, kpi drum --profile-out and kpi ledge|incline --profile-out CSVs. Plot
// forms: doc/plots.md.
#include "analysis/io/error.hpp"
#include "analysis/kpi/plot.hpp"
#include "tools/cli_util.hpp"
#include "tools/commands.hpp"

#include <cstdio>
#include <memory>
#include <optional>
#include <string>

namespace fl::tools {

namespace {

using fl::InputError;

struct PlotArgs {
  std::string csv, out, title, intervals, size, format, layout, drum_center;
  std::optional<double> arrow_scale, reference_speed, drum_radius, time;
};

kpi::LayerStyle layer_style(const std::string& v) {
  if (v.empty() || v == "auto") return kpi::LayerStyle::Auto;
  if (v == "lines") return kpi::LayerStyle::Lines;
  if (v == "heatmap") return kpi::LayerStyle::Heatmap;
  throw InputError(kCmdLine, 0, "--layout", "expected auto, lines or heatmap", v);
}

void quiver_options(const PlotArgs& a, kpi::PlotOptions& o) {
  o.reference_speed = a.reference_speed;
  if (a.reference_speed && !(*a.reference_speed > 0.0))
    throw InputError(kCmdLine, 0, "--reference-speed", "must be > 0", std::to_string(*a.reference_speed));
  o.drum_radius = a.drum_radius;
  o.time = a.time;
  if (!a.drum_center.empty()) {
    const auto c = a.drum_center.find(',');
    if (c == std::string::npos) throw InputError(kCmdLine, 0, "--drum-center", "expected X,Z in metres", a.drum_center);
    o.drum_center_x = parse_number(a.drum_center.substr(0, c), "--drum-center");
    o.drum_center_z = parse_number(a.drum_center.substr(c + 1), "--drum-center");
  }
}

kpi::PlotOptions plot_options(const PlotArgs& a) {
  kpi::PlotOptions o;
  o.title = a.title;
  if (!a.intervals.empty())
    for (const analysis::Interval& iv : parse_interval_list(a.intervals, "--intervals"))
      o.intervals.emplace_back(iv.vmin, iv.vmax);
  o.arrow_scale = a.arrow_scale;
  if (!a.format.empty()) o.format = kpi::parse_format(a.format, "--format");
  o.layer_style = layer_style(a.layout);
  quiver_options(a, o);
  if (!a.size.empty()) {
    const auto x = a.size.find('x');
    if (x == std::string::npos) throw InputError(kCmdLine, 0, "--size", "expected WxH in pixels", a.size);
    o.width = static_cast<int>(parse_number(a.size.substr(0, x), "--size"));
    o.height = static_cast<int>(parse_number(a.size.substr(x + 1), "--size"));
    if (o.width < 100 || o.height < 100 || o.width > 10000 || o.height > 10000) {
      throw InputError(kCmdLine, 0, "--size", "must be 100..10000 px each", a.size);
    }
  }
  return o;
}

}  // namespace

void register_plot_commands(CLI::App& app) {
  auto* plot_cmd = app.add_subcommand("plot", "Plots through gnuplot (PNG, SVG or PDF + editable IMAGE.gp script)");
  plot_cmd->require_subcommand(1);
  const auto add_common = [](CLI::App* c, const std::shared_ptr<PlotArgs>& a) {
    c->add_option("CSV", a->csv, "Input CSV")->required();
    c->add_option("--out,-o", a->out, "Output image (the gnuplot script goes to IMAGE.gp)")->required();
    c->add_option("--format", a->format, "png, svg or pdf (default: by the --out extension, else png)");
    c->add_option("--title", a->title, "Plot title");
    c->add_option("--size", a->size, "Image size WxH in pixels (default 1000x800)");
  };
  {
    auto a = std::make_shared<PlotArgs>();
    auto* c =
        plot_cmd->add_subcommand("layer", "h(t) and I(t) per velocity interval from `flowlayer layer` CSV (Fig. 13)");
    add_common(c, a);
    c->add_option("--intervals", a->intervals, "Only these intervals, e.g. 0.1-1.0,0.2-0.3 (default: all)");
    c->add_option("--layout", a->layout,
                  "lines (a curve per interval), heatmap (time x interval) or auto (lines up to 8 intervals)");
    c->callback([a] {
      const auto f = kpi::plot_layer(a->csv, a->out, plot_options(*a));
      std::fprintf(stderr, "flowlayer plot layer: wrote %s and %s\n", f.png.c_str(), f.script.c_str());
    });
  }
  {
    auto a = std::make_shared<PlotArgs>();
    auto* c = plot_cmd->add_subcommand("quiver", "Velocity arrows from `flowlayer quiver` CSV (Fig. 12)");
    add_common(c, a);
    c->add_option("--arrow-scale", a->arrow_scale,
                  "[s] arrow length = speed x scale (default: longest arrow 6 % of the view)");
    c->add_option("--reference-speed", a->reference_speed,
                  "[m/s] the reference arrow (default: 1, 2 or 5 x 10^k, the largest not above the fastest)");
    c->add_option("--drum-radius", a->drum_radius, "[m] draw the drum's outline of this radius");
    c->add_option("--drum-center", a->drum_center, "[m] X,Z of the drum's axis (default 0,0)");
    c->add_option("--time", a->time, "[s] the frame's time, shown on the plot (`flowlayer quiver` prints it)");
    c->callback([a] {
      const auto f = kpi::plot_quiver(a->csv, a->out, plot_options(*a));
      std::fprintf(stderr, "flowlayer plot quiver: wrote %s and %s\n", f.png.c_str(), f.script.c_str());
    });
  }
  {
    auto a = std::make_shared<PlotArgs>();
    auto* c = plot_cmd->add_subcommand("surface", "Averaged free surface from `flowlayer kpi drum --profile-out` CSV");
    add_common(c, a);
    c->callback([a] {
      const auto f = kpi::plot_surface(a->csv, a->out, plot_options(*a));
      std::fprintf(stderr, "flowlayer plot surface: wrote %s and %s\n", f.png.c_str(), f.script.c_str());
    });
  }
  {
    auto a = std::make_shared<PlotArgs>();
    auto* c = plot_cmd->add_subcommand(
        "heap", "Heap surfaces and line fits from `flowlayer kpi ledge|incline --profile-out` CSV (one panel each)");
    add_common(c, a);
    c->callback([a] {
      const auto f = kpi::plot_heap(a->csv, a->out, plot_options(*a));
      std::fprintf(stderr, "flowlayer plot heap: wrote %s and %s\n", f.png.c_str(), f.script.c_str());
    });
  }
}

}  // namespace fl::tools
