// Plot driver (analysis/kpi/plot.hpp): PNGs from hand-written layer/quiver/profile CSVs when
// gnuplot is present (skipped otherwise), clean errors on malformed CSV, no partial output.
#include "analysis/kpi/plot.hpp"

#include "analysis/io/error.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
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
  static void expect_png(const fs::path& p) {
    ASSERT_TRUE(fs::exists(p)) << p;
    EXPECT_GT(fs::file_size(p), 1000u);
    EXPECT_EQ(slurp(p).substr(1, 3), "PNG");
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
  fs::path hostile_out(int k) const {
    const fs::path d = dir / ("out'dir\n" + std::to_string(k));
    fs::create_directories(d);
    return d / "plot 'x'\nsystem('touch PWNED_REL').png";
  }
};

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
      expect_png(out);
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

}  // namespace
}  // namespace fl::kpi
