// flowlayer CLI — `quiver`: per particle of one frame, in-plane position and velocity, normalised
// speed and flowing flag (Figs. 11-12). Output format: doc/analysis.md.
#include "analysis/frame_stats.hpp"
#include "analysis/layer.hpp"
#include "tools/analysis_options.hpp"
#include "tools/commands.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <memory>
#include <optional>
#include <string>

namespace fl::tools {
namespace {

namespace fa = fl::analysis;

void run_quiver(const Common& o, const std::string& interval, std::optional<long> frame_index,
                std::optional<double> time) {
  const fa::LayerOptions lo = layer_options(o);
  const auto ivs = parse_interval_list(interval, "--interval");
  if (ivs.size() != 1) throw InputError(kCmdLine, 0, "--interval", "expected one interval a-b", interval);
  if (frame_index && *frame_index < 0) {
    throw InputError(kCmdLine, 0, "--frame", "must be >= 0", std::to_string(*frame_index));
  }
  o.window.validate();
  auto reader = open_inputs(o);
  const long want = frame_index.value_or(0);
  auto pick = time ? fa::FramePick::nearest(*time) : fa::FramePick::at_index(want);
  std::string file = reader->path().string(), best_file;
  fa::Frame f;
  long in_window = 0;
  while (reader->next(f)) {
    file = reader->path().string();
    o.window.check_seconds(f, file);
    if (time && f.time_in_steps) throw InputError(file, 0, "--dt", fa::needs_seconds("--time [s]"));
    if (!o.window.contains(f.time)) continue;
    ++in_window;
    apply_setup(o, f.setup, file, reader->format() == io::Format::RunFile);
    const double t = f.time;
    const bool more = pick.offer(f);
    if (pick.found() && pick.frame().time == t) best_file = file;  // series times are distinct
    if (!more) break;
  }
  if (!pick.found()) {
    if (in_window == 0) throw InputError(file, 0, "--from/--to", "no frame lies in the time window");
    throw InputError(file, 0, "--frame",
                     fmt::format("the series has only {} frames (0..{}) in the window", in_window, in_window - 1),
                     std::to_string(want));
  }
  fa::Frame& best = pick.frame();
  fa::FlowingView v;
  with_file_context(best_file, [&] { v = fa::flowing_view(best, ivs.front(), lo); });
  const char* ax = v.axis1 == 0 ? "x" : "y";
  Output out(o.out);
  fmt::memory_buffer b;
  fmt::format_to(std::back_inserter(b), "id,{0},z,v{0},vz,v_norm,flowing\n", ax);
  for (const fa::QuiverRow& r : fa::quiver_rows(best, v)) {
    fmt::format_to(std::back_inserter(b), "{},", r.id);
    put(b, r.s);
    sep(b);
    put(b, r.z);
    sep(b);
    put(b, r.vs);
    sep(b);
    put(b, r.vz);
    sep(b);
    put(b, r.v_norm);
    fmt::format_to(std::back_inserter(b), ",{}\n", static_cast<int>(r.flowing));
  }
  out.write(b);
  out.commit();
  if (!o.quiet) {
    std::size_t n = 0;
    for (auto x : v.flowing) n += x;
    std::fprintf(stderr, "flowlayer quiver: frame at t = %.9g%s, %zu of %zu particles flowing in [%g, %g]\n", best.time,
                 best.time_in_steps ? " (step number; no --dt)" : " s", n, best.size(), ivs.front().vmin,
                 ivs.front().vmax);
  }
}

}  // namespace

void register_quiver(CLI::App& app) {
  auto o = std::make_shared<Common>();
  auto interval = std::make_shared<std::string>("0.1-1.0");
  auto frame = std::make_shared<std::optional<long>>();
  auto time = std::make_shared<std::optional<double>>();
  auto* c = app.add_subcommand(
      "quiver",
      "Per particle of one frame: in-plane position and velocity, normalised speed, flowing flag (Figs. 11-12)");
  c->add_option("FILE", o->files,
                "Snapshot files or directories, one series in time order (--frame counts the frames of the series "
                "inside --from/--to)")
      ->required();
  c->add_option("--interval", *interval, "Normalised-speed interval a-b (default 0.1-1.0)");
  auto* fo = c->add_option("--frame", *frame, "Frame index, 0-based (default 0)");
  auto* to = c->add_option("--time", *time, "[s] the frame nearest to this time");
  fo->excludes(to);
  to->excludes(fo);
  add_reader_options(c, *o);
  add_setup_options(c, *o);
  add_window_options(c, o->window);
  add_layer_options(c, *o, false);
  c->add_option("--out", o->out, "Output CSV (default: stdout); written to FILE.partial and renamed on success");
  c->add_flag("--quiet", o->quiet, "No summary line on stderr");
  c->footer(
      "CSV columns (units): id [particle id], x (ledge: y) and z [m], vx (ledge: vy) and vz [m/s], v_norm [speed / the "
      "frame's "
      "largest, 1], flowing [0|1]. doc/analysis.md\n");
  c->callback([o, interval, frame, time] { run_quiver(*o, *interval, *frame, *time); });
}

}  // namespace fl::tools
