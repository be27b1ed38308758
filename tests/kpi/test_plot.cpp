// Plot driver (analysis/kpi/plot.hpp): PNGs from hand-written layer/quiver/profile CSVs when
// gnuplot is present (skipped otherwise), clean errors on malformed CSV, no partial output.
#include "analysis/kpi/plot.hpp"

#include "analysis/io/error.hpp"

#include <gtest/gtest.h>
#include <boost/property_tree/ptree.hpp>
#include <boost/property_tree/xml_parser.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <tuple>
#include <vector>

namespace fl::kpi {
namespace {

namespace fs = std::filesystem;

class Plot : public ::testing::Test {
 protected:
  fs::path dir;
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir = fs::temp_directory_path() /
          (std::string("flowlayer_kpi_plot_") + info->name() + "_" + std::to_string(static_cast<long>(::getpid())));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  fs::path write(const std::string& name, const std::string& text) const {
    const auto p = dir / name;
    std::ofstream(p) << text;
    return p;
  }
  static std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  static void expect_png(const fs::path& p) { expect_image(p, ImageFormat::Png); }
  /// A PNG by its 8-byte signature, a PDF by its header and trailer, an SVG by its XML root.
  static void expect_image(const fs::path& p, ImageFormat f) {
    ASSERT_TRUE(fs::exists(p)) << p;
    EXPECT_GT(fs::file_size(p), 1000u);
    const std::string bytes = slurp(p);
    if (f == ImageFormat::Png) {
      EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    }
    if (f == ImageFormat::Pdf) {
      EXPECT_EQ(bytes.substr(0, 5), "%PDF-");
      EXPECT_NE(bytes.find("%%EOF", bytes.size() > 64 ? bytes.size() - 64 : 0), std::string::npos);
    }
    if (f == ImageFormat::Svg) {
      boost::property_tree::ptree tree;
      std::istringstream in(bytes);
      EXPECT_NO_THROW(boost::property_tree::read_xml(in, tree)) << p;
      EXPECT_TRUE(tree.get_child_optional("svg").has_value()) << "the XML root is <svg>";
    }
    EXPECT_FALSE(fs::exists(p.string() + ".partial"));
    EXPECT_TRUE(fs::exists(p.string() + ".gp"));
  }
};

// The format `flowlayer layer` writes (tools/cmd_analysis.cpp): undefined rows have empty h, I.
const char* kLayerCsv =
    "time,vmin,vmax,n_flowing,d_mean,v_mean,theta_deg,h,I,regime\n"
    "10,0.1,1,120,0.0017,0.05,-30,0.004,0.02,dense\n"
    "10,0.5,0.9,20,0.0017,0.12,-31,0.0015,0.4,gaseous\n"
    "10.5,0.1,1,118,0.0017,0.06,-29,0.0042,0.025,dense\n"
    "10.5,0.5,0.9,3,0.0017,0.1,,,,undefined\n"
    "11,0.1,1,121,0.0017,0.055,-30,0.0041,0.0008,quasi-static\n"
    "11,0.5,0.9,22,0.0017,0.13,-30,0.0016,0.35,gaseous\n";

TEST_F(Plot, LayerScriptHasOneCurvePerIntervalAndRegimeBands) {
  const auto s = layer_script(write("layer.csv", kLayerCsv));
  EXPECT_NE(s.find("$d0 << EOD"), std::string::npos);
  EXPECT_NE(s.find("$d1 << EOD"), std::string::npos);
  EXPECT_EQ(s.find("$d2 << EOD"), std::string::npos);
  EXPECT_NE(s.find("set logscale y"), std::string::npos);
  EXPECT_NE(s.find("first 0.001"), std::string::npos);
  EXPECT_NE(s.find("first 0.3"), std::string::npos);
  EXPECT_NE(s.find("10.5 NaN NaN"), std::string::npos);  // the undefined row is a gap
  PlotOptions o;
  o.intervals = {{0.5, 0.9}};
  const auto one = layer_script(dir / "layer.csv", o);
  EXPECT_EQ(one.find("$d1 << EOD"), std::string::npos);
  EXPECT_NE(one.find("title '0.5-0.9'"), std::string::npos);
}

TEST_F(Plot, LayerPng) {
  if (!find_gnuplot()) GTEST_SKIP() << "gnuplot not installed (Debian package gnuplot-nox)";
  const auto f = plot_layer(write("layer.csv", kLayerCsv), dir / "layer.png");
  expect_png(dir / "layer.png");
  EXPECT_EQ(f.script, dir / "layer.png.gp");
}

TEST_F(Plot, QuiverPng) {
  if (!find_gnuplot()) GTEST_SKIP() << "gnuplot not installed (Debian package gnuplot-nox)";
  std::string csv = "id,x,z,vx,vz,v_norm,flowing\n";
  for (int i = 0; i < 200; ++i) {
    const double x = -0.04 + 0.0004 * i, z = -0.5 * x - 0.005 * (i % 5);
    const bool fl = i % 5 < 2;
    csv += std::to_string(i) + "," + std::to_string(x) + "," + std::to_string(z) + "," + (fl ? "0.2,-0.1," : "0,0,") +
           (fl ? "0.8,1\n" : "0.01,0\n");
  }
  plot_quiver(write("quiver.csv", csv), dir / "quiver.png");
  expect_png(dir / "quiver.png");
  const auto gp = slurp(dir / "quiver.png.gp");
  EXPECT_NE(gp.find("lc rgb 'black'"), std::string::npos);  // non-flowing particles in black
  EXPECT_NE(gp.find("with vectors"), std::string::npos);
}

TEST_F(Plot, SurfacePng) {
  if (!find_gnuplot()) GTEST_SKIP() << "gnuplot not installed (Debian package gnuplot-nox)";
  std::string csv = "run,x_m,z_m,sigma_m,n_frames,z_cubic_m,z_piecewise_m\n";
  for (int i = 0; i < 100; ++i) {
    const double x = -0.035 + 0.0007 * i;
    csv += "0," + std::to_string(x) + "," + std::to_string(-0.7 * x) + ",0.0005,40," + std::to_string(-0.69 * x) + "," +
           std::to_string(-0.7 * x) + "\n";
  }
  plot_surface(write("profile.csv", csv), dir / "surface.png");
  expect_png(dir / "surface.png");
}

// The incline profile CSV (two runs x psi1/psi3) gives four panels, the fit line drawn only over
// the in_fit bins; the ledge CSV (no kpi/in_fit columns) one panel per run, every bin in the fit.
TEST_F(Plot, HeapScriptHasOnePanelPerSurfaceAndTheFitOverItsBins) {
  std::string inc = "run,kpi,time_s,s_m,top_m,in_fit,fit_m\n";
  for (const char* run : {"a.h5", "b.h5"})
    for (const char* kpi : {"psi1", "psi3"})
      for (int i = 0; i < 10; ++i)
        inc += std::string(run) + "," + kpi + ",2," + std::to_string(0.003 * i) + "," +
               std::to_string(0.02 - 0.001 * i) + "," + (i >= 2 && i <= 7 ? "1" : "0") + "," +
               std::to_string(0.02 - 0.001 * i) + "\n";
  const std::string gp = heap_script(write("incline.csv", inc));
  EXPECT_NE(gp.find("set multiplot layout 2,2"), std::string::npos) << gp;
  for (const char* block : {"$p0 <<", "$p1 <<", "$p2 <<", "$p3 <<"}) EXPECT_NE(gp.find(block), std::string::npos);
  EXPECT_EQ(gp.find("$p4 <<"), std::string::npos);
  EXPECT_NE(gp.find("set title 'b.h5 psi3'"), std::string::npos) << gp;
  EXPECT_NE(gp.find("($4 > 0.5 ? $3 : 1/0) with lines"), std::string::npos);  // the line only over the fit bins
  // Rows of panel 0: s and top in mm, in_fit 0/1 as given.
  EXPECT_NE(gp.find("$p0 << EOD\n0 20 20 0\n3 19 19 0\n6 18 18 1\n"), std::string::npos) << gp;

  const std::string ledge =
      "run,s_m,top_m,fit_m\nl1.h5,0,0.02,0.02\nl1.h5,0.003,0.018,0.018\nl2.h5,0,0.03,0.03\n"
      "l2.h5,0.003,0.028,0.028\n";
  const std::string gl = heap_script(write("ledge.csv", ledge));
  EXPECT_NE(gl.find("set multiplot layout 1,2"), std::string::npos) << gl;
  EXPECT_NE(gl.find("set title 'l2.h5 sAoR'"), std::string::npos) << gl;
  EXPECT_NE(gl.find("$p1 << EOD\n0 30 30 1\n3 28 28 1\n"), std::string::npos) << gl;
  // A CSV without the surface columns names the file and the missing column.
  try {
    (void)heap_script(write("bad.csv", "run,x_m,z_m\nr,0,0\n"));
    ADD_FAILURE() << "no error for a CSV without s_m";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("s_m"), std::string::npos) << e.what();
  }
}

TEST_F(Plot, HeapPng) {
  if (!find_gnuplot()) GTEST_SKIP() << "gnuplot not installed (Debian package gnuplot-nox)";
  std::string csv = "run,kpi,time_s,s_m,top_m,in_fit,fit_m\n";
  for (int i = 0; i < 12; ++i)
    csv += "r.h5,psi3,25," + std::to_string(0.14 + 0.003 * i) + "," + std::to_string(-0.003 - 0.001 * i) + "," +
           (i > 1 && i < 10 ? "1" : "0") + "," + std::to_string(-0.003 - 0.001 * i) + "\n";
  plot_heap(write("heap.csv", csv), dir / "heap.png");
  expect_png(dir / "heap.png");
}

TEST_F(Plot, MalformedCsvFailsCleanlyAndLeavesTheOldPngAlone) {
  const auto png = dir / "layer.png";
  std::ofstream(png) << "old";
  const auto bad = write("bad.csv",
                         "time,vmin,vmax,n_flowing,d_mean,v_mean,theta_deg,h,I,regime\n"
                         "10,0.1,1,120,0.0017,0.05,-30,0.004,0.02,dense\n"
                         "10.5,0.1,1,118,0.0017,0.06,-29,abc,0.025,dense\n");
  try {
    plot_layer(bad, png);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), bad.string());
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.field(), "h");
    EXPECT_EQ(e.value(), "abc");
  }
  EXPECT_EQ(slurp(png), "old");
  EXPECT_FALSE(fs::exists(png.string() + ".gp"));
  EXPECT_FALSE(fs::exists(png.string() + ".partial"));
  // A missing column and a ragged row.
  EXPECT_THROW(plot_layer(write("nocol.csv", "time,vmin,vmax,I,regime\n1,0.1,1,0.1,dense\n"), png), InputError);
  EXPECT_THROW(plot_quiver(write("ragged.csv", "id,x,z,vx,vz,v_norm,flowing\n1,0,0,0,0\n"), png), InputError);
  EXPECT_THROW(plot_surface(write("empty.csv", ""), png), InputError);
  EXPECT_EQ(slurp(png), "old");
}

