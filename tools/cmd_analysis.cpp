// flowlayer CLI — the analysis verbs: layer, quiver, sweep (Algorithm 1 over snapshot files) and
// regime (drum Froude numbers and regimes). Output formats and options: doc/analysis.md.
#include "analysis/io/error.hpp"
#include "analysis/io/reader.hpp"
#include "analysis/layer.hpp"
#include "analysis/regimes.hpp"
#include "tools/cli_util.hpp"
#include "tools/commands.hpp"

#include <fmt/format.h>

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

namespace fl::tools {
namespace {

namespace fs = std::filesystem;
namespace fa = fl::analysis;

constexpr double kPi = 3.14159265358979323846;

// ---------------------------------------------------------------------------------------------
// Output: stdout, or FILE written as FILE.partial and renamed onto FILE only on success.

class Output {
 public:
  explicit Output(const std::string& path) : path_(path) {
    if (path_.empty() || path_ == "-") {
      file_ = stdout;
      return;
    }
    partial_ = path_ + ".partial";
    file_ = std::fopen(partial_.c_str(), "wb");
    if (file_ == nullptr) throw InputError(partial_, 0, "--out", "cannot open for writing");
  }
  Output(const Output&) = delete;
  Output& operator=(const Output&) = delete;
  ~Output() {
    if (file_ != nullptr && file_ != stdout) {
      std::fclose(file_);
      std::error_code ec;
      fs::remove(partial_, ec);  // failed run: the partial file goes, FILE stays as it was
    }
  }
  void write(const fmt::memory_buffer& buf) {
    if (buf.size() != 0 && std::fwrite(buf.data(), 1, buf.size(), file_) != buf.size()) {
      throw std::runtime_error("cannot write " + (partial_.empty() ? std::string("stdout") : partial_));
    }
  }
  /// Flush and move into place.
  void commit() {
    if (file_ == stdout) {
      std::fflush(stdout);
      return;
    }
    const bool ok = std::fflush(file_) == 0 && std::ferror(file_) == 0;
    std::fclose(file_);
    file_ = nullptr;
    std::error_code ec;
    if (!ok) {
      fs::remove(partial_, ec);
      throw std::runtime_error("cannot write " + partial_);
    }
    fs::rename(partial_, path_, ec);
    if (ec) {
      fs::remove(partial_, ec);
      throw std::runtime_error("cannot move " + partial_ + " onto " + path_ + ": " + ec.message());
    }
  }

