// flowlayer CLI — `inspect`: the healthy-run check, per frame the mean and largest speed and the
// largest spin with the particles' ids; --speed-limit makes an ejection an exit status.
#include "analysis/frame_stats.hpp"
#include "tools/analysis_options.hpp"
#include "tools/commands.hpp"

#include <fmt/format.h>

#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

namespace fl::tools {
namespace {

namespace fa = fl::analysis;

void run_inspect(const Common& o, std::optional<double> speed_limit) {
  if (speed_limit && !(*speed_limit > 0.0))
    throw InputError(kCmdLine, 0, "--speed-limit", "must be > 0 m/s", std::to_string(*speed_limit));
  Output out(o.out);
  fmt::memory_buffer b;
  fmt::format_to(std::back_inserter(b),
                 "file,frame,time,particles,mean_speed,max_speed,id_fastest,max_spin,id_fastest_spin\n");
  double worst = 0.0, worst_t = 0.0;
  std::int64_t worst_id = -1;
  std::string worst_file;
  long frames = 0, over = 0;
  bool steps = false;
  auto reader = open_inputs(o);
  fa::Frame f;
  std::string file;
  long k = 0;
  while (reader->next(f)) {
    if (reader->path().string() != file) k = 0;  // the frame index counts within its file
    file = reader->path().string();
    steps = steps || f.time_in_steps;
    const fa::FrameSpeeds s = fa::frame_speeds(f);
    fmt::format_to(std::back_inserter(b), "{},{},", file, k);
    put(b, f.time);
    fmt::format_to(std::back_inserter(b), ",{},", f.size());
    put(b, s.mean_speed);
    sep(b);
    put(b, s.max_speed);
    fmt::format_to(std::back_inserter(b), ",{},", s.id_fastest);
    if (s.max_spin) {
      put(b, *s.max_spin);
      fmt::format_to(std::back_inserter(b), ",{}\n", s.id_fastest_spin);
    } else {
      fmt::format_to(std::back_inserter(b), ",\n");
    }
    if (s.max_speed > worst) {
      worst = s.max_speed;
      worst_t = f.time;
      worst_id = s.id_fastest;
      worst_file = file;
    }
    if (speed_limit && s.max_speed > *speed_limit) ++over;
    ++k;
    ++frames;
  }
  if (steps) note_time_in_steps("inspect", o.quiet);
  out.write(b);
  out.commit();
  if (!o.quiet)
    std::fprintf(stderr, "flowlayer inspect: %ld frames; fastest particle %.4g m/s (id %lld, t = %.6g%s, %s)\n", frames,
                 worst, static_cast<long long>(worst_id), worst_t, steps ? "" : " s", worst_file.c_str());
  if (over > 0) {
    std::fprintf(stderr, "flowlayer inspect: %ld of %ld frames have a particle faster than --speed-limit %g m/s\n",
                 over, frames, *speed_limit);
    throw CLI::RuntimeError(1);
  }
}

}  // namespace

void register_inspect(CLI::App& app) {
  auto o = std::make_shared<Common>();
  auto limit = std::make_shared<std::optional<double>>();
  auto* c = app.add_subcommand(
      "inspect",
      "Healthy-run check per frame: CSV file,frame,time,particles,mean_speed,max_speed,id_fastest,max_spin,"
      "id_fastest_spin (an ejected particle shows as a max_speed far above the setup's speeds)");
  c->add_option("FILE", o->files,
                "Snapshot files or directories, one series in time order: our run files (.h5), LIGGGHTS/LAMMPS dumps, "
                "EDEM CSV")
      ->required();
  add_reader_options(c, *o);
  c->add_option("--speed-limit", *limit, "[m/s] exit with status 1 if any frame has a particle faster than this");
  c->add_option("--out", o->out, "Output CSV (default: stdout); written to FILE.partial and renamed on success");
  c->add_flag("--quiet", o->quiet, "No summary line on stderr");
  c->footer(
      "CSV columns (units): file [path], frame [index in its file], time [s; TIMESTEP step number for a dump read "
      "without --dt], particles [count], mean_speed, max_speed [m/s], id_fastest [particle id], max_spin [rad/s], "
      "id_fastest_spin [particle id]. doc/analysis.md\n");
  c->callback([o, limit] { run_inspect(*o, *limit); });
}

}  // namespace fl::tools
