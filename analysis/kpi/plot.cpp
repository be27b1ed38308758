// flowlayer — gnuplot driver (see plot.hpp, doc/plots.md).
#include "analysis/kpi/plot.hpp"

#include "analysis/io/error.hpp"
#include "analysis/kpi/csv_table.hpp"
#include "analysis/kpi/fit.hpp"
#include "analysis/kpi/plot_text.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

extern char** environ;

namespace fl::kpi {

namespace fs = std::filesystem;

std::string gp_string(const std::string& s) {
  std::string out = "'";
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\'') {
      out += "''";  // the only escape a single-quoted gnuplot string has
    } else if (c == '\n') {
      out += "\\n";  // shown, not obeyed: a line break would end the command
    } else if (c == '\r') {
      out += "\\r";
    } else if (u < 0x20 || u == 0x7f) {
      out += '?';
    } else {
      out += c;
    }
  }
  return out + "'";
}

namespace {

constexpr const char* kPackage = "gnuplot-nox";

}  // namespace

namespace detail {

std::string num(double v) { return std::isfinite(v) ? fmt::format("{:.9g}", v) : std::string("NaN"); }

std::string preamble(const std::string& verb, const fs::path& csv, const PlotOptions& o, const std::string& title) {
  std::string s = fmt::format("# flowlayer plot {}: generated from {}\n", verb, gp_string(csv.string()));
  s += script_head(o.format.value_or(ImageFormat::Png), o.width, o.height);
  s += fmt::format("set title {} noenhanced\n", gp_string(o.title.empty() ? title : o.title));
  return s;
}

}  // namespace detail

namespace {

using detail::num;
using detail::preamble;

/// Resolve a program name on PATH.
std::optional<fs::path> on_path(const std::string& name) {
  const char* p = std::getenv("PATH");
  if (p == nullptr) return std::nullopt;
  std::stringstream ss(p);
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    if (dir.empty()) continue;
    const fs::path c = fs::path(dir) / name;
    if (::access(c.c_str(), X_OK) == 0) return c;
  }
  return std::nullopt;
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw InputError(path.string(), 0, "--out", "cannot open for writing");
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Names in the output's directory that no user string reaches: gnuplot runs there and sees only
/// these, so a quote or a line break in the output path cannot become script text.
struct WorkNames {
  std::string png, script, log;
};
WorkNames work_names(const fs::path& image) {
  static std::atomic<unsigned> counter{0};
  const std::string stem = fmt::format(".flowlayer-plot-{}-{}", static_cast<long>(::getpid()), counter.fetch_add(1));
  const std::string ext = std::string(".") + format_name(format_of_extension(image).value_or(ImageFormat::Png));
  return {stem + ext + ".partial", stem + ".gp.partial", stem + ".log"};
}

/// Run gnuplot on `script` in directory `dir` with outfile = `png`; returns the wait status.
int run_gnuplot(const fs::path& gnuplot, const fs::path& dir, const WorkNames& n) {
  const std::string eval = "outfile=" + gp_string(n.png);
  const std::string gps = gnuplot.string();
  std::vector<char*> argv = {const_cast<char*>(gps.c_str()), const_cast<char*>("-e"), const_cast<char*>(eval.c_str()),
                             const_cast<char*>(n.script.c_str()), nullptr};
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addchdir_np(&fa, dir.c_str());
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, n.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, gps.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) {
    throw std::runtime_error("cannot run " + gps + ": " + std::strerror(rc) + " (Debian package '" + kPackage + "')");
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) break;
  }
  return status;
}

}  // namespace