 private:
  std::string path_;
  std::string partial_;
  std::FILE* file_ = nullptr;
};

// ---------------------------------------------------------------------------------------------
// Formatting: numbers with 9 significant digits; an undefined value is an empty field.

void put(fmt::memory_buffer& b, double v) { fmt::format_to(std::back_inserter(b), "{:.9g}", v); }
void put(fmt::memory_buffer& b, const std::optional<double>& v) {
  if (v) put(b, *v);
}
void sep(fmt::memory_buffer& b) { b.push_back(','); }

/// CSV field: quoted when it holds a comma or a quote.
std::string csv_field(std::string_view s) {
  if (s.find_first_of(",\"\n") == std::string_view::npos) return std::string(s);
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

// ---------------------------------------------------------------------------------------------
// Parsing of option values

std::vector<double> parse_list(const std::string& text, const std::string& option) {
  std::vector<double> out;
  std::size_t pos = 0;
  while (true) {
    const std::size_t comma = text.find(',', pos);
    std::string item = text.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    while (!item.empty() && item.front() == ' ') item.erase(item.begin());
    while (!item.empty() && item.back() == ' ') item.pop_back();
    out.push_back(parse_number(item, option));
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Options shared by layer, quiver and sweep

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

void add_reader_options(CLI::App* c, Common& o) {
  c->add_option("--format", o.format, "Input format: auto, run, liggghts, edem")
      ->check(CLI::IsMember({"auto", "run", "hdf5", "liggghts", "lammps", "dump", "edem", "csv"}))
      ->default_str("auto");
  c->add_option("--density", o.density, "[kg/m^3] particle density for dumps/CSV without a mass column");
  c->add_option("--dt", o.dt, "[s] LIGGGHTS/LAMMPS time step: frame time = TIMESTEP * dt");
  c->add_option("--length-scale", o.length_scale, "[m per file unit] for dumps/CSV in other units (1e-3 for mm)");
}

void add_setup_options(CLI::App* c, Common& o) {
  c->add_option("--setup", o.setup,
                "Setup filter: drum (Vx>=0, Vz<=0, inside 0.95 R), ledge (retained side of the edge), "
                "incline or generic (none). Default: the setup stored in the file, else generic")
      ->check(CLI::IsMember({"drum", "ledge", "incline", "generic"}));
  c->add_option("--drum-radius", o.drum_radius, "[m] drum inner radius (implies --setup drum)");
  c->add_option("--drum-center", o.drum_center, "[m] drum axis position X,Z (default 0,0; implies --setup drum)");
  c->add_option("--ledge-x", o.ledge_x,
                "[m] position of the ledge edge on the ledge axis (the paper's Q_ledge,x; implies --setup ledge)");
  c->add_option("--ledge-axis", o.ledge_axis, "Axis across which the ledge edge lies: x, y or z (default y)")
      ->check(CLI::IsMember({"x", "y", "z"}));
  c->add_option("--ledge-sign", o.ledge_sign,
                "Retained side: +1 keeps P[axis] > edge, -1 keeps P[axis] < edge (default +1)")
      ->check(CLI::IsMember({-1, 1}));
  c->add_option("--gravity", o.gravity, "[m/s^2] gravity magnitude for eq. 14 (default: file setup, else 9.81)");
  c->add_option("--plane", o.plane, "Flow plane: auto (yz for ledge, else xz), xz or yz")
      ->check(CLI::IsMember({"auto", "xz", "yz"}))
      ->default_str("auto");
}

void add_layer_options(CLI::App* c, Common& o, bool with_intervals) {
  if (with_intervals) {
    c->add_option("--intervals", o.intervals,
                  "Normalised-speed intervals: 'all' (the 55 intervals a<b on the 0.1 grid) or a list "
                  "'0.1-1.0,0.3-0.7'")
        ->default_str("all");
  }
  auto* bins = c->add_option("--bins", o.bins, "Bin widths in mean diameters of the flowing set (default 1,2,3,4,5)");
  auto* bins_m = c->add_option("--bins-m", o.bins_m, "Bin widths in metres, e.g. 0.002,0.004");
  bins->excludes(bins_m);
  bins_m->excludes(bins);
  c->add_option("--speed", o.speed, "Mean speed V: inplane (projected on the flow plane, default) or 3d")
      ->check(CLI::IsMember({"inplane", "3d"}))
      ->default_str("inplane");
  c->add_option("--normalise", o.normalise,
                "Speed that is normalised and selected: 3d (Algorithm 1, default) or inplane (Appendix D prose)")
      ->check(CLI::IsMember({"3d", "inplane"}))
      ->default_str("3d");
  c->add_option("--wall-fraction", o.wall_fraction, "Drum filter: keep distance from the axis < F * R (default 0.95)");
  c->add_option("--quasi-static-below", o.qs_below, "Regime bound: quasi-static for I below (default 1e-3)");
  c->add_option("--gaseous-above", o.gas_above, "Regime bound: gaseous for I above (default 0.3)");
}

fa::LayerOptions layer_options(const Common& o) {
  fa::LayerOptions lo;
  if (!o.bins.empty()) {
    lo.bin_widths = parse_list(o.bins, "--bins");
    lo.bins_in_diameters = true;
  } else if (!o.bins_m.empty()) {
    lo.bin_widths = parse_list(o.bins_m, "--bins-m");
    lo.bins_in_diameters = false;
  }
  for (double w : lo.bin_widths) {
    if (!(w > 0.0))
      throw InputError(kCmdLine, 0, o.bins.empty() ? "--bins-m" : "--bins", "bin widths must be > 0",
                       fmt::format("{}", w));
  }
  lo.mean_speed = o.speed == "3d" ? fa::SpeedMeasure::Full3D : fa::SpeedMeasure::InPlane;
  lo.normalise_by = o.normalise == "inplane" ? fa::SpeedMeasure::InPlane : fa::SpeedMeasure::Full3D;
  lo.plane = o.plane == "xz" ? fa::FlowPlane::XZ : (o.plane == "yz" ? fa::FlowPlane::YZ : fa::FlowPlane::Auto);
  if (o.wall_fraction) {
    if (!(*o.wall_fraction > 0.0 && *o.wall_fraction <= 1.0)) {
      throw InputError(kCmdLine, 0, "--wall-fraction", "must lie in (0, 1]", fmt::format("{}", *o.wall_fraction));
    }
    lo.drum_wall_fraction = *o.wall_fraction;
  }
  if (o.qs_below) lo.bounds.quasi_static_below = *o.qs_below;
  if (o.gas_above) lo.bounds.gaseous_above = *o.gas_above;
  try {
    lo.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(kCmdLine, 0, "--quasi-static-below/--gaseous-above", e.what());
  }
  return lo;
}

io::ReadOptions read_options(const Common& o) {
  io::ReadOptions r;
  r.format = io::parse_format(o.format);
  if (o.density) {
    if (!(*o.density > 0.0)) throw InputError(kCmdLine, 0, "--density", "must be > 0", fmt::format("{}", *o.density));
    r.density = o.density;
  }
  if (o.dt) {
    if (!(*o.dt > 0.0)) throw InputError(kCmdLine, 0, "--dt", "must be > 0", fmt::format("{}", *o.dt));
    r.timestep = o.dt;
  }
  if (o.length_scale) {
    if (!(*o.length_scale > 0.0)) {
      throw InputError(kCmdLine, 0, "--length-scale", "must be > 0", fmt::format("{}", *o.length_scale));
    }
    r.length_scale = *o.length_scale;
  }
  return r;
}

/// The command-line setup options applied over the setup stored with the frame.
void apply_setup(const Common& o, fa::SetupMeta& s, const std::string& file) {
  std::string kind = o.setup;
  if (kind.empty() && (o.drum_radius || !o.drum_center.empty())) kind = "drum";
  if (kind.empty() && o.ledge_x) kind = "ledge";
  if (!kind.empty()) s.kind = kind;
  if (o.drum_radius) s.drum_radius = *o.drum_radius;
  if (!o.drum_center.empty()) {
    const auto xz = parse_list(o.drum_center, "--drum-center");
    if (xz.size() != 2) throw InputError(kCmdLine, 0, "--drum-center", "expected X,Z", o.drum_center);
    s.drum_center_x = xz[0];
    s.drum_center_z = xz[1];
  }
  if (o.ledge_x) s.ledge_position = *o.ledge_x;
  if (!o.ledge_axis.empty()) s.ledge_axis = o.ledge_axis == "x" ? 0 : (o.ledge_axis == "y" ? 1 : 2);
  if (o.ledge_sign) s.ledge_sign = *o.ledge_sign;
  if (o.gravity) {
    if (!(*o.gravity > 0.0)) throw InputError(kCmdLine, 0, "--gravity", "must be > 0", fmt::format("{}", *o.gravity));
    s.gravity = *o.gravity;
  }
  if (s.kind == "drum" && !(std::isfinite(s.drum_radius) && s.drum_radius > 0.0)) {
    throw InputError(file, 0, "--drum-radius",
                     "the drum filter needs the drum radius: the file's setup has none, give --drum-radius");
  }
  if (s.kind != "drum" && s.kind != "ledge" && s.kind != "incline" && s.kind != "generic") {
    throw InputError(file, 0, "setup kind", "unknown setup kind; give --setup drum|ledge|incline|generic", s.kind);
  }
}

/// Periodic progress lines on stderr (frames done / total) once the work takes a while.
class FrameProgress {
 public:
  FrameProgress(std::string verb, long total, bool quiet)
      : verb_(std::move(verb)), total_(total), quiet_(quiet), start_(std::chrono::steady_clock::now()), last_(start_) {}
  void tick(long done) {
    if (quiet_) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::seconds(2)) return;
    last_ = now;
    printed_ = true;
    print(done);
  }
  void finish(long done) {
    if (printed_ && !quiet_) print(done);
  }

 private:
  void print(long done) const {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (total_ > 0) {
      std::fprintf(stderr, "flowlayer %s: %ld/%ld frames (%.0f s)\n", verb_.c_str(), done, total_, s);
    } else {
      std::fprintf(stderr, "flowlayer %s: %ld frames (%.0f s)\n", verb_.c_str(), done, s);
    }
  }
  std::string verb_;
  long total_;
  bool quiet_;
  bool printed_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

/// Open every file first (so a missing or unreadable file fails before any work), then stream.
struct Inputs {
  std::vector<std::unique_ptr<io::FrameReader>> readers;
  long total = 0;  ///< frames, or -1 when a reader cannot tell
};
Inputs open_inputs(const Common& o) {
  Inputs in;
  const io::ReadOptions ro = read_options(o);
  for (const auto& f : o.files) {
    in.readers.push_back(io::open_frames(f, ro));
    const long n = in.readers.back()->frame_count();
    in.total = (in.total < 0 || n < 0) ? -1 : in.total + n;
  }
  return in;
}

/// Run `fn(frame, file)` on every frame of every file, with progress and setup overrides.
template <class Fn>
long for_each_frame(const Common& o, const char* verb, Fn&& fn) {
  Inputs in = open_inputs(o);
  FrameProgress progress(verb, in.total, o.quiet);
  long done = 0;
  fa::Frame frame;
  for (std::size_t k = 0; k < in.readers.size(); ++k) {
    const std::string file = o.files[k];
    long in_file = 0;
    while (in.readers[k]->next(frame)) {
      apply_setup(o, frame.setup, file);
      fn(frame, file);
      ++done;
      ++in_file;
      progress.tick(done);
    }
    if (in_file == 0) throw InputError(file, 0, "", "holds no frames");
  }
  progress.finish(done);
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

void report_undefined(const char* verb, const std::map<fa::Undefined, long>& counts, long rows, bool have_reason) {
  long total = 0;
  for (const auto& [u, n] : counts) total += n;
  if (total == 0) return;
  std::string detail;
  for (const auto& [u, n] : counts) {
    if (!detail.empty()) detail += "; ";
    detail += fmt::format("{}: {}", fa::describe(u), n);
  }
  std::fprintf(stderr, "flowlayer %s: %ld of %ld rows have regime 'undefined' (%s)%s\n", verb, total, rows,
               detail.c_str(), have_reason ? "" : "; --reason adds a reason column");
}

// ---------------------------------------------------------------------------------------------
// layer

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

// ---------------------------------------------------------------------------------------------
// sweep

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

// ---------------------------------------------------------------------------------------------
// quiver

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
  fa::Frame f;
  fa::Frame best;
  bool found = false;
  long k = 0;
  const long want = frame_index.value_or(0);
  double best_dt = INFINITY;
  while (reader->next(f)) {
    if (time) {
      const double d = std::abs(f.time - *time);
      if (d < best_dt) {
        best_dt = d;
        best = f;
        found = true;
      }
    } else if (k == want) {
      best = std::move(f);
      found = true;
      break;
    }
    ++k;
  }
  if (!found) {
    if (k == 0) throw InputError(file, 0, "", "holds no frames");
    throw InputError(file, 0, "--frame", fmt::format("the file has only {} frames (0..{})", k, k - 1),
                     std::to_string(want));
  }
  apply_setup(o, best.setup, file);
  fa::FlowingView v;
  with_file_context(file, [&] { v = fa::flowing_view(best, ivs.front(), lo); });
  const char* ax = v.axis1 == 0 ? "x" : "y";
  Output out(o.out);
  fmt::memory_buffer b;
  fmt::format_to(std::back_inserter(b), "id,{0},z,v{0},vz,v_norm,flowing\n", ax);
  for (std::size_t i = 0; i < best.size(); ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    fmt::format_to(std::back_inserter(b), "{},", best.id[i]);
    put(b, best.position(r, v.axis1));
    sep(b);
    put(b, best.position(r, v.axis2));
    sep(b);
    put(b, best.velocity(r, v.axis1));
    sep(b);
    put(b, best.velocity(r, v.axis2));
    sep(b);
    put(b, v.v_norm[i]);
    fmt::format_to(std::back_inserter(b), ",{}\n", static_cast<int>(v.flowing[i]));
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

// ---------------------------------------------------------------------------------------------
// inspect: the healthy-run check (fastest and fastest-spinning particle per frame)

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
  for (const std::string& file : o.files) {
    auto reader = io::open_frames(file, read_options(o));
    fa::Frame f;
    long k = 0;
    while (reader->next(f)) {
      double vmax = 0.0, vsum = 0.0, wmax = 0.0;
      std::int64_t id_v = -1, id_w = -1;
      for (std::size_t i = 0; i < f.size(); ++i) {
        const auto r = static_cast<Eigen::Index>(i);
        const double v = f.velocity.row(r).norm();
        vsum += v;
        if (v > vmax) {
          vmax = v;
          id_v = f.id[i];
        }
        if (f.angular_velocity) {
          const double w = f.angular_velocity->row(r).norm();
          if (w > wmax) {
            wmax = w;
            id_w = f.id[i];
          }
        }
      }
      fmt::format_to(std::back_inserter(b), "{},{},", file, k);
      put(b, f.time);
      fmt::format_to(std::back_inserter(b), ",{},", f.size());
      put(b, f.size() > 0 ? vsum / static_cast<double>(f.size()) : 0.0);
      sep(b);
      put(b, vmax);
      fmt::format_to(std::back_inserter(b), ",{},", id_v);
      if (f.angular_velocity) {
        put(b, wmax);
        fmt::format_to(std::back_inserter(b), ",{}\n", id_w);
      } else {
        fmt::format_to(std::back_inserter(b), ",\n");
      }
      if (vmax > worst) {
        worst = vmax;
        worst_t = f.time;
        worst_id = id_v;
        worst_file = file;
      }
      if (speed_limit && vmax > *speed_limit) ++over;
      ++k;
      ++frames;
    }
    if (k == 0) throw InputError(file, 0, "", "holds no frames");
  }
  out.write(b);
  out.commit();
  if (!o.quiet)
    std::fprintf(stderr, "flowlayer inspect: %ld frames; fastest particle %.4g m/s (id %lld, t = %.6g s, %s)\n", frames,
                 worst, static_cast<long long>(worst_id), worst_t, worst_file.c_str());
  if (over > 0) {
    std::fprintf(stderr, "flowlayer inspect: %ld of %ld frames have a particle faster than --speed-limit %g m/s\n",
                 over, frames, *speed_limit);
    throw CLI::RuntimeError(1);
  }
}

// ---------------------------------------------------------------------------------------------
// regime

struct RegimeArgs {
  double diameter = 0.0;
  std::string rpm;
  double dv = 0.0;
  double sphericity = 1.0;
  std::string band = "0.5,2";
  double gravity = 9.81;
  bool fill_below = false;
  std::string out;
};

void run_regime(const RegimeArgs& a) {
  fa::DrumInput in;
  in.diameter = a.diameter;
  in.d_v = a.dv;
  in.sphericity = a.sphericity;
  in.gravity = a.gravity;
  in.fill_below_0_1 = a.fill_below;
  const auto band = parse_list(a.band, "--band");
  if (band.size() != 2) throw InputError(kCmdLine, 0, "--band", "expected LO,HI (multiples of omega_c)", a.band);
  in.band_lo = band[0];
  in.band_hi = band[1];
  try {
    in.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(kCmdLine, 0, "regime", e.what());
  }
  const auto rpms = parse_list(a.rpm, "--rpm");
  for (double r : rpms) {
    if (!(r > 0.0)) throw InputError(kCmdLine, 0, "--rpm", "rotating speeds must be > 0", fmt::format("{}", r));
  }
  Output out(a.out);
  fmt::memory_buffer b;
  fmt::format_to(std::back_inserter(b),
                 "rpm,omega_rad_s,Fr,Fr_mellmann,Fr_c,Fr_c_mellmann,omega_c_rad_s,rpm_c,band_lo_rpm,band_hi_rpm,"
                 "regime,mellmann,mellmann_ranges\n");
  for (double r : rpms) {
    const auto c = fa::classify_drum(fa::rpm_to_rad_s(r), in);
    for (double v : {r, c.omega, c.froude, c.froude_mellmann, c.froude_c, c.froude_c_mellmann, c.omega_c, c.rpm_c,
                     fa::rad_s_to_rpm(c.band_lo), fa::rad_s_to_rpm(c.band_hi)}) {
      put(b, v);
      sep(b);
    }
    std::string ranges;
    for (auto m : c.mellmann_candidates) ranges += (ranges.empty() ? "" : "|") + std::string(fa::to_string(m));
    fmt::format_to(std::back_inserter(b), "{},{},{}\n", fa::to_string(c.transition), fa::to_string(c.mellmann), ranges);
  }
  out.write(b);
  out.commit();
}

}  // namespace

void register_analysis_commands(CLI::App& app) {
  // layer -------------------------------------------------------------------------------------
  {
    auto o = std::make_shared<Common>();
    auto profile = std::make_shared<std::string>();
    auto* c = app.add_subcommand(
        "layer",
        "Algorithm 1 per frame and normalised-speed interval: CSV time,vmin,vmax,n_flowing,d_mean,v_mean,theta_deg,h,"
        "I,regime (I(t) and h(t) per interval)");
    c->add_option("FILE", o->files, "Snapshot files: our run files (.h5), LIGGGHTS/LAMMPS dumps, EDEM CSV")->required();
    add_reader_options(c, *o);
    add_setup_options(c, *o);
    add_layer_options(c, *o, true);
    c->add_option("--out", o->out, "Output CSV (default: stdout); written to FILE.partial and renamed on success");
    c->add_option("--profile", *profile,
                  "Also write the thickness profile t_k along the flow (median bin width) per frame and interval: "
                  "CSV time,vmin,vmax,bin_width,x_center,n,thickness");
    c->add_flag("--reason", o->reason, "Append a 'reason' column saying why a row is undefined");
    c->add_flag("--quiet", o->quiet, "No progress lines on stderr");
    c->callback([o, profile] { run_layer(*o, *profile); });
  }
  // sweep -------------------------------------------------------------------------------------
  {
    auto o = std::make_shared<Common>();
    auto* c = app.add_subcommand(
        "sweep",
        "Per interval over all frames: time-mean/min/max of h and I, fraction of frames quasi-static/dense/gaseous/"
        "undefined (Fig. 13), and dh/dx' (thickness change along the flow)");
    c->add_option("FILE", o->files, "Snapshot files")->required();
    add_reader_options(c, *o);
    add_setup_options(c, *o);
    add_layer_options(c, *o, true);
    c->add_option("--out", o->out, "Output CSV (default: stdout); written to FILE.partial and renamed on success");
    c->add_flag("--quiet", o->quiet, "No progress lines on stderr");
    c->callback([o] { run_sweep(*o); });
  }
  // quiver ------------------------------------------------------------------------------------
  {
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
  // inspect -----------------------------------------------------------------------------------
  {
    auto o = std::make_shared<Common>();
    auto limit = std::make_shared<std::optional<double>>();
    auto* c = app.add_subcommand(
        "inspect",
        "Healthy-run check per frame: CSV file,frame,time,particles,mean_speed,max_speed,id_fastest,max_spin,"
        "id_fastest_spin (an ejected particle shows as a max_speed far above the setup's speeds)");
    c->add_option("FILE", o->files, "Snapshot files: our run files (.h5), LIGGGHTS/LAMMPS dumps, EDEM CSV")->required();
    add_reader_options(c, *o);
    c->add_option("--speed-limit", *limit, "[m/s] exit with status 1 if any frame has a particle faster than this");
    c->add_option("--out", o->out, "Output CSV (default: stdout); written to FILE.partial and renamed on success");
    c->add_flag("--quiet", o->quiet, "No summary line on stderr");
    c->callback([o, limit] { run_inspect(*o, *limit); });
  }
  // regime ------------------------------------------------------------------------------------
  {
    auto a = std::make_shared<RegimeArgs>();
    auto* c = app.add_subcommand(
        "regime",
        "Rotating drum: Fr (eq. 15) and Mellmann's Fr^2, critical Fr_c and omega_c (eqs. 17-18), the rolling/"
        "transitional/cascading state and Mellmann's regime per rotating speed");
    c->add_option("--drum-diameter", a->diameter, "[m] drum inner diameter D")->required();
    c->add_option("--rpm", a->rpm, "Rotating speeds [rpm], e.g. 1,10,60")->required();
    c->add_option("--dv", a->dv, "[m] volume-equivalent particle diameter d_v")->required();
    c->add_option("--sphericity", a->sphericity, "Particle sphericity phi in (0, 1] (default 1)");
    c->add_option("--band", a->band, "Transitional band around omega_c as LO,HI multiples (default 0.5,2)");
    c->add_option("--gravity", a->gravity, "[m/s^2] (default 9.81)");
    c->add_flag("--fill-below-0.1", a->fill_below, "Fill degree below 0.1: allows Mellmann's slipping regime");
    c->add_option("--out", a->out, "Output CSV (default: stdout)");
    c->callback([a] { run_regime(*a); });
  }
}

}  // namespace fl::tools