// gp_string is the one way a user string enters a script: hand-written expected literals.
TEST(GpString, QuotesDoublesApostrophesAndShowsLineBreaksAsText) {
  EXPECT_EQ(gp_string("plain"), "'plain'");
  EXPECT_EQ(gp_string("Operator's run"), "'Operator''s run'");
  EXPECT_EQ(gp_string("a\nb\rc"), "'a\\nb\\rc'");
  EXPECT_EQ(gp_string(std::string("t\tx\x01y\x7f", 6)), "'t?x?y?'");
  EXPECT_EQ(gp_string("`cmd` @m \"q\" \\"), "'`cmd` @m \"q\" \\'");
}

// Hostile strings in every place a user string reaches: the title, the input and output paths
// (with a quote and a line break in a directory and a file name), the quiver's column names and
// the heap's run names. Each payload would create a sentinel file if gnuplot obeyed it.
class HostilePlot : public Plot {
 protected:
  fs::path sentinel(int k) const { return dir / ("PWNED" + std::to_string(k)); }
  std::string payload(int k) const {
    const std::string t = sentinel(k).string();
    switch (k % 4) {
      case 0:
        return "x'; system('touch " + t + "'); y='";
      case 1:
        return "a\nsystem('touch " + t + "')\n#";
      case 2:
        return "`touch " + t + "`";
      default:
        return "tail'\n!touch " + t + "\n\\";
    }
  }
  // Payloads in file names cannot hold a '/': they touch a relative name (in gnuplot's directory).
  void expect_no_sentinel() const {
    for (int k = 0; k < 16; ++k) EXPECT_FALSE(fs::exists(sentinel(k))) << "payload " << k << " ran";
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
      EXPECT_NE(e.path().filename().string().rfind("PWNED", 0), 0u) << e.path();
      EXPECT_EQ(e.path().filename().string().find(".flowlayer-plot-"), std::string::npos) << e.path();
    }
    EXPECT_FALSE(fs::exists("PWNED_REL"));
  }
  static ImageFormat format_of(int k) {
    return k % 3 == 0 ? ImageFormat::Png : (k % 3 == 1 ? ImageFormat::Svg : ImageFormat::Pdf);
  }
  fs::path hostile_out(int k) const {
    const fs::path d = dir / ("out'dir\n" + std::to_string(k));
    fs::create_directories(d);
    return d / (std::string("plot 'x'\nsystem('touch PWNED_REL').") + format_name(format_of(k)));
  }
};

