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
  const std::string& file = o.files.front();
  auto reader = io::open_frames(file, read_options(o));
  const long want = frame_index.value_or(0);
  auto pick = time ? fa::FramePick::nearest(*time) : fa::FramePick::at_index(want);
  fa::Frame f;
  while (reader->next(f) && pick.offer(f)) {
  }
  if (!pick.found()) {
    const long k = pick.seen();
    if (k == 0) throw InputError(file, 0, "", "holds no frames");
    throw InputError(file, 0, "--frame", fmt::format("the file has only {} frames (0..{})", k, k - 1),
                     std::to_string(want));
  }
  fa::Frame& best = pick.frame();
  apply_setup(o, best.setup, file);
  fa::FlowingView v;
  with_file_context(file, [&] { v = fa::flowing_view(best, ivs.front(), lo); });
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
    std::fprintf(stderr, "flowlayer quiver: frame at t = %.9g s, %zu of %zu particles flowing in [%g, %g]\n", best.time,
                 n, best.size(), ivs.front().vmin, ivs.front().vmax);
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
  c->add_option("FILE", o->files, "Snapshot file")->required()->expected(1);
  c->add_option("--interval", *interval, "Normalised-speed interval a-b (default 0.1-1.0)");
  auto* fo = c->add_option("--frame", *frame, "Frame index, 0-based (default 0)");
  auto* to = c->add_option("--time", *time, "[s] the frame nearest to this time");
  fo->excludes(to);
  to->excludes(fo);
  add_reader_options(c, *o);
  add_setup_options(c, *o);
  add_layer_options(c, *o, false);
  c->add_option("--out", o->out, "Output CSV (default: stdout); written to FILE.partial and renamed on success");
  c->add_flag("--quiet", o->quiet, "No summary line on stderr");
  c->callback([o, interval, frame, time] { run_quiver(*o, *interval, *frame, *time); });
}

}  // namespace fl::tools