PlotFiles render_script(const std::string& script, const fs::path& png) {
  const auto gp = find_gnuplot();
  if (!gp) {
    throw std::runtime_error(std::string("gnuplot was not found on PATH (or at $FLOWLAYER_GNUPLOT): install the Debian "
                                         "package '") +
                             kPackage + "' (sudo apt-get install " + kPackage + ")");
  }
  if (png.empty()) throw InputError("", 0, "--out", "no output image given");
  const fs::path dir = png.has_parent_path() ? png.parent_path() : fs::path(".");
  if (!fs::is_directory(dir)) {
    throw InputError(png.string(), 0, "--out", "the output directory does not exist", dir.string());
  }
  if (fs::is_directory(png)) throw InputError(png.string(), 0, "--out", "is a directory, not an image file name");
  PlotFiles f{png, fs::path(png.string() + ".gp")};
  const WorkNames n = work_names(png);
  std::error_code ec;
  const auto cleanup = [&] {
    for (const auto* name : {&n.png, &n.script, &n.log}) fs::remove(dir / *name, ec);
  };
  write_text(dir / n.script, script);
  int status = 0;
  try {
    status = run_gnuplot(fs::absolute(*gp), dir, n);
  } catch (...) {
    cleanup();
    throw;
  }
  const std::string msg = read_text(dir / n.log);
  const bool ok =
      WIFEXITED(status) && WEXITSTATUS(status) == 0 && fs::exists(dir / n.png) && fs::file_size(dir / n.png, ec) > 0;
  if (!ok) {
    cleanup();
    throw std::runtime_error(fmt::format("gnuplot failed on the script for {} ({}): {}", f.script.string(),
                                         WIFEXITED(status) ? fmt::format("exit {}", WEXITSTATUS(status)) : "killed",
                                         msg.empty() ? "no message" : msg));
  }
  fs::rename(dir / n.script, f.script);
  fs::rename(dir / n.png, png);
  fs::remove(dir / n.log, ec);
  return f;
}

std::optional<fs::path> find_gnuplot() {
  if (const char* e = std::getenv("FLOWLAYER_GNUPLOT"); e != nullptr && *e != '\0') {
    if (::access(e, X_OK) == 0) return fs::path(e);
    if (auto p = on_path(e)) return p;
    return std::nullopt;
  }
  return on_path("gnuplot");
}

// ---------------------------------------------------------------------------------------------
// quiver (Fig. 12)

namespace {

/// The reference speed: 1, 2 or 5 x 10^k, the largest not above v (v > 0).
double round_speed(double v) {
  const double p = std::pow(10.0, std::floor(std::log10(v)));
  for (const double m : {5.0, 2.0, 1.0})
    if (m * p <= v) return m * p;
  return p;
}

/// The drum's outline, the frame's time and the reference arrow (from x0, z0 [mm], along +x).
std::string quiver_decorations(const PlotOptions& o, double scale, double vmax, double x0, double z0) {
  std::string s;
  if (o.drum_radius) {
    s += fmt::format("set object 20 circle at first {},{} size first {} fs empty border lc rgb 'black' lw 1.5 front\n",
                     num(o.drum_center_x * 1e3), num(o.drum_center_z * 1e3), num(*o.drum_radius * 1e3));
  }
  if (o.time) s += fmt::format("set label 11 't = {} s' at graph 0.98, graph 0.96 right front\n", num(*o.time));
  const double vref = o.reference_speed ? *o.reference_speed : (vmax > 0.0 ? round_speed(vmax) : 0.0);
  if (vref > 0.0 && scale > 0.0) {
    const double len = vref * scale * 1e3;
    s += fmt::format("set arrow 10 from {0},{1} to {2},{1} head size 0.6,20 filled lw 1.5 lc rgb 'black' front\n",
                     num(x0), num(z0), num(x0 + len));
    s += fmt::format("set label 10 '{} m/s' at {},{} left offset character 1,0 front\n", num(vref), num(x0 + len),
                     num(z0));
  }
  return s;
}

}  // namespace