// Every verb in every format (PNG, SVG, PDF), by the output's extension: the format is used.
TEST_F(HostilePlot, NoVerbRunsCodeFromTitlesPathsColumnsOrRunNames) {
  if (!find_gnuplot()) GTEST_SKIP() << "gnuplot not installed (Debian package gnuplot-nox)";
  std::string quiver = "id,x" + payload(3) + ",z,vx" + payload(3) + ",vz,v_norm,flowing\n";
  quiver.erase(std::remove(quiver.begin(), quiver.end(), '\n'), quiver.end() - 1);
  for (int i = 0; i < 50; ++i)
    quiver += std::to_string(i) + "," + std::to_string(0.001 * i) + "," + std::to_string(-0.5 * 0.001 * i) +
              ",0.1,-0.05,0.5," + (i % 2 ? "1" : "0") + "\n";
  std::string heap = "run,kpi,time_s,s_m,top_m,in_fit,fit_m\n";
  for (int r = 0; r < 2; ++r) {
    std::string run = payload(r == 0 ? 0 : 2);
    std::replace(run.begin(), run.end(), '\n', ' ');
    if (run.find(',') != std::string::npos) run = "\"" + run + "\"";
    for (int i = 0; i < 10; ++i)
      heap += run + ",psi1,2," + std::to_string(0.003 * i) + "," + std::to_string(0.02 - 0.001 * i) + ",1," +
              std::to_string(0.02 - 0.001 * i) + "\n";
  }
  const std::string surface = "x_m,z_m,sigma_m\n-0.01,0.007,0.0005\n0,0,0.0005\n0.01,-0.007,0.0005\n";
  using Verb = PlotFiles (*)(const fs::path&, const fs::path&, const PlotOptions&);
  const std::vector<std::tuple<std::string, std::string, Verb>> verbs = {{"layer", kLayerCsv, &plot_layer},
                                                                         {"quiver", quiver, &plot_quiver},
                                                                         {"surface", surface, &plot_surface},
                                                                         {"heap", heap, &plot_heap}};
  int k = 0;
  for (const auto& [name, csv, verb] : verbs) {
    for (int title = 0; title < 4; ++title, ++k) {
      SCOPED_TRACE(name + " with title payload " + std::to_string(title));
      PlotOptions o;
      o.title = payload(4 + title);
      const fs::path in = write(name + "'in\nsystem('touch PWNED_REL').csv", csv);
      const fs::path out = hostile_out(k);
      const PlotFiles f = verb(in, out, o);
      expect_image(out, format_of(k));
      EXPECT_EQ(f.png, out);
      const std::string gp = slurp(f.script);
      EXPECT_NE(gp.find(gp_string(o.title)), std::string::npos) << "the title is shown as given";
      // Every line of the script is a gnuplot line of flowlayer's making: none begins with a payload.
      std::istringstream lines(gp);
      for (std::string line; std::getline(lines, line);) {
        EXPECT_NE(line.rfind("system(", 0), 0u) << line;
        EXPECT_NE(line.rfind("!touch", 0), 0u) << line;
      }
    }
  }
  expect_no_sentinel();
}

