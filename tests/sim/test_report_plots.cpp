// The report of a campaign's records (sim/campaign/report_files.hpp): the Plackett–Burman main
// effects of a synthetic campaign whose KPIs are linear in the coded factors (the effects are
// twice the coefficients, by hand), and the plots, PNG and SVG: contour plots of a 3 x 3 grid with
// the measured band, the intersection plot with the paper's reference sets, the Pareto plots.
// Files are checked for their magic bytes / XML root and for the series they must hold; hostile
// case, KPI, factor and source strings never run code. Records are written, no DEM is run.
#include "analysis/io/error.hpp"
#include "analysis/kpi/plot.hpp"
#include "sim/campaign/calibration_plots.hpp"
#include "sim/campaign/campaign_file.hpp"
#include "sim/campaign/pareto_plot.hpp"
#include "sim/campaign/record.hpp"
#include "sim/campaign/report_files.hpp"
#include "sim/campaign/screening.hpp"
#include "sim/setup_io.hpp"

#include <fmt/format.h>

#include <gtest/gtest.h>
#include <boost/property_tree/ptree.hpp>
#include <boost/property_tree/xml_parser.hpp>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fl::sim::campaign {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto k = text.find(what); k != std::string::npos; k = text.find(what, k + what.size())) ++n;
  return n;
}

