// The decks' values against numbers derived here from the setup file's own values: Young's
// moduli from G and nu, the time step from the Rayleigh formula, the drum's rotation rate and
// start from rpm and the protocol, LAMMPS' per-pair coefficients from E*, G* and eq. 7.
#include "analysis/io/error.hpp"
#include "export_test_util.hpp"
#include "sim/export/export.hpp"
#include "sim/export/law_map.hpp"
#include "sim/export/stl.hpp"
#include "sim/setup_io.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <vector>

namespace {

using namespace fl::sim::exporting;
using fl::test_export::field_after;
using fl::test_export::line_with;
using fl::test_export::numbers_after;

// tests/diagnose/data/tiny_drum.toml: G = 3.3 MPa, nu = 0.227 (the default), rho = 1047, the
// smallest diameter 0.9 x 3 mm, 45 % of the Rayleigh time, fill 0.06 s + settle 0.3 s, 30 rpm.
constexpr double kG = 3.3e6, kNu = 0.227, kRho = 1047.0, kRmin = 0.5 * 0.9 * 3.0e-3, kFraction = 0.45;

ExportModel tiny_drum() { return make_export_model(fl::test_export::tiny_drum_setup()); }

std::string deck(Engine e, const ExportModel& m) { return deck_files(e, m, "tiny_drum").front().second; }

double rayleigh_dt() { return kFraction * M_PI * kRmin * std::sqrt(kRho / kG) / (0.1631 * kNu + 0.8766); }

TEST(ExportLiggghts, MaterialsTimestepAndRotation) {
  const ExportModel m = tiny_drum();
  const std::string d = deck(Engine::Liggghts, m);
  const auto E = numbers_after(line_with(d, "youngsModulus peratomtype"), "peratomtype");
  ASSERT_EQ(E.size(), 3u);  // particle, steel drum, glass plates
  EXPECT_NEAR(E[0], 2.0 * kG * (1.0 + kNu), 1e-6);
  EXPECT_NEAR(E[1], 2.0 * 77e9 * 1.29, 1.0);
  EXPECT_NEAR(E[2], 2.0 * 26e9 * 1.22, 1.0);
  EXPECT_NEAR(field_after(d, "timestep"), rayleigh_dt(), 1e-12 * rayleigh_dt());
  // The shell turns at 30 rpm = pi rad/s about +y from t = 0.06 + 0.3 s.
  const std::string w = line_with(d, "variable wall1_w equal");
  const auto jump = w.find("+(");
  ASSERT_NE(jump, std::string::npos) << w;
  EXPECT_NEAR(std::stod(w.substr(jump + 2)), 30.0 * 2.0 * M_PI / 60.0, 1e-14) << w;
  const auto on = w.find("(v_t>=");
  ASSERT_NE(on, std::string::npos) << w;
  EXPECT_NEAR(std::stod(w.substr(on + 6)), 0.06 + 0.3, 1e-15) << w;
  EXPECT_NE(line_with(d, "fix wall1_move").find("rotate/variable origin 0 0 0 axis 0 1 0 omega v_wall1_w"),
            std::string::npos);
  EXPECT_NEAR(field_after(d, "run"), std::round(3.36 / rayleigh_dt()), 0.5);
  // The paper's law: model C with the tangent stiffness is epsd3 with 1.5 lambda_r = 4.5.
  EXPECT_NE(line_with(d, "pair_style").find("rolling_friction epsd3"), std::string::npos);
  EXPECT_DOUBLE_EQ(field_after(d, "fix m6 all property/global rollingStiffness scalar"), 4.5);
  EXPECT_NE(d.find("insert/rate/region"), std::string::npos);
  EXPECT_NE(d.find("dump.flowlayer id type x y z vx vy vz omegax omegay omegaz radius mass"), std::string::npos);
}

TEST(ExportLiggghts, ParityLawIsEpsd2) {
  fl::sim::Setup s = fl::test_export::tiny_drum_setup();
  auto& law = s.get<fl::dem::DrumParams>().law;
  law.rolling_stiffness = fl::dem::RollingStiffness::Epsd2;
  law.history_keep_magnitude = false;
  const std::string d = deck(Engine::Liggghts, make_export_model(s));
  EXPECT_NE(line_with(d, "pair_style").find("model hertz tangential history rolling_friction epsd2"),
            std::string::npos);
  EXPECT_EQ(d.find("rollingStiffness"), std::string::npos);
}

TEST(ExportLammps, PairCoefficientsReproduceOurLaw) {
  const std::string d = deck(Engine::Lammps, tiny_drum());
  const auto c = numbers_after(line_with(d, "pair_coeff      1 1"), "hertz/material");
  ASSERT_GE(c.size(), 3u);
  // Same material: E* = E / (2 (1 - nu^2)), G* = E / (4 (2 - nu)(1 + nu)).
  const double E = 2.0 * kG * (1.0 + kNu), Es = E / (2.0 * (1.0 - kNu * kNu)),
               Gs = E / (4.0 * (2.0 - kNu) * (1.0 + kNu));
  EXPECT_NEAR(c[0], 2.0 * Es, 1e-6 * Es);
  EXPECT_EQ(c[2], 0.0);
  // Tsuji's alpha(e') (LAMMPS documentation polynomial) must equal sqrt(5) beta(0.5).
  const double e = c[1], l = std::log(0.5), beta = -l / std::sqrt(l * l + M_PI * M_PI);
  const double alpha = 1.2728 - 4.2783 * e + 11.087 * e * e - 22.348 * e * e * e + 27.467 * std::pow(e, 4) -
                       18.022 * std::pow(e, 5) + 4.8218 * std::pow(e, 6);
  EXPECT_NEAR(alpha, std::sqrt(5.0) * beta, 1e-10);
  const auto t = numbers_after(line_with(d, "pair_coeff      1 1"), "tangential mindlin");
  ASSERT_GE(t.size(), 3u);
  EXPECT_NEAR(t[0], 8.0 * Gs, 1e-6 * Gs);
  EXPECT_NEAR(t[1], std::sqrt(2.0 * (1.0 - kNu) / (2.0 - kNu)), 1e-12);
  EXPECT_DOUBLE_EQ(t[2], 0.5);
  // The drum: a y-cylinder of radius 20 mm with open ends, turning about +y.
  const std::string r = line_with(d, "region          wall1");
  EXPECT_NE(r.find("cylinder y 0 0 0.02 -0.01 0.01 side in open 1 open 2 units box rotate v_wall1_theta 0 0 0 0 1 0"),
            std::string::npos)
      << r;
  EXPECT_NEAR(field_after(d, "timestep"), rayleigh_dt(), 1e-12 * rayleigh_dt());
}

/// The six numbers of `id`'s `region ... block` line (empty if none).
std::vector<double> block_of(const std::string& d, const std::string& id) {
  return numbers_after(line_with(d, "region          " + id + " block"), id + " block");
}

void expect_box(const std::vector<double>& got, const std::vector<double>& want, const std::string& what) {
  ASSERT_EQ(got.size(), 6u) << what;
  for (std::size_t k = 0; k < 6; ++k) EXPECT_NEAR(got[k], want[k], 1e-12) << what << " bound " << k;
}

TEST(ExportLammps, LedgeWallsAreFlatBlocksAtThePlates) {
  // The default ledge: W = 0.0152 (walls span x in [-W, W]), L = 0.183, H = 0.25, lip 8 mm
  // high at y = L, the hatch above it lifted along +z at 1 m/s from 2 s to 2.15 s.
  const double W = 0.0152, L = 0.183, H = 0.25, h = 0.008;
  const std::string d = deck(Engine::Lammps, make_export_model(fl::sim::Setup::defaults(fl::sim::SetupKind::Ledge)));
  expect_box(block_of(d, "wall1"), {-W, W, 0.0, L, 0.0, 0.0}, "floor");
  expect_box(block_of(d, "wall2"), {-W, W, 0.0, 0.0, 0.0, H}, "back plate");
  expect_box(block_of(d, "wall3"), {-W, W, L, L, 0.0, h}, "ledge lip");
  expect_box(block_of(d, "wall4"), {-W, W, L, L, h, H}, "hatch");
  EXPECT_NE(line_with(d, "# wall4: 'hatch'"), "");
  EXPECT_NE(
      line_with(d, "region          wall4 block").find("side out units box move v_wall4_dx v_wall4_dy v_wall4_dz"),
      std::string::npos);
  EXPECT_EQ(line_with(d, "region          wall1 block").find("move"), std::string::npos);
  EXPECT_NE(line_with(d, "variable        wall4_dz equal 1*("), "");
  for (const char* id : {"wall1", "wall2", "wall3", "wall4"})
    EXPECT_NE(line_with(d, std::string("fix             ") + id + "_f all wall/gran/region granular"), "") << id;
}

TEST(ExportLammps, InclinePlatesTiltAboutThePivot) {
  // The default incline: segment 1 0.2 m, the top bin 0.1 m long and 0.068 m wide, segment 2
  // 0.212 m and 0.074 m wide; the pivot at (0.412, 0, -0.02) on +y.
  const std::string d = deck(Engine::Lammps, make_export_model(fl::sim::Setup::defaults(fl::sim::SetupKind::Incline)));
  expect_box(block_of(d, "wall1"), {-0.1, 0.2, -0.034, 0.034, 0.0, 0.0}, "bottom 1");
  expect_box(block_of(d, "wall2"), {0.2, 0.412, -0.037, 0.037, 0.0, 0.0}, "bottom 2");
  expect_box(block_of(d, "wall3"), {-0.1, -0.1, -0.034, 0.034, 0.0, 0.2}, "back wall");
  const auto r = numbers_after(line_with(d, "region          wall1 block"), "rotate v_wall1_theta");
  ASSERT_EQ(r.size(), 6u);
  const std::vector<double> want{0.412, 0.0, -0.02, 0.0, 1.0, 0.0};
  for (std::size_t k = 0; k < 6; ++k) EXPECT_NEAR(r[k], want[k], 1e-12) << k;
}

TEST(ExportLammps, AnObliqueRectangleIsRefusedByName) {
  ExportModel m = make_export_model(fl::sim::Setup::defaults(fl::sim::SetupKind::Ledge));
  const double c = std::cos(0.3), s = std::sin(0.3);
  m.walls[1] = fl::dem::Wall::rectangle("slanted plate", {0, 0, 0}, {0, s, c}, {1, 0, 0}, 0.01, 0.01, 0);
  try {
    (void)deck(Engine::Lammps, m);
    FAIL() << "expected an InputError";
  } catch (const fl::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("slanted plate"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("axis-aligned"), std::string::npos) << e.what();
  }
}

TEST(ExportLaw, TsujiInverseClampsBelowAlphaZero) {
  // e = 0.05: beta = 0.69, sqrt(5) beta = 1.54 > alpha(0) = 1.2728: LAMMPS cannot damp as much.
  fl::dem::Material m{"p", 1000.0, 1e7, 0.3};
  const auto rc = representative_contact(fl::dem::Psd::paper_nabh4(), 1000.0, 1e7, 9.81, false);
  EXPECT_TRUE(lammps_pair({}, m, m, fl::dem::Interaction{0.05, 0.5, 0.1}, rc).tsuji_clamped);
  EXPECT_FALSE(lammps_pair({}, m, m, fl::dem::Interaction{0.5, 0.5, 0.1}, rc).tsuji_clamped);
}

TEST(ExportLaw, RestitutionForBetaInvertsEq7) {
  for (double e : {0.1, 0.5, 0.9}) {
    const double l = std::log(e), beta = -l / std::sqrt(l * l + M_PI * M_PI);
    EXPECT_NEAR(restitution_for_beta(beta), e, 1e-12);
  }
}

TEST(ExportStl, CylinderFacetsTangentNormalsAlongTheCrossSection) {
  const ExportModel m = tiny_drum();
  const fl::dem::Wall& w = m.walls.front();
  const int n = cylinder_facets(w.radius(), 1e-5);
  // Facets tangent to the circle: their vertex lines at R / cos(pi / n), at most 1e-5 outside.
  const double Rv = w.radius() / std::cos(M_PI / n);
  EXPECT_LE(Rv - w.radius(), 1e-5);
  EXPECT_GT(w.radius() / std::cos(M_PI / (n - 1)) - w.radius(), 1e-5);
  std::istringstream in(wall_stl(w, "drum", m.config.domain, n));
  std::string word;
  int vertices = 0, facets = 0;
  while (in >> word) {
    if (word == "vertex") {
      double x, y, z;
      in >> x >> y >> z;
      EXPECT_NEAR(std::hypot(x, z), Rv, 1e-12);
      EXPECT_NEAR(std::abs(y), 0.01, 1e-12);
      ++vertices;
    } else if (word == "normal") {
      double x, y, z;
      in >> x >> y >> z;
      EXPECT_NEAR(y, 0.0, 1e-9);
      ++facets;
    }
  }
  EXPECT_EQ(facets, 2 * n);
  EXPECT_EQ(vertices, 6 * n);
}

TEST(ExportModelTest, BedOfAnotherSetupIsRefused) {
  fl::sim::Checkpoint bed;
  bed.kind = "bed";
  bed.setup_kind = fl::sim::SetupKind::Ledge;
  EXPECT_THROW((void)make_export_model(fl::test_export::tiny_drum_setup(), bed, "b.h5"), fl::InputError);
}

}  // namespace