std::string quiver_script(const fs::path& csv, const PlotOptions& o) {
  const CsvTable t = read_csv_table(csv);
  if (t.header.size() < 7) {
    throw InputError(t.path, t.header_line, "",
                     "expected the columns of `flowlayer quiver`: id,x,z,vx,vz,v_norm,flowing");
  }
  // Column 1/3 are x (drum, incline) or y (ledge); column 2/4 are z.
  const std::string a = t.header[1];
  const std::size_t cx = t.column(a), cz = t.column("z"), cvx = t.column("v" + a), cvz = t.column("vz"),
                    cn = t.column("v_norm"), cf = t.column("flowing");
  struct P {
    double x, z, vx, vz, vn;
  };
  std::vector<P> still, flow;
  double xmin = INFINITY, xmax = -INFINITY, zmin = INFINITY, zmax = -INFINITY, vmax = 0.0;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    P p{t.number(r, cx), t.number(r, cz), t.number(r, cvx), t.number(r, cvz), t.number(r, cn)};
    const double fl = t.number(r, cf);
    if (fl != 0.0 && fl != 1.0) throw InputError(t.path, t.row_line[r], "flowing", "must be 0 or 1", t.rows[r][cf]);
    xmin = std::min(xmin, p.x);
    xmax = std::max(xmax, p.x);
    zmin = std::min(zmin, p.z);
    zmax = std::max(zmax, p.z);
    if (fl == 1.0) {
      vmax = std::max(vmax, std::hypot(p.vx, p.vz));
      flow.push_back(p);
    } else {
      still.push_back(p);
    }
  }
  if (still.empty() && flow.empty()) throw InputError(t.path, 0, "", "no data rows");
  if (o.drum_radius) {
    const double ax = o.drum_center_x, az = o.drum_center_z, r = *o.drum_radius;
    if (!(r > 0.0)) throw InputError("command line", 0, "--drum-radius", "must be > 0", num(r));
    xmin = std::min(xmin, ax - r);
    xmax = std::max(xmax, ax + r);
    zmin = std::min(zmin, az - r);
    zmax = std::max(zmax, az + r);
  }
  const double extent = std::max({xmax - xmin, zmax - zmin, 1e-9});
  const double scale = o.arrow_scale ? *o.arrow_scale : (vmax > 0.0 ? 0.06 * extent / vmax : 0.0);
  std::string s =
      preamble("quiver", csv, o,
               fmt::format("Flowing particles (arrows: v x {:.3g} s) and non-flowing particles (black)", scale));
  s += fmt::format("# non-flowing particles: {0} [mm], z [mm]\n$still << EOD\n", gp_string(a));
  for (const auto& p : still) s += fmt::format("{} {}\n", num(p.x * 1e3), num(p.z * 1e3));
  s += "EOD\n";
  s += fmt::format("# flowing particles: {0} [mm], z [mm], d{0} [mm], dz [mm] (v x scale), v_norm\n$flow << EOD\n",
                   gp_string(a));
  for (const auto& p : flow) {
    s += fmt::format("{} {} {} {} {}\n", num(p.x * 1e3), num(p.z * 1e3), num(p.vx * scale * 1e3),
                     num(p.vz * scale * 1e3), num(p.vn));
  }
  s += "EOD\n";
  s += fmt::format("set size ratio -1\nset xlabel {} noenhanced\nset ylabel 'z [mm]'\n", gp_string(a + " [mm]"));
  // A fixed view (autoscaling ignores the outline and the arrows): the data and the drum, with room
  // below for the reference arrow.
  s += fmt::format("set xrange [{}:{}]\nset yrange [{}:{}]\n", num((xmin - 0.05 * extent) * 1e3),
                   num((xmax + 0.05 * extent) * 1e3), num((zmin - 0.14 * extent) * 1e3),
                   num((zmax + 0.05 * extent) * 1e3));
  s += "set cbrange [0:1]\nset cblabel 'v/v_{max}'\n";
  s += "set key top left\n";
  s += quiver_decorations(o, scale, vmax, xmin * 1e3, (zmin - 0.08 * extent) * 1e3);
  std::string plot = "plot $still using 1:2 with points pt 7 ps 0.35 lc rgb 'black' title 'not flowing'";
  if (!flow.empty()) {
    plot += ", \\\n     $flow using 1:2:3:4:5 with vectors head size 0.6,20 filled lc palette lw 1.2 title 'flowing'";
  }
  s += plot + "\n";
  return s;
}

// ---------------------------------------------------------------------------------------------
// surface (profile of `flowlayer kpi drum --profile-out`)