TEST_F(Plot, AnApostropheInATitleIsPrintedNotAnError) {
  if (!find_gnuplot()) GTEST_SKIP() << "gnuplot not installed (Debian package gnuplot-nox)";
  PlotOptions o;
  o.title = "Operator's run";
  const auto f = plot_layer(write("layer.csv", kLayerCsv), dir / "layer.png", o);
  expect_png(dir / "layer.png");
  EXPECT_NE(slurp(f.script).find("set title 'Operator''s run' noenhanced"), std::string::npos);
  // Re-running the kept script (as doc/plots.md tells users) draws the same plot again.
  const std::string cmd = "cd '" + dir.string() + "' && gnuplot -e \"outfile='again.png'\" layer.png.gp";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_TRUE(fs::exists(dir / "again.png"));
}

TEST_F(Plot, MissingGnuplotNamesTheDebianPackage) {
  const char* old = std::getenv("FLOWLAYER_GNUPLOT");
  const std::string saved = old ? old : "";
  ::setenv("FLOWLAYER_GNUPLOT", "/nonexistent/gnuplot", 1);
  try {
    plot_layer(write("layer.csv", kLayerCsv), dir / "x.png");
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("gnuplot-nox"), std::string::npos) << e.what();
  }
  if (old) {
    ::setenv("FLOWLAYER_GNUPLOT", saved.c_str(), 1);
  } else {
    ::unsetenv("FLOWLAYER_GNUPLOT");
  }
  EXPECT_FALSE(fs::exists(dir / "x.png"));
}

