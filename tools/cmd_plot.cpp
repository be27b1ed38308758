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
  std::string csv, out, title, intervals, size;
  std::optional<double> arrow_scale;
};

kpi::PlotOptions plot_options(const PlotArgs& a) {
  kpi::PlotOptions o;
  o.title = a.title;
  if (!a.intervals.empty())
    for (const analysis::Interval& iv : parse_interval_list(a.intervals, "--intervals"))
      o.intervals.emplace_back(iv.vmin, iv.vmax);
  o.arrow_scale = a.arrow_scale;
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
  auto* plot_cmd = app.add_subcommand("plot", "Plots through gnuplot (PNG + editable PNG.gp script)");
  plot_cmd->require_subcommand(1);
  const auto add_common = [](CLI::App* c, const std::shared_ptr<PlotArgs>& a) {
    c->add_option("CSV", a->csv, "Input CSV")->required();
    c->add_option("--out,-o", a->out, "Output PNG (the gnuplot script goes to PNG.gp)")->required();
    c->add_option("--title", a->title, "Plot title");
    c->add_option("--size", a->size, "Image size WxH in pixels (default 1000x800)");
  };
  {
    auto a = std::make_shared<PlotArgs>();
    auto* c =
        plot_cmd->add_subcommand("layer", "h(t) and I(t) per velocity interval from `flowlayer layer` CSV (Fig. 13)");
    add_common(c, a);
    c->add_option("--intervals", a->intervals, "Only these intervals, e.g. 0.1-1.0,0.2-0.3 (default: all)");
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
