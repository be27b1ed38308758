// flowlayer CLI — `layer`: Algorithm 1 per frame and normalised-speed interval (h, V, theta, d, I,
// regime per row) and the thickness profile along the flow. Output format: doc/analysis.md.
#include "analysis/layer.hpp"
#include "tools/analysis_options.hpp"
#include "tools/commands.hpp"

#include <fmt/format.h>

#include <map>
#include <memory>
#include <string>

namespace fl::tools {
namespace {

namespace fa = fl::analysis;

void run_layer(const Common& o, const std::string& profile_path) {
  const fa::LayerOptions lo0 = layer_options(o);
  fa::LayerOptions lo = lo0;
  lo.keep_profiles = !profile_path.empty();
  const auto ivs = parse_interval_list(o.intervals, "--intervals");
  fa::LayerAnalysis an(lo);
  Output out(o.out);
  std::unique_ptr<Output> prof;
  if (!profile_path.empty()) prof = std::make_unique<Output>(profile_path);
  fmt::memory_buffer b;
  fmt::format_to(std::back_inserter(b), "time,vmin,vmax,n_flowing,d_mean,v_mean,theta_deg,h,I,regime{}\n",
                 o.reason ? ",reason" : "");
  fmt::memory_buffer pb;
  if (prof) fmt::format_to(std::back_inserter(pb), "time,vmin,vmax,bin_width,x_center,n,thickness\n");
  std::map<fa::Undefined, long> undefined;
  long rows = 0;
  for_each_frame(o, "layer", [&](const fa::Frame& f, const std::string& file) {
    with_file_context(file, [&] { an.compute(f, ivs); });
    for (const auto& r : an.results()) {
      put(b, f.time);
      sep(b);
      put(b, r.interval.vmin);
      sep(b);
      put(b, r.interval.vmax);
      fmt::format_to(std::back_inserter(b), ",{},", r.n_flowing);
      put(b, r.d_mean);
      sep(b);
      put(b, r.v_mean);
      sep(b);
      if (r.theta) put(b, *r.theta * 180.0 / kPi);
      sep(b);
      put(b, r.h);
      sep(b);
      put(b, r.inertial);
      sep(b);
      fmt::format_to(std::back_inserter(b), "{}", fa::to_string(r.regime));
      if (o.reason) {
        sep(b);
        fmt::format_to(std::back_inserter(b), "{}", csv_field(fa::describe(r.reason)));
      }
      b.push_back('\n');
      ++rows;
      if (!r.defined()) ++undefined[r.reason];
      if (prof) {
        for (const auto& bin : r.profile) {
          put(pb, f.time);
          sep(pb);
          put(pb, r.interval.vmin);
          sep(pb);
          put(pb, r.interval.vmax);
          sep(pb);
          put(pb, r.profile_width);
          sep(pb);
          put(pb, bin.x_center);
          fmt::format_to(std::back_inserter(pb), ",{},", bin.count);
          put(pb, bin.thickness);
          pb.push_back('\n');
        }
      }
    }
    if (b.size() > (1u << 20)) {
      out.write(b);
      b.clear();
    }
    if (prof && pb.size() > (1u << 20)) {
      prof->write(pb);
      pb.clear();
    }
  });
  out.write(b);
  if (prof) {
    prof->write(pb);
    prof->commit();
  }
  out.commit();
  report_undefined("layer", undefined, rows, o.reason);
}

}  // namespace

void register_layer(CLI::App& app) {
  auto o = std::make_shared<Common>();
  auto profile = std::make_shared<std::string>();
  auto* c = app.add_subcommand(
      "layer",
      "Algorithm 1 per frame and normalised-speed interval: CSV time,vmin,vmax,n_flowing,d_mean,v_mean,theta_deg,h,"
      "I,regime (I(t) and h(t) per interval)");
  c->add_option(
       "FILE", o->files,
       "Snapshot files or directories, one series in time order: our run files (.h5), LIGGGHTS/LAMMPS dumps, EDEM CSV")
      ->required();
  add_reader_options(c, *o);
  add_setup_options(c, *o);
  add_window_options(c, o->window);
  add_layer_options(c, *o, true);
  c->add_option("--out", o->out, "Output CSV (default: stdout); written to FILE.partial and renamed on success");
  c->add_option("--profile", *profile,
                "Also write the thickness profile t_k along the flow (median bin width) per frame and interval: "
                "CSV time,vmin,vmax,bin_width,x_center,n,thickness");
  c->add_flag("--reason", o->reason, "Append a 'reason' column saying why a row is undefined");
  c->add_flag("--quiet", o->quiet, "No progress lines on stderr");
  c->footer(
      "CSV columns (units): time [s; TIMESTEP step number for a dump read without --dt], vmin, vmax [normalised "
      "speed, 1], n_flowing [particles], d_mean [m], v_mean [m/s], theta_deg [deg, < 0 downward], h [m], I [1], "
      "regime [name: quasi-static|dense|gaseous|undefined], reason [text, with --reason]. --profile: time [s], vmin, "
      "vmax [1], "
      "bin_width [m], x_center [m], n [particles], thickness [m]. doc/analysis.md\n");
  c->callback([o, profile] { run_layer(*o, *profile); });
}

}  // namespace fl::tools