// ---------------------------------------------------------------------------------------------
// formats, the layer heat map, the quiver's outline and reference arrow, the surface's angle

const std::string kSurfaceCsv = [] {
  // z = -tan(30 deg) x: the line fit's angle is 30 deg, descending toward +x.
  std::string csv = "run,x_m,z_m,sigma_m,n_frames,z_cubic_m,z_piecewise_m\n";
  for (int i = 0; i < 41; ++i) {
    const double x = -0.03 + 0.0015 * i, z = -std::tan(30.0 * M_PI / 180.0) * x;
    csv += "0," + std::to_string(x) + "," + std::to_string(z) + ",0.0005,40," + std::to_string(z) + "," +
           std::to_string(z) + "\n";
  }
  return csv;
}();

std::string quiver_csv() {
  // 20 flowing particles at |v| = hypot(0.2, 0.1) = 0.2236 m/s, 20 resting ones.
  std::string csv = "id,x,z,vx,vz,v_norm,flowing\n";
  for (int i = 0; i < 40; ++i) {
    const double x = -0.03 + 0.0015 * i, z = -0.5 * x - 0.01;
    csv += std::to_string(i) + "," + std::to_string(x) + "," + std::to_string(z) +
           (i % 2 ? ",0.2,-0.1,0.9,1\n" : ",0,0,0.01,0\n");
  }
  return csv;
}

