// flowlayer CLI — `sweep`: Algorithm 1 over all frames, per interval the time-mean/min/max of h and
// I, the regime fractions (Fig. 13) and dh/dx'. Output format: doc/analysis.md.
#include "analysis/layer.hpp"
#include "tools/analysis_options.hpp"
#include "tools/commands.hpp"

#include <fmt/format.h>

#include <memory>
#include <string>

namespace fl::tools {
namespace {

namespace fa = fl::analysis;

void run_sweep(const Common& o) {
  const fa::LayerOptions lo = layer_options(o);
  const auto ivs = parse_interval_list(o.intervals, "--intervals");
  fa::LayerAnalysis an(lo);
  fa::SweepAccumulator acc(ivs);
  Output out(o.out);
  for_each_frame(o, "sweep", [&](const fa::Frame& f, const std::string& file) {
    with_file_context(file, [&] { an.compute(f, ivs); });
    acc.add(an.results());
  });
  fmt::memory_buffer b;
  fmt::format_to(std::back_inserter(b),
                 "vmin,vmax,frames,defined,h_mean,h_min,h_max,I_mean,I_min,I_max,quasi_static,dense,gaseous,"
                 "undefined,n_flowing_mean,v_mean,theta_deg_mean,dh_dx_mean,dh_dx_min,dh_dx_max\n");
  for (const auto& r : acc.rows()) {
    put(b, r.interval.vmin);
    sep(b);
    put(b, r.interval.vmax);
    fmt::format_to(std::back_inserter(b), ",{},{},", r.frames, r.defined);
    for (const auto* v : {&r.h_mean, &r.h_min, &r.h_max, &r.i_mean, &r.i_min, &r.i_max}) {
      put(b, *v);
      sep(b);
    }
    for (double v : {r.frac_quasi_static, r.frac_dense, r.frac_gaseous, r.frac_undefined, r.n_flowing_mean}) {
      put(b, v);
      sep(b);
    }
    put(b, r.v_mean);
    sep(b);
    if (r.theta_mean) put(b, *r.theta_mean * 180.0 / kPi);
    sep(b);
    put(b, r.slope_mean);
    sep(b);
    put(b, r.slope_min);
    sep(b);
    put(b, r.slope_max);
    b.push_back('\n');
  }
  out.write(b);
  out.commit();
}

}  // namespace

void register_sweep(CLI::App& app) {
  auto o = std::make_shared<Common>();
  auto* c = app.add_subcommand(
      "sweep",
      "Per interval over all frames: time-mean/min/max of h and I, fraction of frames quasi-static/dense/gaseous/"
      "undefined (Fig. 13), and dh/dx' (thickness change along the flow)");
  c->add_option(
       "FILE", o->files,
       "Snapshot files or directories, one series in time order: our run files (.h5), LIGGGHTS/LAMMPS dumps, EDEM CSV")
      ->required();
  add_reader_options(c, *o);
  add_setup_options(c, *o);
  add_window_options(c, o->window);
  add_layer_options(c, *o, true);
  c->add_option("--out", o->out, "Output CSV (default: stdout); written to FILE.partial and renamed on success");
  c->add_flag("--quiet", o->quiet, "No progress lines on stderr");
  c->footer(
      "CSV columns (units): vmin, vmax [normalised speed, 1], frames, defined [frames], h_mean, h_min, h_max [m], "
      "I_mean, I_min, I_max [1], quasi_static, dense, gaseous, undefined [fraction of frames], n_flowing_mean "
      "[particles], v_mean [m/s], theta_deg_mean [deg], dh_dx_mean, dh_dx_min, dh_dx_max [m/m]. doc/analysis.md\n");
  c->callback([o] { run_sweep(*o); });
}

}  // namespace fl::tools
