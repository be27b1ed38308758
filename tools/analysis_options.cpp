// flowlayer CLI — the shared plumbing of the analysis verbs (tools/analysis_options.hpp).
#include "tools/analysis_options.hpp"
#include "tools/option_checks.hpp"

#include <cmath>
#include <filesystem>
#include <system_error>

namespace fl::tools {

namespace fs = std::filesystem;
namespace fa = fl::analysis;

// ---------------------------------------------------------------------------------------------
// Output

Output::Output(const std::string& path) : path_(path) {
  if (path_.empty() || path_ == "-") {
    file_ = stdout;
    return;
  }
  partial_ = path_ + ".partial";
  file_ = std::fopen(partial_.c_str(), "wb");
  if (file_ == nullptr) throw InputError(partial_, 0, "--out", "cannot open for writing");
}

Output::~Output() {
  if (file_ != nullptr && file_ != stdout) {
    std::fclose(file_);
    std::error_code ec;
    fs::remove(partial_, ec);  // failed run: the partial file goes, FILE stays as it was
  }
}

void Output::write(const fmt::memory_buffer& buf) {
  if (buf.size() != 0 && std::fwrite(buf.data(), 1, buf.size(), file_) != buf.size()) {
    throw std::runtime_error("cannot write " + (partial_.empty() ? std::string("stdout") : partial_));
  }
}

void Output::commit() {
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

// ---------------------------------------------------------------------------------------------
// Formatting and parsing of option values

std::string csv_field(std::string_view s) {
  if (s.find_first_of(",\"\n") == std::string_view::npos) return std::string(s);
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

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
// Options shared by layer, quiver, sweep and inspect

void add_reader_options(CLI::App* c, Common& o) {
  c->add_option("--format", o.format, "Input format: auto, run, liggghts, edem")
      ->check(CLI::IsMember({"auto", "run", "hdf5", "liggghts", "lammps", "dump", "edem", "csv"}))
      ->default_str("auto");
  c->add_option("--density", o.density, "[kg/m^3] particle density for dumps/CSV without a mass column")
      ->check(positive_up_to(1e5, "a density in kg/m^3"));
  c->add_option("--dt", o.dt, "[s] LIGGGHTS/LAMMPS time step: frame time = TIMESTEP * dt")
      ->check(positive_up_to(1e3, "a time step in s"));
  c->add_option("--length-scale", o.length_scale, "[m per file unit] for dumps/CSV in other units (1e-3 for mm)")
      ->check(positive_up_to(1e6, "metres per file unit"));
}

void add_setup_options(CLI::App* c, Common& o) {
  c->add_option("--setup", o.setup,
                "Setup filter: drum (Vx>=0, Vz<=0, inside 0.95 R), ledge (retained side of the edge), "
                "incline or generic (none). Default: the setup stored in the file, else generic")
      ->check(CLI::IsMember({"drum", "ledge", "incline", "generic"}));
  c->add_option("--drum-radius", o.drum_radius, "[m] drum inner radius (implies --setup drum)")
      ->check(positive_up_to(1000, "a radius in m"));
  c->add_option("--drum-center", o.drum_center, "[m] drum axis position X,Z (default 0,0; implies --setup drum)");
  c->add_option("--ledge-x", o.ledge_x,
                "[m] position of the ledge edge on the ledge axis (the paper's Q_ledge,x; implies --setup ledge)");
  c->add_option("--ledge-axis", o.ledge_axis, "Axis across which the ledge edge lies: x, y or z (default y)")
      ->check(CLI::IsMember({"x", "y", "z"}));
  c->add_option("--ledge-sign", o.ledge_sign,
                "Retained side: +1 keeps P[axis] > edge, -1 keeps P[axis] < edge (default +1)")
      ->check(CLI::IsMember({-1, 1}));
  c->add_option("--gravity", o.gravity, "[m/s^2] gravity magnitude for eq. 14 (default: file setup, else 9.81)")
      ->check(positive_up_to(1000, "an acceleration in m/s^2"));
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
  c->add_option("--wall-fraction", o.wall_fraction, "Drum filter: keep distance from the axis < F * R (default 0.95)")
      ->check(positive_up_to(1, "a fraction of the radius"));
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
void apply_setup(const Common& o, fa::SetupMeta& s, const std::string& file, bool stored) {
  std::string kind = o.setup;
  if (kind.empty() && (o.drum_radius || !o.drum_center.empty())) kind = "drum";
  if (kind.empty() && o.ledge_x) kind = "ledge";
  if (kind.empty() && !stored) {
    throw InputError(file, 0, "--drum-radius",
                     "another code's file carries no setup: give --drum-radius R [--drum-center X,Z] for a drum (its "
                     "filter), --ledge-x M for a ledge, or --setup incline|generic (no filter)");
  }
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

void add_window_options(CLI::App* c, fa::TimeWindow& w) {
  c->add_option("--from", w.from, "[s] use the frames at or after this time (a dump needs --dt)");
  c->add_option("--to", w.to, "[s] use the frames at or before this time (a dump needs --dt)");
}

// ---------------------------------------------------------------------------------------------
// Per-frame loop

FrameProgress::FrameProgress(std::string verb, long total, bool quiet)
    : verb_(std::move(verb)), total_(total), quiet_(quiet), start_(std::chrono::steady_clock::now()), last_(start_) {}

void FrameProgress::tick(long done) {
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::seconds(2)) return;
  last_ = now;
  printed_ = true;
  print(done);
}

void FrameProgress::finish(long done) {
  if (printed_ && !quiet_) print(done);
}

void FrameProgress::print(long done) const {
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (total_ > 0) {
    std::fprintf(stderr, "flowlayer %s: %ld/%ld frames (%.0f s)\n", verb_.c_str(), done, total_, s);
  } else {
    std::fprintf(stderr, "flowlayer %s: %ld frames (%.0f s)\n", verb_.c_str(), done, s);
  }
}

std::unique_ptr<io::SeriesReader> open_inputs(const Common& o) { return io::open_series(o.files, read_options(o)); }

void note_time_in_steps(const char* verb, bool quiet) {
  if (quiet) return;
  std::fprintf(stderr,
               "flowlayer %s: the dump gives no time: the time column holds TIMESTEP step numbers, not seconds "
               "(give --dt S for seconds)\n",
               verb);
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

}  // namespace fl::tools
