// flowlayer CLI — what the analysis verbs (layer, sweep, quiver, inspect, regime) share: the
// reader, setup, time-window and Algorithm 1 options and their translation into library
// options, the per-frame loop over the input files as one series in time order with progress,
// and the CSV output (stdout, or FILE written as FILE.partial and renamed on success). Options
// and formats: doc/analysis.md.
#pragma once

#include "analysis/io/error.hpp"
#include "analysis/io/reader.hpp"
#include "analysis/io/series.hpp"
#include "analysis/layer.hpp"
#include "analysis/time_window.hpp"
#include "tools/cli_util.hpp"

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace fl::tools {

inline constexpr double kPi = 3.14159265358979323846;

/// stdout (path empty or "-"), or FILE written as FILE.partial and renamed onto FILE only by
/// commit(); a failed run removes the partial file and leaves FILE as it was.
class Output {
 public:
  explicit Output(const std::string& path);
  Output(const Output&) = delete;
  Output& operator=(const Output&) = delete;
  ~Output();
  void write(const fmt::memory_buffer& buf);
  /// Flush and move into place.
  void commit();

 private:
  std::string path_;
  std::string partial_;
  std::FILE* file_ = nullptr;
};

// Formatting: numbers with 9 significant digits; an undefined value is an empty field.
inline void put(fmt::memory_buffer& b, double v) { fmt::format_to(std::back_inserter(b), "{:.9g}", v); }
inline void put(fmt::memory_buffer& b, const std::optional<double>& v) {
  if (v) put(b, *v);
}
inline void sep(fmt::memory_buffer& b) { b.push_back(','); }

/// CSV field: quoted when it holds a comma, a quote or a newline.
std::string csv_field(std::string_view s);

/// Comma-separated numbers (spaces around items allowed); fl::InputError naming the option.
std::vector<double> parse_list(const std::string& text, const std::string& option);

/// The options of layer, sweep, quiver and inspect.
struct Common {
  std::vector<std::string> files;
  // reader
  std::string format = "auto";
  std::optional<double> density;
  std::optional<double> dt;
  std::optional<double> length_scale;
  // setup overrides (else: the setup metadata in the file)
  std::string setup;
  std::optional<double> drum_radius;
  std::string drum_center;
  std::optional<double> ledge_x;
  std::string ledge_axis;
  std::optional<int> ledge_sign;
  std::optional<double> gravity;
  std::string plane = "auto";
  // frames used
  analysis::TimeWindow window;
  // Algorithm 1
  std::string intervals = "all";
  std::string bins;
  std::string bins_m;
  std::string speed = "inplane";
  std::string normalise = "3d";
  std::optional<double> wall_fraction;
  std::optional<double> qs_below;
  std::optional<double> gas_above;
  // output
  std::string out;
  bool reason = false;
  bool quiet = false;
};

void add_reader_options(CLI::App* c, Common& o);                ///< --format, --density, --dt, --length-scale
void add_setup_options(CLI::App* c, Common& o);                 ///< --setup, --drum-*, --ledge-*, --gravity, --plane
void add_window_options(CLI::App* c, analysis::TimeWindow& w);  ///< --from, --to [s]
/// --intervals (when `with_intervals`), --bins/--bins-m, --speed, --normalise, --wall-fraction,
/// the regime bounds.
void add_layer_options(CLI::App* c, Common& o, bool with_intervals);

/// Algorithm 1's options from the command line; fl::InputError naming the option.
analysis::LayerOptions layer_options(const Common& o);
/// The reader's options from the command line; fl::InputError naming the option.
io::ReadOptions read_options(const Common& o);
/// The command-line setup options applied over the setup stored with the frame. A frame of
/// another code's file (`stored` false: no setup of its own) needs them: without any, an
/// fl::InputError naming --drum-radius, --ledge-x and --setup.
void apply_setup(const Common& o, analysis::SetupMeta& s, const std::string& file, bool stored);

/// Periodic progress lines on stderr (frames done / total) once the work takes a while.
class FrameProgress {
 public:
  FrameProgress(std::string verb, long total, bool quiet);
  void tick(long done);
  void finish(long done);

 private:
  void print(long done) const;
  std::string verb_;
  long total_;
  bool quiet_;
  bool printed_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

/// The input files as one series (io::SeriesReader: directories expanded, files in time order),
/// every file opened before any work.
std::unique_ptr<io::SeriesReader> open_inputs(const Common& o);

/// The stderr note of a verb whose time column holds step numbers (a dump without --dt).
void note_time_in_steps(const char* verb, bool quiet);

/// Run `fn(frame, file)` on every frame of the series inside --from/--to, with progress and
/// setup overrides. fl::InputError naming --from/--to when no frame lies in the window.
template <class Fn>
long for_each_frame(const Common& o, const char* verb, Fn&& fn) {
  o.window.validate();
  auto in = open_inputs(o);
  FrameProgress progress(verb, in->frame_count(), o.quiet);
  long done = 0, seen = 0;
  bool steps = false;
  analysis::Frame frame;
  while (in->next(frame)) {
    const std::string file = in->path().string();
    ++seen;
    progress.tick(seen);
    o.window.check_seconds(frame, file);
    if (!o.window.contains(frame.time)) continue;
    apply_setup(o, frame.setup, file, in->format() == io::Format::RunFile);
    steps = steps || frame.time_in_steps;
    fn(frame, file);
    ++done;
  }
  progress.finish(seen);
  if (done == 0) {
    throw InputError(in->path().string(), 0, "--from/--to",
                     fmt::format("none of the {} frames lies in the time window", seen));
  }
  if (steps) note_time_in_steps(verb, o.quiet);
  return done;
}

/// std::invalid_argument from the library (a setup the analysis cannot use) names the file.
template <class Fn>
void with_file_context(const std::string& file, Fn&& fn) {
  try {
    fn();
  } catch (const std::invalid_argument& e) {
    throw InputError(file, 0, "setup", e.what());
  }
}

/// The stderr line counting the rows whose regime is undefined, by reason (nothing when none).
void report_undefined(const char* verb, const std::map<analysis::Undefined, long>& counts, long rows, bool have_reason);

}  // namespace fl::tools
