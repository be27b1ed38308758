// flowlayer — gnuplot driver (see plot.hpp, doc/plots.md).
#include "analysis/kpi/plot.hpp"

#include "analysis/io/error.hpp"
#include "analysis/kpi/csv_table.hpp"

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

std::string script_head(ImageFormat format, int width, int height) {
  const char* ext = format == ImageFormat::Svg ? "svg" : "png";
  std::string s = "# Self-contained: the data are in the datablocks below. Edit freely and re-run with\n";
  s += fmt::format("#   gnuplot THIS_FILE            (writes the {} named in 'outfile' below)\n",
                   format == ImageFormat::Svg ? "SVG" : "PNG");
  s += fmt::format("#   gnuplot -e \"outfile='x.{}'\" THIS_FILE\n", ext);
  s += fmt::format("if (!exists(\"outfile\")) outfile = 'plot.{}'\n", ext);
  if (format == ImageFormat::Svg) {
    s += fmt::format("set terminal svg size {},{} dynamic enhanced font 'Sans,11' background rgb 'white'\n", width,
                     height);
  } else {
    s += fmt::format(
        "if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {{\n"
        "  set terminal pngcairo size {0},{1} enhanced font 'Sans,11'\n"
        "}} else {{\n"
        "  set terminal png size {0},{1}\n"
        "}}\n",
        width, height);
  }
  s += "set output outfile\n";
  s += "set datafile missing 'NaN'\n";
  s += "set grid\n";
  return s;
}

namespace {

constexpr const char* kPackage = "gnuplot-nox";

std::string num(double v) { return std::isfinite(v) ? fmt::format("{:.9g}", v) : std::string("NaN"); }

std::string preamble(const std::string& verb, const fs::path& csv, const PlotOptions& o, const std::string& title) {
  std::string s = fmt::format("# flowlayer plot {}: generated from {}\n", verb, gp_string(csv.string()));
  s += script_head(ImageFormat::Png, o.width, o.height);
  s += fmt::format("set title {} noenhanced\n", gp_string(o.title.empty() ? title : o.title));
  return s;
}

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
  const std::string ext = image.extension() == ".svg" ? ".svg" : ".png";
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

namespace {

bool same(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max({1.0, std::abs(a), std::abs(b)}); }

}  // namespace

std::optional<fs::path> find_gnuplot() {
  if (const char* e = std::getenv("FLOWLAYER_GNUPLOT"); e != nullptr && *e != '\0') {
    if (::access(e, X_OK) == 0) return fs::path(e);
    if (auto p = on_path(e)) return p;
    return std::nullopt;
  }
  return on_path("gnuplot");
}

// ---------------------------------------------------------------------------------------------
// layer (Fig. 13)

std::string layer_script(const fs::path& csv, const PlotOptions& o) {
  const CsvTable t = read_csv_table(csv);
  const std::size_t ct = t.column("time"), c0 = t.column("vmin"), c1 = t.column("vmax"), ch = t.column("h"),
                    ci = t.column("I"), cr = t.column("regime");
  struct Series {
    double vmin, vmax;
    std::vector<std::array<double, 3>> rows;  // t, h, I
  };
  std::vector<Series> series;
  std::map<std::pair<std::string, std::string>, std::size_t> index;
  double imin = INFINITY, imax = -INFINITY;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const double time = t.number(r, ct), vmin = t.number(r, c0), vmax = t.number(r, c1);
    const std::string& regime = t.rows[r][cr];
    std::optional<double> h = t.optional_number(r, ch), in = t.optional_number(r, ci);
    if (regime != "undefined" && (!h || !in)) {
      throw InputError(t.path, t.row_line[r], !h ? "h" : "I", "is empty but the regime is '" + regime + "'");
    }
    if (h && *h < 0.0) throw InputError(t.path, t.row_line[r], "h", "must be >= 0", t.rows[r][ch]);
    if (in && !(*in > 0.0) && regime != "undefined") {
      throw InputError(t.path, t.row_line[r], "I", "must be > 0 (log scale)", t.rows[r][ci]);
    }
    if (!o.intervals.empty()) {
      const bool wanted = std::any_of(o.intervals.begin(), o.intervals.end(),
                                      [&](const auto& iv) { return same(iv.first, vmin) && same(iv.second, vmax); });
      if (!wanted) continue;
    }
    const auto key = std::make_pair(t.rows[r][c0], t.rows[r][c1]);
    auto it = index.find(key);
    if (it == index.end()) {
      it = index.emplace(key, series.size()).first;
      series.push_back(Series{vmin, vmax, {}});
    }
    const double iv = in && *in > 0.0 ? *in : NAN;
    if (std::isfinite(iv)) {
      imin = std::min(imin, iv);
      imax = std::max(imax, iv);
    }
    series[it->second].rows.push_back({time, h ? *h : NAN, iv});
  }
  if (series.empty()) {
    throw InputError(t.path, 0, o.intervals.empty() ? "" : "--intervals",
                     o.intervals.empty() ? "no data rows" : "none of the requested intervals is in the file");
  }
  std::sort(series.begin(), series.end(),
            [](const Series& a, const Series& b) { return a.vmin != b.vmin ? a.vmin < b.vmin : a.vmax < b.vmax; });
  const double lo = std::min(o.quasi_static_below / 10.0, std::isfinite(imin) ? imin / 2.0 : INFINITY);
  const double hi = std::max(o.gaseous_above * 10.0, std::isfinite(imax) ? imax * 2.0 : -INFINITY);
  std::string s = preamble("layer", csv, o, "Flowing layer: h(t) and I(t) per normalised-velocity interval");
  for (std::size_t k = 0; k < series.size(); ++k) {
    auto& rows = series[k].rows;
    std::stable_sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a[0] < b[0]; });
    s += fmt::format("# interval {}-{}: t [s], h [m], I [-]\n$d{} << EOD\n", num(series[k].vmin), num(series[k].vmax),
                     k);
    for (const auto& row : rows) s += fmt::format("{} {} {}\n", num(row[0]), num(row[1]), num(row[2]));
    s += "EOD\n";
  }
  const auto plot_cmd = [&](const std::string& using_expr) {
    std::string p = "plot ";
    for (std::size_t k = 0; k < series.size(); ++k) {
      p += fmt::format("{}$d{} using {} with linespoints pt 7 ps 0.5 lw 1.5 title '{}-{}'", k ? ", \\\n     " : "", k,
                       using_expr, num(series[k].vmin), num(series[k].vmax));
    }
    return p + "\n";
  };
  s += "set multiplot layout 2,1\n";
  s += "set key outside right top title 'v/v_{max}'\n";
  s += "set xlabel 't [s]'\nset ylabel 'h [mm]'\nset yrange [0:*]\n";
  s += plot_cmd("1:($2*1e3)");
  s += "unset title\n";
  s += fmt::format("set logscale y\nset yrange [{}:{}]\nset ylabel 'I [-]'\nset format y '10^{{%L}}'\n", num(lo),
                   num(hi));
  s += fmt::format(
      "set object 1 rect from graph 0, first {0} to graph 1, first {1} fc rgb '#e6f2e6' fs solid 1.0 "
      "noborder behind\n",
      num(o.quasi_static_below), num(o.gaseous_above));
  s +=
      fmt::format("set arrow 1 from graph 0, first {0} to graph 1, first {0} nohead dt 2 lw 1.5 lc rgb 'black' front\n",
                  num(o.quasi_static_below));
  s +=
      fmt::format("set arrow 2 from graph 0, first {0} to graph 1, first {0} nohead dt 2 lw 1.5 lc rgb 'black' front\n",
                  num(o.gaseous_above));
  s += fmt::format("set label 1 'gaseous' at graph 0.01, first {} left front\n", num(o.gaseous_above * 2.0));
  s += fmt::format("set label 2 'dense' at graph 0.01, first {} left front\n",
                   num(std::sqrt(o.quasi_static_below * o.gaseous_above)));
  s += fmt::format("set label 3 'quasi-static' at graph 0.01, first {} left front\n", num(o.quasi_static_below / 2.0));
  s += plot_cmd("1:3");
  s += "unset multiplot\n";
  return s;
}