TEST_F(Plot, EveryVerbWritesPngSvgAndPdfByExtensionOrByFormat) {
  if (!find_gnuplot()) GTEST_SKIP() << "gnuplot not installed (Debian package gnuplot-nox)";
  std::string heap = "run,s_m,top_m,fit_m\nl1.h5,0,0.02,0.02\nl1.h5,0.003,0.018,0.018\nl1.h5,0.006,0.016,0.016\n";
  using Verb = PlotFiles (*)(const fs::path&, const fs::path&, const PlotOptions&);
  const std::vector<std::tuple<std::string, std::string, Verb>> verbs = {{"layer", kLayerCsv, &plot_layer},
                                                                         {"quiver", quiver_csv(), &plot_quiver},
                                                                         {"surface", kSurfaceCsv, &plot_surface},
                                                                         {"heap", heap, &plot_heap}};
  for (const auto& [name, csv, verb] : verbs) {
    const fs::path in = write(name + ".csv", csv);
    for (const auto f : {ImageFormat::Png, ImageFormat::Svg, ImageFormat::Pdf}) {
      SCOPED_TRACE(name + " " + format_name(f));
      const fs::path by_ext = dir / (name + "." + format_name(f));
      verb(in, by_ext, {});
      expect_image(by_ext, f);
      PlotOptions o;
      o.format = f;
      const fs::path by_option = dir / (name + "-" + format_name(f));  // no extension: --format decides
      verb(in, by_option, o);
      expect_image(by_option, f);
    }
  }
  // A --format that contradicts the extension is refused, naming both.
  PlotOptions o;
  o.format = ImageFormat::Pdf;
  try {
    plot_layer(dir / "layer.csv", dir / "x.svg", o);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--format");
    EXPECT_NE(std::string(e.what()).find("svg"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "x.svg"));
}

TEST_F(Plot, TheLayerHeatMapOfFiftyFiveIntervalsHasOneSharedXRange) {
  // 55 intervals (the default of `flowlayer layer --intervals all`) at 6 frames 0.5 s apart.
  std::string csv = "time,vmin,vmax,n_flowing,d_mean,v_mean,theta_deg,h,I,regime\n";
  int n = 0;
  for (int f = 0; f < 6; ++f)
    for (int a = 0; a < 10; ++a)
      for (int b = a + 1; b <= 10; ++b, ++n)
        csv += std::to_string(10.0 + 0.5 * f) + "," + std::to_string(0.1 * a) + "," + std::to_string(0.1 * b) +
               ",50,0.0017,0.05,-30,0.00" + std::to_string(1 + b % 8) + ",0.0" + std::to_string(1 + a % 9) + ",dense\n";
  ASSERT_EQ(n, 6 * 55);
  const std::string gp = layer_script(write("layer55.csv", csv));
  EXPECT_NE(gp.find("with boxxyerror"), std::string::npos) << "a heat map, not 55 curves";
  EXPECT_EQ(gp.find("with linespoints"), std::string::npos);
  // One x range for both panels, set before the multiplot: the first cell starts 0.25 s before the
  // first frame, the last ends 0.25 s after the last (half the 0.5 s spacing).
  const std::regex xrange(R"(set xrange \[([^:\]]+):([^\]]+)\])");
  const auto first = std::sregex_iterator(gp.begin(), gp.end(), xrange);
  ASSERT_EQ(std::distance(first, std::sregex_iterator()), 1) << gp;
  EXPECT_DOUBLE_EQ(std::stod((*first)[1].str()), 9.75);
  EXPECT_DOUBLE_EQ(std::stod((*first)[2].str()), 12.75);
  EXPECT_LT(gp.find("set xrange"), gp.find("set multiplot"));
  EXPECT_EQ(gp.find("autoscale x"), std::string::npos);
  // One plot area: the margins are set once, at fixed screen positions, before both panels.
  EXPECT_LT(gp.find("set lmargin at screen"), gp.find("set multiplot"));
  EXPECT_EQ(gp.find("set lmargin", gp.find("set multiplot")), std::string::npos);
  EXPECT_EQ(gp.find("set rmargin", gp.find("set multiplot")), std::string::npos);
  // Both panels: h in mm, then I on a log colour scale.
  EXPECT_NE(gp.find("set cblabel 'h [mm]'"), std::string::npos);
  EXPECT_NE(gp.find("set logscale cb"), std::string::npos);
  // The lines form (few intervals) shares its x range the same way.
  const std::string lines = layer_script(dir / "layer55.csv", [] {
    PlotOptions o;
    o.intervals = {{0.1, 1.0}, {0.5, 0.9}};
    return o;
  }());
  EXPECT_NE(lines.find("with linespoints"), std::string::npos);
  EXPECT_NE(lines.find("set xrange [10:12.5]"), std::string::npos) << lines;
  EXPECT_LT(lines.find("set lmargin at screen"), lines.find("set multiplot"));
}

TEST_F(Plot, TheQuiverHasTheDrumOutlineTheFrameTimeAndAReferenceArrowOfItsSpeed) {
  PlotOptions o;
  o.arrow_scale = 0.05;  // [s]
  o.reference_speed = 0.2;
  o.drum_radius = 0.042;
  o.drum_center_x = 0.001;
  o.time = 12.5;
  const std::string gp = quiver_script(write("quiver.csv", quiver_csv()), o);
  EXPECT_NE(gp.find("set object 20 circle at first 1,0 size first 42 "), std::string::npos) << gp;
  EXPECT_NE(gp.find("'t = 12.5 s'"), std::string::npos) << gp;
  // The reference arrow is 0.2 m/s x 0.05 s = 10 mm long, horizontal, labelled with its speed.
  const std::regex arrow(R"(set arrow 10 from ([-0-9.e]+),([-0-9.e]+) to ([-0-9.e]+),([-0-9.e]+) )");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(gp, m, arrow)) << gp;
  EXPECT_NEAR(std::stod(m[3].str()) - std::stod(m[1].str()), 0.2 * 0.05 * 1e3, 1e-9);
  EXPECT_EQ(m[2].str(), m[4].str());
  EXPECT_NE(gp.find("'0.2 m/s'"), std::string::npos);
  // The outline is in the view: the y range reaches below the drum's bottom (-42 mm).
  const std::regex yr(R"(set yrange \[([-0-9.e]+):([-0-9.e]+)\])");
  ASSERT_TRUE(std::regex_search(gp, m, yr));
  EXPECT_LT(std::stod(m[1].str()), -42.0);
  EXPECT_GT(std::stod(m[2].str()), 42.0);
  // Without --reference-speed: 1, 2 or 5 x 10^k below the fastest arrow (0.2236 m/s): 0.2 m/s.
  const std::string auto_ref = quiver_script(dir / "quiver.csv", [] {
    PlotOptions p;
    p.arrow_scale = 0.1;
    return p;
  }());
  ASSERT_TRUE(std::regex_search(auto_ref, m, arrow)) << auto_ref;
  EXPECT_NEAR(std::stod(m[3].str()) - std::stod(m[1].str()), 0.2 * 0.1 * 1e3, 1e-9);
  EXPECT_EQ(auto_ref.find("circle"), std::string::npos) << "no outline without a drum radius";
}