namespace {

struct SurfaceAngle {
  double angle_deg = NAN, slope = NAN, intercept_mm = NAN;
};

/// The straight line through the averaged interface (x, z rows in m) and its angle, positive when
/// the surface descends toward +x: the `line [deg]` of `kpi drum` (doc/kpi.md).
SurfaceAngle surface_angle(const std::vector<std::array<double, 5>>& rows) {
  std::vector<double> x, z;
  for (const auto& q : rows) {
    x.push_back(q[0] * 1e3);
    z.push_back(q[1] * 1e3);
  }
  try {
    const LineFit f = fit_line(x, z);
    return {-std::atan(f.slope) * 180.0 / M_PI, f.slope, f.intercept};
  } catch (const std::invalid_argument&) {
    return {};  // fewer than two columns: no angle
  }
}

}  // namespace

std::string surface_script(const fs::path& csv, const PlotOptions& o) {
  const CsvTable t = read_csv_table(csv);
  const std::size_t cx = t.column("x_m"), cz = t.column("z_m"), cs = t.column("sigma_m");
  const auto crun = t.find_column("run");
  const auto ccub = t.find_column("z_cubic_m");
  const auto cpw = t.find_column("z_piecewise_m");
  std::map<long, std::vector<std::array<double, 5>>> runs;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const long run = crun ? std::lround(t.number(r, *crun)) : 0;
    const double sg = t.optional_number(r, cs).value_or(NAN);
    const double cu = ccub ? t.optional_number(r, *ccub).value_or(NAN) : NAN;
    const double pw = cpw ? t.optional_number(r, *cpw).value_or(NAN) : NAN;
    runs[run].push_back({t.number(r, cx), t.number(r, cz), sg, cu, pw});
  }
  if (runs.empty()) throw InputError(t.path, 0, "", "no data rows");
  std::string s = preamble("surface", csv, o, "Averaged free surface (band: +- sigma over the frames)");
  for (const auto& [run, rows] : runs) {
    s += fmt::format("# run {}: x [mm], z [mm], sigma [mm], cubic fit [mm], piecewise-linear fit [mm]\n$r{} << EOD\n",
                     run, run);
    for (const auto& q : rows) {
      s += fmt::format("{} {} {} {} {}\n", num(q[0] * 1e3), num(q[1] * 1e3), num(q[2] * 1e3), num(q[3] * 1e3),
                       num(q[4] * 1e3));
    }
    s += "EOD\n";
  }
  s += "set size ratio -1\nset xlabel 'x [mm]'\nset ylabel 'z [mm]'\nset key top right\n";
  std::string plot = "plot ";
  bool first = true;
  int k = 0;
  for (const auto& [run, rows] : runs) {
    const std::string tag = runs.size() > 1 ? fmt::format(" (run {})", run) : "";
    plot += first ? "" : ", \\\n     ";
    const SurfaceAngle line = surface_angle(rows);
    if (std::isfinite(line.angle_deg)) {
      s += fmt::format("set label {} 'angle of the line fit{}: {:.1f}°' at graph 0.02, graph {} left front\n", 30 + k,
                       tag, line.angle_deg, num(0.05 + 0.05 * k));
      plot +=
          fmt::format("$r{} using 1:({}+({})*$1) with lines dt 4 lw 1.5 lc {} title 'line fit{}: {:.1f}°', \\\n     ",
                      run, num(line.intercept_mm), num(line.slope), run + 1, tag, line.angle_deg);
    }
    ++k;
    plot += fmt::format(
        "{0}$r{1} using 1:($2-$3):($2+$3) with filledcurves fc rgb '#c6dbef' fs transparent solid 0.6 notitle, \\\n"
        "     $r{1} using 1:2 with lines lw 2 lc {2} title 'averaged interface{3}', \\\n"
        "     $r{1} using 1:4 with lines dt 2 lw 1.5 lc {2} title 'cubic fit{3}', \\\n"
        "     $r{1} using 1:5 with lines dt 3 lw 1.5 lc {2} title 'piecewise-linear fit{3}'",
        "", run, run + 1, tag);
    first = false;
  }
  s += plot + "\n";
  return s;
}