// ---------------------------------------------------------------------------------------------
// quiver (Fig. 12)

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
  const double extent = std::max(xmax - xmin, zmax - zmin);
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
  s += "set palette defined (0 '#3b4cc0', 0.5 '#dddddd', 1 '#b40426')\nset cbrange [0:1]\nset cblabel 'v/v_{max}'\n";
  s += "set key top left\n";
  std::string plot = "plot $still using 1:2 with points pt 7 ps 0.35 lc rgb 'black' title 'not flowing'";
  if (!flow.empty()) {
    plot += ", \\\n     $flow using 1:2:3:4:5 with vectors head size 0.6,20 filled lc palette lw 1.2 title 'flowing'";
  }
  s += plot + "\n";
  return s;
}

// ---------------------------------------------------------------------------------------------
// surface (profile of `flowlayer kpi drum --profile-out`)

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
  for (const auto& [run, rows] : runs) {
    const std::string tag = runs.size() > 1 ? fmt::format(" (run {})", run) : "";
    plot += fmt::format(
        "{0}$r{1} using 1:($2-$3):($2+$3) with filledcurves fc rgb '#c6dbef' fs transparent solid 0.6 notitle, \\\n"
        "     $r{1} using 1:2 with lines lw 2 lc {2} title 'averaged interface{3}', \\\n"
        "     $r{1} using 1:4 with lines dt 2 lw 1.5 lc {2} title 'cubic fit{3}', \\\n"
        "     $r{1} using 1:5 with lines dt 3 lw 1.5 lc {2} title 'piecewise-linear fit{3}'",
        first ? "" : ", \\\n     ", run, run + 1, tag);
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

PlotFiles plot_layer(const fs::path& csv, const fs::path& png, const PlotOptions& o) {
  return render_script(layer_script(csv, o), png);
}
PlotFiles plot_quiver(const fs::path& csv, const fs::path& png, const PlotOptions& o) {
  return render_script(quiver_script(csv, o), png);
}
PlotFiles plot_surface(const fs::path& csv, const fs::path& png, const PlotOptions& o) {
  return render_script(surface_script(csv, o), png);
}
PlotFiles plot_heap(const fs::path& csv, const fs::path& png, const PlotOptions& o) {
  return render_script(heap_script(csv, o), png);
}

}  // namespace fl::kpi