TEST_F(Plot, TheSurfacePlotAnnotatesTheAngleOfItsLineFit) {
  const std::string gp = surface_script(write("profile.csv", kSurfaceCsv));
  EXPECT_NE(gp.find("angle of the line fit: 30.0°"), std::string::npos) << gp;
  EXPECT_NE(gp.find("title 'line fit: 30.0°'"), std::string::npos) << gp;
}

// The campaign and diagnose plots take the same head (terminal, font, palette, line colours).
TEST(PlotStyle, OneHeadForEveryFormatWithTheSharedPaletteAndFont) {
  const std::string png = script_head(ImageFormat::Png, 1000, 800), svg = script_head(ImageFormat::Svg, 1000, 800),
                    pdf = script_head(ImageFormat::Pdf, 1000, 800);
  EXPECT_NE(png.find("set terminal pngcairo size 1000,800 enhanced font 'Sans,11'"), std::string::npos);
  EXPECT_NE(svg.find("set terminal svg size 1000,800"), std::string::npos);
  EXPECT_NE(pdf.find("set terminal pdfcairo size 10in,8in"), std::string::npos) << pdf;
  const auto style = [](const std::string& h) { return h.substr(h.find("# the shared style")); };
  EXPECT_EQ(style(png), style(svg));
  EXPECT_EQ(style(png), style(pdf));
  EXPECT_NE(style(png).find("set palette defined (0 '#440154'"), std::string::npos);
}

}  // namespace
}  // namespace fl::kpi