void expect_png(const fs::path& p) {
  ASSERT_TRUE(fs::exists(p)) << p;
  EXPECT_EQ(slurp(p).substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << p;
  EXPECT_TRUE(fs::exists(p.string() + ".gp")) << p;
}

/// The SVG parses as XML with root <svg>; returns its text.
std::string expect_svg(const fs::path& p) {
  EXPECT_TRUE(fs::exists(p)) << p;
  boost::property_tree::ptree tree;
  std::ifstream in(p);
  EXPECT_NO_THROW(boost::property_tree::read_xml(in, tree)) << p;
  EXPECT_EQ(tree.count("svg"), 1u) << p;
  EXPECT_TRUE(fs::exists(p.string() + ".gp")) << p;
  return slurp(p);
}

class Report : public ::testing::Test {
 protected:
  fs::path dir;
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir = fs::temp_directory_path() /
          (std::string("flowlayer_report_") + info->name() + "_" + std::to_string(static_cast<long>(::getpid())));
    fs::remove_all(dir);
    fs::create_directories(dir / "campaign");
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  /// DIR/campaign/runs/ID/record.json for each record, ids.txt in their order; the first run's
  /// setup.toml a drum at 1 rpm (targets_from reads the setup kind and rpm from it).
  void write_campaign(const std::vector<Record>& records) const {
    std::ofstream ids(dir / "campaign" / "ids.txt");
    for (const auto& r : records) {
      const fs::path rd = dir / "campaign" / "runs" / r.run_id;
      fs::create_directories(rd);
      write_record(rd, r);
      ids << r.run_id << "\n";
    }
    dem::DrumParams p;
    p.rpm = 1.0;
    std::ofstream(dir / "campaign" / "runs" / records.front().run_id / "setup.toml") << to_toml(p);
  }
  static bool have_gnuplot() { return kpi::find_gnuplot().has_value(); }
};

// ---------------------------------------------------------------------------------------------
// Plackett–Burman: the shipped Tables B.1/B.2 campaign with synthetic KPIs.

// coi = 10 + sum b_k x_k, daor = 30 - sum b_k x_k / 2 in the coded levels x_k = +-1 of the six
// factors (in the file's order): the effects are 2 b_k and -b_k, column 6 (unassigned) none.
const std::array<double, 6> kB = {0.25, -2.0, 0.125, 0.0625, 4.0, 1.5};  // binary fractions: exact sums

std::vector<Record> pb_records(const Campaign& c, int repetitions) {
  std::vector<Record> out;
  for (const auto& cs : c.cases)
    for (std::size_t p = 0; p < c.points.size(); ++p)
      for (int rep = 0; rep < repetitions; ++rep) {
        double lin = 0.0;
        for (std::size_t k = 0; k < c.design.factors.size(); ++k) {
          const auto& f = c.design.factors[k];
          const double x = (2.0 * c.points[p].at(f.name) - f.levels[0] - f.levels[1]) / (f.levels[1] - f.levels[0]);
          lin += kB[k] * x;
        }
        const double noise = repetitions > 1 ? (rep == 0 ? 0.1 : -0.1) : 0.0;
        Record r;
        r.run_id = fmt::format("{}-{:03}", cs.name, p * repetitions + rep);
        r.case_name = cs.name;
        r.status = "done";
        r.factors = c.points[p];
        r.seed = static_cast<std::uint64_t>(rep + 1);
        r.kpis = {{"coi", 10.0 + lin + noise}, {"daor", 30.0 - lin / 2.0 + noise}};
        out.push_back(r);
      }
  return out;
}

Campaign pb_campaign() {
  return read_campaign_file(fs::path(FLOWLAYER_SOURCE_DIR) / "datasets/campaigns/plackett_burman_drum.toml");
}

TEST(Screening, LinearKpisOfThePlackettBurmanCampaignGiveTwiceTheCoefficients) {
  const Campaign c = pb_campaign();
  const auto s = screen(c, pb_records(c, 1));
  ASSERT_EQ(s.size(), 4u);  // rpm1, rpm60 x coi, daor
  for (const auto& x : s) {
    SCOPED_TRACE(x.case_name + " " + x.kpi);
    ASSERT_TRUE(x.effects.has_value()) << x.note;
    const auto& m = *x.effects;
    EXPECT_EQ(m.method, calibration::Significance::Lenth);
    ASSERT_EQ(m.effects.size(), 7u);
    const double scale = x.kpi == "coi" ? 2.0 : -1.0;
    for (std::size_t k = 0; k < 6; ++k) {
      EXPECT_EQ(m.effects[k].name, c.design.factors[k].name);
      EXPECT_EQ(x.columns[k], c.design.columns[k]);
      EXPECT_NEAR(m.effects[k].effect, scale * kB[k], 1e-12);
    }
    EXPECT_EQ(m.effects[6].name, "(column 6)");
    EXPECT_EQ(x.columns[6], 6u);
    EXPECT_NEAR(m.effects[6].effect, 0.0, 1e-12);
  }
  // coi: |effects| 0.5 4 0.25 0.125 8 3 0 -> median 0.5, s0 = 0.75, |c| < 1.875 keeps 0.5 0.25
  // 0.125 0: median 0.1875, PSE = 0.28125.
  EXPECT_DOUBLE_EQ(s[0].effects->sd, 0.28125);
  const std::string csv = main_effects_csv(s);
  EXPECT_NE(csv.find("rpm1,coi,nabh4_mu_r,2,1,8,4,4,lenth,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("rpm60,daor,(column 6),6,0,"), std::string::npos) << csv;
  EXPECT_EQ(count(csv, "\n"), 1u + 4u * 7u);
  const std::string md = screening_markdown(s);
  EXPECT_NE(md.find("Lenth 1989, Technometrics 31(4)"), std::string::npos);
  EXPECT_NE(md.find("### rpm60 daor"), std::string::npos);
}

TEST(Screening, RepetitionsUseThePooledTTestAndOtherDesignsAreRefused) {
  const Campaign c = pb_campaign();
  const auto s = screen(c, pb_records(c, 2));
  const auto& m = *s[0].effects;
  EXPECT_EQ(m.method, calibration::Significance::PooledT);
  EXPECT_DOUBLE_EQ(m.dof, 8.0);                    // 8 runs x (2 - 1)
  EXPECT_NEAR(m.sd, 0.1 * std::sqrt(2.0), 1e-12);  // each run: 2 x 0.1^2 over 1 dof
  EXPECT_NEAR(m.effects[4].effect, 2.0 * kB[4], 1e-12);
  EXPECT_NEAR(m.effects[4].se, 0.1 * std::sqrt(2.0) * std::sqrt(2.0 / 8.0), 1e-12);
  Campaign ff = c;
  ff.design.kind = DesignKind::FullFactorial;
  EXPECT_THROW((void)screen(ff, pb_records(c, 1)), InputError);
  auto stray = pb_records(c, 1);
  stray[3].factors.begin()->second = 0.5;
  EXPECT_THROW((void)screen(c, stray), InputError);
}

TEST_F(Report, PlackettBurmanReportWritesMainEffectsAndParetoPlots) {
  const Campaign c = pb_campaign();
  write_campaign(pb_records(c, 1));
  fs::copy_file(c.source, dir / "campaign" / "campaign.toml");
  ReportOptions o;
  o.plots = have_gnuplot();
  const ReportResult r = write_report(dir / "campaign", dir / "report", o);
  EXPECT_EQ(r.records, 16u);
  EXPECT_TRUE(fs::exists(dir / "report" / "main_effects.csv"));
  const std::string md = slurp(dir / "report" / "report.md");
  EXPECT_NE(md.find("## Main effects (Plackett–Burman)"), std::string::npos);
  EXPECT_FALSE(r.calibration.has_value());
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed (Debian package gnuplot-nox)";
  for (const char* stem : {"pareto-rpm1-coi", "pareto-rpm1-daor", "pareto-rpm60-coi", "pareto-rpm60-daor"}) {
    const fs::path p = dir / "report" / "plots" / stem;
    expect_png(p.string() + ".png");
    const std::string svg = expect_svg(p.string() + ".svg");
    EXPECT_NE(svg.find("<title>significance threshold, alpha = 0.05 (Lenth ME)</title>"), std::string::npos);
  }
  // Bars by |effect|: coi at rpm1 is nabh4_mu_r (8), glass_mu_r (4), nabh4_mu_s (3), ...
  const std::string gp = slurp(dir / "report" / "plots" / "pareto-rpm1-coi.png.gp");
  EXPECT_NE(gp.find("$bars << EOD\n1 8 2062260\n2 4 16744206\n3 3 2062260\n"), std::string::npos) << gp;
  EXPECT_NE(gp.find("set xtics ('nabh4_mu_r' 1, 'glass_mu_r' 2, 'nabh4_mu_s' 3,"), std::string::npos);
  EXPECT_NE(md.find("plots/pareto-rpm1-coi.png (also .svg)"), std::string::npos);
}

// ---------------------------------------------------------------------------------------------
// Calibration: a 3 x 3 grid over mu_r, mu_s (x: mu_r, by name), coi = 10 mu_s, daor = 30 + 20 mu_r
// (tests/sim/test_calibrate.cpp): bands [2, 6] and [36, 40] cut the rectangle
// mu_r in [0.3, 0.5], mu_s in [0.2, 0.6].

std::vector<Record> grid_records(const std::string& case_name = "a", const std::string& coi = "coi",
                                 const std::string& daor = "daor", const std::string& xf = "mu_r",
                                 const std::string& yf = "mu_s") {
  std::vector<Record> out;
  int k = 0;
  for (const double x : {0.0, 0.5, 1.0})
    for (const double y : {0.0, 0.5, 1.0}) {
      Record r;
      r.run_id = "run" + std::to_string(k++);
      r.case_name = case_name;
      r.status = "done";
      r.factors = {{xf, x}, {yf, y}};
      r.kpis = {{coi, 10.0 * y}, {daor, 30.0 + 20.0 * x}};
      out.push_back(r);
    }
  return out;
}

/// The measured bands of these tests: CoI 4 +- 2, dAoR 38 +- 2 at 1 rpm.
void write_bands(const fs::path& file) {
  std::ofstream(file) << "[[kpi]]\nsetup = \"drum\"\nname = \"CoI\"\ncondition = \"1 rpm\"\nrpm = 1.0\n"
                         "mean = 4.0\nci95 = 2.0\nunit = \"px800\"\n\n"
                         "[[kpi]]\nsetup = \"drum\"\nname = \"dAoR\"\ncondition = \"1 rpm\"\nrpm = 1.0\n"
                         "mean = 38.0\nci95 = 2.0\nunit = \"deg\"\n";
}

TEST_F(Report, CalibrationReportDrawsContoursWithBandsAndTheIntersection) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed (Debian package gnuplot-nox)";
  write_campaign(grid_records());
  write_bands(dir / "m.toml");
  ReportOptions o;
  o.compare = {dir / "m.toml"};
  o.reference = fs::path(FLOWLAYER_SOURCE_DIR) / "datasets/measured/reference_paper_simulations.toml";
  const ReportResult r = write_report(dir / "campaign", dir / "report", o);
  ASSERT_TRUE(r.calibration.has_value());
  ASSERT_EQ(r.calibration->intersection.candidates.size(), 1u);
  const fs::path plots = dir / "report" / "plots";
  for (const char* kpi : {"coi", "daor"}) {
    const fs::path p = plots / (std::string("contour-a-") + kpi);
    expect_png(p.string() + ".png");
    const std::string svg = expect_svg(p.string() + ".svg");
    const std::string gp = slurp(p.string() + ".png.gp");
    EXPECT_EQ(count(gp, "$grid << EOD"), 1u);
    const auto g0 = gp.find("$grid << EOD"), g1 = gp.find("EOD\n", g0 + 12);
    EXPECT_EQ(count(gp.substr(g0, g1 - g0), "\n\n"), 101u) << "101 x-rows of the evaluated grid";
    EXPECT_NE(gp.find("$design << EOD\n0 0\n0 0.5\n0 1\n0.5 0\n"), std::string::npos);
    EXPECT_NE(gp.find("set cntrparam levels discrete "), std::string::npos);
    EXPECT_NE(gp.find("$band << EOD"), std::string::npos) << "the CI region, shaded";
    EXPECT_NE(svg.find("<title>inside the measured 95 % CI</title>"), std::string::npos);
    EXPECT_NE(svg.find("<title>design points</title>"), std::string::npos);
  }
  // The evaluated grid is the bilinear surface: coi = 10 mu_s at (0.5, 0.25) (row 50, column 25).
  EXPECT_NE(slurp(plots / "contour-a-coi.png.gp").find("\n0.5 0.25 2.5\n"), std::string::npos);
  expect_png(plots / "intersection.png");
  const std::string svg = expect_svg(plots / "intersection.svg");
  const std::string gp = slurp(plots / "intersection.png.gp");
  // Two regions, the intersection, the candidate, the midpoint, the paper's two sets.
  EXPECT_EQ(count(gp, "$region"), 4u);  // two datablocks, each plotted once
  EXPECT_EQ(count(svg, "<title>a coi: 2 .. 6</title>") + count(svg, "<title>a daor: 36 .. 40</title>"), 2u);
  EXPECT_EQ(count(svg, "<title>intersection (every KPI)</title>"), 1u);
  EXPECT_EQ(count(svg, "<title>midpoint (centroid of the largest part)</title>"), 1u);
  EXPECT_NE(gp.find("$midpoint << EOD\n0.4"), std::string::npos);
  EXPECT_NE(gp.find("'midpoint mu_r = 0.400, mu_s = 0.400'"), std::string::npos);
  EXPECT_NE(gp.find("'reference mu_r = 0.284, mu_s = 0.643'"), std::string::npos);
  EXPECT_NE(gp.find("'reference mu_r = 0.367, mu_s = 0.429'"), std::string::npos);
  EXPECT_EQ(count(gp, "$reference << EOD\n0.367 0.429\n0.284 0.643\nEOD"), 1u) << gp;
}

// A Latin hypercube over the same plane: 12 scattered points, the same linear KPIs. Its report
// fits a quadratic per KPI, states its leave-one-out error and draws the same rectangle.
TEST_F(Report, AScatteredDesignsReportFitsQuadraticsAndStatesTheirLeaveOneOutError) {
  std::vector<Record> records;
  const double halton2[] = {0.5, 0.25, 0.75, 0.125, 0.625, 0.375, 0.875, 0.0625, 0.5625, 0.3125};
  const double halton3[] = {1.0 / 3, 2.0 / 3, 1.0 / 9, 4.0 / 9,  7.0 / 9,
                            2.0 / 9, 5.0 / 9, 8.0 / 9, 1.0 / 27, 10.0 / 27};
  std::vector<std::pair<double, double>> pts = {{0, 0}, {1, 1}};
  for (int k = 0; k < 10; ++k) pts.emplace_back(halton2[k], halton3[k]);
  for (std::size_t k = 0; k < pts.size(); ++k) {
    Record r;
    r.run_id = "lhs" + std::to_string(k);
    r.case_name = "a";
    r.status = "done";
    r.factors = {{"mu_r", pts[k].first}, {"mu_s", pts[k].second}};
    r.kpis = {{"coi", 10.0 * pts[k].second}, {"daor", 30.0 + 20.0 * pts[k].first}};
    records.push_back(r);
  }
  write_campaign(records);
  std::ofstream(dir / "campaign" / "campaign.toml")
      << "[campaign]\nname = \"lhs\"\n[design]\nkind = \"latin_hypercube\"\nsamples = 12\nseed = 7\n"
         "[[design.factor]]\nname = \"mu_r\"\npath = \"interactions.particle_particle.mu_r\"\nlo = 0.0\nhi = 1.0\n"
         "[[design.factor]]\nname = \"mu_s\"\npath = \"interactions.particle_particle.mu_s\"\nlo = 0.0\nhi = 1.0\n"
         "[[case]]\nname = \"a\"\nsetup = \"drum\"\n";
  write_bands(dir / "m.toml");
  ReportOptions o;
  o.compare = {dir / "m.toml"};
  o.plots = have_gnuplot();
  const ReportResult r = write_report(dir / "campaign", dir / "report", o);
  ASSERT_TRUE(r.calibration.has_value());
  for (const auto& region : r.calibration->regions) EXPECT_EQ(region.surface, "quadratic");
  ASSERT_EQ(r.calibration->intersection.candidates.size(), 1u);
  EXPECT_NEAR(r.calibration->intersection.candidates[0].centroid.x(), 0.4, 1e-8);
  EXPECT_NEAR(r.calibration->intersection.candidates[0].centroid.y(), 0.4, 1e-8);
  EXPECT_NE(slurp(dir / "report" / "calibration.md").find("quadratic fit over 12 runs"), std::string::npos);
  EXPECT_NE(slurp(dir / "report" / "calibration.json").find("\"loo_rms\""), std::string::npos);
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed (Debian package gnuplot-nox)";
  const std::string gp = slurp(dir / "report" / "plots" / "contour-a-coi.png.gp");
  EXPECT_NE(gp.find("(quadratic fit, leave-one-out RMS "), std::string::npos) << gp;
  // The evaluated grid is the fitted quadratic, here exactly coi = 10 mu_s: 2.5 at mu_s = 0.25
  // (the bounding box of the points is [0, 1]^2).
  EXPECT_NE(gp.find("\n0.5 0.25 2.5\n"), std::string::npos);
  expect_png(dir / "report" / "plots" / "intersection.png");
}

TEST_F(Report, ContourPlotsComeInTheAskedFormatsWithTheSharedPlotStyle) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed (Debian package gnuplot-nox)";
  write_campaign(grid_records());
  ReportOptions o;
  o.formats = {kpi::ImageFormat::Pdf, kpi::ImageFormat::Png};
  const ReportResult r = write_report(dir / "campaign", dir / "report", o);
  const fs::path plots = dir / "report" / "plots";
  for (const char* kpi : {"coi", "daor"}) {
    const fs::path p = plots / (std::string("contour-a-") + kpi);
    EXPECT_EQ(slurp(p.string() + ".pdf").rfind("%PDF-", 0), 0u) << "a PDF file";
    expect_png(p.string() + ".png");
    EXPECT_FALSE(fs::exists(p.string() + ".svg")) << "SVG not asked for";
    // The head every flowlayer plot script has (`plot --format pdf` writes the same): the
    // terminal at 1000 x 800 px as inches with the shared font, the grid, the viridis palette.
    const std::string pdf = slurp(p.string() + ".pdf.gp"), png = slurp(p.string() + ".png.gp");
    EXPECT_NE(pdf.find("set terminal pdfcairo size 10in,8in enhanced font 'Sans,9'\n"), std::string::npos) << pdf;
    EXPECT_NE(png.find("  set terminal pngcairo size 1000,800 enhanced font 'Sans,11'\n"), std::string::npos) << png;
    for (const std::string* gp : {&pdf, &png}) {
      EXPECT_NE(gp->find("set palette defined (0 '#440154', 0.25 '#3b528b', 0.5 '#21918c', 0.75 '#5ec962', 1 "
                         "'#fde725')\n"),
                std::string::npos);
      EXPECT_NE(gp->find("set datafile missing 'NaN'\nset grid\n"), std::string::npos);
    }
    // One body: the two scripts differ only in their terminal lines and output names.
    EXPECT_EQ(pdf.substr(pdf.find("set title")), png.substr(png.find("set title")));
  }
  EXPECT_NE(r.markdown.find("- plots/contour-a-coi.pdf (also .png)\n"), std::string::npos) << r.markdown;
}

TEST_F(Report, AnIncompleteGridHasNoContourAndNoGnuplotMeansANote) {
  auto records = grid_records();
  records.pop_back();
  write_campaign(records);
  const char* old = std::getenv("FLOWLAYER_GNUPLOT");
  const std::string saved = old ? old : "";
  if (have_gnuplot()) {
    const ReportResult r = write_report(dir / "campaign", dir / "report");
    EXPECT_TRUE(r.plots_note.empty());
    EXPECT_FALSE(fs::exists(dir / "report" / "plots" / "contour-a-coi.png"));
  }
  ::setenv("FLOWLAYER_GNUPLOT", "/nonexistent/gnuplot", 1);
  const ReportResult r = write_report(dir / "campaign", dir / "report2");
  if (old) {
    ::setenv("FLOWLAYER_GNUPLOT", saved.c_str(), 1);
  } else {
    ::unsetenv("FLOWLAYER_GNUPLOT");
  }
  EXPECT_NE(r.plots_note.find("gnuplot-nox"), std::string::npos);
  EXPECT_NE(slurp(dir / "report2" / "report.md").find("gnuplot-nox"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "report2" / "runs.csv"));
}

// ---------------------------------------------------------------------------------------------
// Hostile names: each payload would create a sentinel file if gnuplot obeyed it.

std::string payload(const fs::path& sentinel, int k) {
  const std::string t = sentinel.string();
  switch (k % 4) {
    case 0:
      return "x'; system('touch " + t + "'); y='";
    case 1:
      return "a\nsystem('touch " + t + "')\n#";
    case 2:
      return "`touch " + t + "`";
    default:
      return "t'\n!touch " + t + "\nEOD\n\\";
  }
}

TEST_F(Report, HostileCaseKpiFactorAndSourceNamesNeverRunCode) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed (Debian package gnuplot-nox)";
  const auto sentinel = [&](int k) { return dir / ("PWNED" + std::to_string(k)); };
  const auto records = grid_records(payload(sentinel(0), 0), payload(sentinel(1), 1), payload(sentinel(2), 2),
                                    payload(sentinel(3), 3), payload(sentinel(4), 0) + "z");
  const auto surfaces = case_surfaces(records);
  const auto [xf, yf] = two_factors(records);
  std::vector<Target> targets;
  for (const auto& s : surfaces)
    targets.push_back({s.case_name, s.kpi, s.kpi.front() == 'a' ? 2.0 : 36.0, s.kpi.front() == 'a' ? 6.0 : 40.0,
                       payload(sentinel(5), 1)});
  const Calibration c = calibrate(records, targets);
  ASSERT_FALSE(c.intersection.empty);
  const fs::path out = dir / "plots";
  fs::create_directories(out);
  std::vector<fs::path> files = write_contour_plots(surfaces, xf, yf, &c, out);
  const std::vector<ReferencePoint> refs = {{0.4, 0.4, payload(sentinel(6), 3)}};
  for (auto& f : write_intersection_plot(c, surfaces, refs, out)) files.push_back(f);
  std::vector<calibration::Contrast> contrasts;
  for (int k = 0; k < 4; ++k) contrasts.push_back({payload(sentinel(7 + k), k), {1, -1, 1, -1}, true});
  contrasts.push_back({"b", {1, 1, -1, -1}, false});
  Screening s{payload(sentinel(11), 2), payload(sentinel(12), 3), {0, 1, 2, 3, 4}, std::nullopt, 4, ""};
  s.effects = calibration::main_effects(contrasts, std::vector<std::vector<double>>{{1.0}, {2.0}, {4.0}, {3.0}});
  for (auto& f : write_pareto_plots({s}, out)) files.push_back(f);
  EXPECT_EQ(files.size(), 2u * 2u + 2u + 2u);
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    if (f.extension() == ".png") expect_png(f);
    if (f.extension() == ".svg") (void)expect_svg(f);
    EXPECT_EQ(f.filename().string().find_first_of("'`\n;!\\ "), std::string::npos) << "a safe file name";
    std::istringstream lines(slurp(f.string() + ".gp"));
    for (std::string line; std::getline(lines, line);) {
      EXPECT_NE(line.rfind("system(", 0), 0u) << line;
      EXPECT_NE(line.rfind("!touch", 0), 0u) << line;
    }
  }
  for (int k = 0; k < 13; ++k) EXPECT_FALSE(fs::exists(sentinel(k))) << "payload " << k << " ran";
  for (const auto& e : fs::recursive_directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".flowlayer-plot-"), std::string::npos) << e.path();
}

}  // namespace
}  // namespace fl::sim::campaign