// ---------------------------------------------------------------------------------------------
// heap (profiles of `flowlayer kpi ledge|incline --profile-out`)

std::string heap_script(const fs::path& csv, const PlotOptions& o) {
  const CsvTable t = read_csv_table(csv);
  const std::size_t crun = t.column("run"), cs = t.column("s_m"), cz = t.column("top_m"), cf = t.column("fit_m");
  const auto ckpi = t.find_column("kpi");    // incline: psi1 / psi3; ledge: none (sAoR)
  const auto cin = t.find_column("in_fit");  // ledge: every bin is in the fit
  struct Panel {
    std::string name;
    std::vector<std::array<double, 4>> rows;  // s, top, fit, in_fit
  };
  std::vector<Panel> panels;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const std::string name = t.rows[r][crun] + (ckpi ? " " + t.rows[r][*ckpi] : std::string(" sAoR"));
    if (panels.empty() || panels.back().name != name) panels.push_back(Panel{name, {}});
    const double in = cin ? t.number(r, *cin) : 1.0;
    panels.back().rows.push_back({t.number(r, cs), t.number(r, cz), t.number(r, cf), in});
  }
  if (panels.empty()) throw InputError(t.path, 0, "", "no data rows");
  std::string s = preamble("heap", csv, o, "Heap surfaces (filled: the bins of the line fit) and fitted lines");
  for (std::size_t k = 0; k < panels.size(); ++k) {
    s += fmt::format("# {}: s [mm], top [mm], fit [mm], in_fit\n$p{} << EOD\n", gp_string(panels[k].name), k);
    for (const auto& q : panels[k].rows)
      s += fmt::format("{} {} {} {}\n", num(q[0] * 1e3), num(q[1] * 1e3), num(q[2] * 1e3), num(q[3]));
    s += "EOD\n";
  }
  const std::size_t n = panels.size();
  const auto cols = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(n))));
  const std::size_t nrows = (n + cols - 1) / cols;
  const std::string title = o.title.empty() ? std::string("Heap surfaces and line fits") : o.title;
  s += fmt::format("set multiplot layout {},{} title {} noenhanced\n", nrows, cols, gp_string(title));
  s += "set xlabel 's [mm]'\nset ylabel 'top [mm]'\nset key top right font ',8'\n";
  for (std::size_t k = 0; k < n; ++k) {
    s += fmt::format("set title {} noenhanced font ',9'\n", gp_string(panels[k].name));
    s += fmt::format(
        "plot $p{0} using 1:($4 > 0.5 ? $2 : 1/0) with points pt 7 ps 0.8 lc rgb '#1f4e99' title 'fit bins', \\\n"
        "     $p{0} using 1:($4 > 0.5 ? 1/0 : $2) with points pt 6 ps 0.8 lc rgb '#888888' title 'context', \\\n"
        "     $p{0} using 1:($4 > 0.5 ? $3 : 1/0) with lines lw 2 lc rgb '#b40426' title 'line fit'\n",
        k);
  }
  s += "unset multiplot\n";
  return s;
}

namespace {
PlotOptions resolved(PlotOptions o, const fs::path& image) {
  o.format = resolve_format(o.format, image);
  return o;
}
}  // namespace

PlotFiles plot_layer(const fs::path& csv, const fs::path& png, const PlotOptions& o) {
  return render_script(layer_script(csv, resolved(o, png)), png);
}
PlotFiles plot_quiver(const fs::path& csv, const fs::path& png, const PlotOptions& o) {
  return render_script(quiver_script(csv, resolved(o, png)), png);
}
PlotFiles plot_surface(const fs::path& csv, const fs::path& png, const PlotOptions& o) {
  return render_script(surface_script(csv, resolved(o, png)), png);
}
PlotFiles plot_heap(const fs::path& csv, const fs::path& png, const PlotOptions& o) {
  return render_script(heap_script(csv, resolved(o, png)), png);
}

}  // namespace fl::kpi
