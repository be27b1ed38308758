// The ledge and inclined surface setups: walls move as scheduled (hatch lift, tilt about the
// pivot), parameters are validated, setup files round-trip and bad ones name file/line/key.
#include "analysis/io/error.hpp"
#include "dem/setups/incline.hpp"
#include "dem/setups/ledge.hpp"
#include "sim/setup_io.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

namespace {

using fl::dem::Vec3;
constexpr double kDeg = std::numbers::pi / 180.0;

TEST(LedgeSetup, HatchLiftsAsScheduled) {
  fl::dem::LedgeParams p;  // paper geometry; hatch at 2 s, 1 m/s over 0.15 m
  auto sim = fl::dem::build_ledge(p);
  fl::dem::Wall& hatch = sim.system->wall(sim.hatch);
  const double z0 = 0.5 * (p.height + p.ledge_height);  // closed: centre of the plate above the ledge
  struct Case {
    double t, z;
  };
  for (const Case c : {Case{0.0, z0}, Case{1.999, z0}, Case{2.05, z0 + 0.05}, Case{2.1, z0 + 0.1},
                       Case{2.15, z0 + 0.15}, Case{5.0, z0 + 0.15}}) {
    hatch.update(c.t);
    EXPECT_NEAR(hatch.point().z(), c.z, 1e-12) << "t = " << c.t;
    EXPECT_NEAR(hatch.point().y(), p.length, 1e-15);
  }
  hatch.update(2.05);
  EXPECT_NEAR(hatch.velocity_at(hatch.point()).z(), 1.0, 1e-12);
  hatch.update(3.0);
  EXPECT_NEAR(hatch.velocity_at(hatch.point()).norm(), 0.0, 1e-15);
  // The ledge and the back plate stay.
  fl::dem::Wall& ledge = sim.system->wall(sim.ledge);
  ledge.update(10.0);
  EXPECT_NEAR(ledge.point().z(), 0.5 * p.ledge_height, 1e-15);
  EXPECT_NEAR(ledge.point().y(), p.ledge_position(), 1e-15);
}

TEST(LedgeSetup, PeriodicWidthAndTimeStep) {
  fl::dem::LedgeParams p;
  auto sim = fl::dem::build_ledge(p);
  const auto& d = sim.system->config().domain;
  EXPECT_TRUE(d.periodic[0]);
  EXPECT_FALSE(d.periodic[1]);
  EXPECT_NEAR(d.hi.x() - d.lo.x(), 0.0152, 1e-15);
  // Table 5: 40 % of the Rayleigh step of the smallest particle = 3.31e-6 s.
  EXPECT_NEAR(sim.system->dt(), 3.31e-6, 0.01e-6);
}

TEST(LedgeSetup, ImpossibleValuesNameTheField) {
  fl::dem::LedgeParams p;
  p.width = 0.005;  // below twice the largest diameter (3.58 mm)
  try {
    p.validate();
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("width"), std::string::npos) << e.what();
  }
  p = {};
  p.hatch_speed = 0.0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = {};
  p.timestep_fraction = 1.2;
  EXPECT_THROW(p.validate(), std::invalid_argument);
}

TEST(LedgeSetup, LeaversArePastTheHatchOrBelowTheFloor) {
  fl::dem::LedgeParams p;
  auto sim = fl::dem::build_ledge(p);
  fl::dem::System& s = *sim.system;
  const double r = 0.5e-3, dmax = p.psd.max_diameter();
  s.add_particle(Vec3(0.0, 0.5 * p.length, 0.01), Vec3::Zero(), r, 0);                // in the box
  s.add_particle(Vec3(0.0, p.length + 0.5 * dmax, 0.01), Vec3::Zero(), r, 0);         // in the opening
  s.add_particle(Vec3(0.0, p.length + 1.5 * dmax, 0.01), Vec3::Zero(), r, 0);         // out
  s.add_particle(Vec3(0.0, p.length + 0.5 * dmax, -1.5 * dmax), Vec3::Zero(), r, 0);  // fell
  const auto f = fl::dem::ledge_leavers(s, p);
  ASSERT_EQ(f.size(), 4u);
  EXPECT_EQ(f[0], 0);
  EXPECT_EQ(f[1], 0);
  EXPECT_EQ(f[2], 1);
  EXPECT_EQ(f[3], 1);
}

TEST(InclineSetup, SurfaceTiltsAboutThePivotAsScheduled) {
  fl::dem::InclineParams p;  // fill 0.5 s, settle 1.5 s, hatch 2 s: tilt from 4 s at 1.9 deg/s
  ASSERT_NEAR(p.tilt_start(), 4.0, 1e-12);
  ASSERT_NEAR(p.tilt_time(), 21.0, 1e-9);
  auto sim = fl::dem::build_incline(p);
  fl::dem::Wall& bottom = sim.system->wall(sim.bottom);
  const Vec3 pv(p.x_end(), 0.0, -p.pivot_depth);
  const Vec3 c0 = bottom.point();  // t = 0 centre of the first bottom plate
  for (double t : {0.0, 3.9, 4.0, 10.0, 25.0, 30.0}) {
    bottom.update(t);
    const double phi = 1.9 * std::clamp(t - 4.0, 0.0, 21.0) * kDeg;
    // Rotation about +y by phi: (x, z) -> (x cos + z sin, -x sin + z cos) about the pivot.
    const Vec3 d = c0 - pv;
    const Vec3 expect =
        pv + Vec3(d.x() * std::cos(phi) + d.z() * std::sin(phi), d.y(), -d.x() * std::sin(phi) + d.z() * std::cos(phi));
    EXPECT_NEAR((bottom.point() - expect).norm(), 0.0, 1e-12) << "t = " << t;
    EXPECT_NEAR(std::acos(std::clamp(bottom.normal().z(), -1.0, 1.0)), phi, 1e-9) << "t = " << t;
    EXPECT_NEAR(p.tilt_deg(t), phi / kDeg, 1e-9);
  }
  // The top bin (upstream) rises.
  bottom.update(25.0);
  EXPECT_GT(bottom.point().z(), 0.1);
  // The hatch lifts by 0.6 m at 1 m/s from t = 2 s and then stays.
  fl::dem::Wall& hatch = sim.system->wall(sim.hatch);
  const double z0 = 0.5 * p.bin_height;
  hatch.update(1.99);
  EXPECT_NEAR(hatch.point().z(), z0, 1e-12);
  hatch.update(2.3);
  EXPECT_NEAR(hatch.point().z(), z0 + 0.3, 1e-12);
  hatch.update(20.0);
  EXPECT_NEAR(hatch.point().z(), z0 + 0.6, 1e-12);
  EXPECT_NEAR(hatch.point().x(), 0.0, 1e-15);
}

TEST(InclineSetup, SurfaceFrameInvertsTheTilt) {
  fl::dem::InclineParams p;
  const double t = 14.0;  // 19 deg
  const double phi = 19.0 * kDeg;
  const Vec3 pv = p.pivot();
  const Vec3 xs(0.1, 0.01, 0.02);
  const Vec3 d = xs - pv;
  const Vec3 lab =
      pv + Vec3(d.x() * std::cos(phi) + d.z() * std::sin(phi), d.y(), -d.x() * std::sin(phi) + d.z() * std::cos(phi));
  EXPECT_NEAR((fl::dem::to_surface_frame(p, lab, t) - xs).norm(), 0.0, 1e-12);
  EXPECT_EQ(fl::dem::incline_place(p, lab, t), fl::dem::InclinePlace::Surface);
  EXPECT_EQ(fl::dem::incline_place(p, Vec3(p.receiver_x0() + 0.05, 0.0, p.receiver_floor() + 0.01), t),
            fl::dem::InclinePlace::Receiver);
  EXPECT_EQ(fl::dem::incline_place(p, Vec3(p.receiver_x1() + 0.05, 0.0, p.receiver_floor() + 0.01), t),
            fl::dem::InclinePlace::Lost);
}

TEST(InclineSetup, SlowRateReachesTheSameFinalAngle) {
  fl::dem::InclineParams p;
  p.tilt_rate_deg = 0.556;
  EXPECT_NEAR(p.tilt_time(), 39.9 / 0.556, 1e-9);
  EXPECT_NEAR(p.tilt_deg(p.tilt_end() + 1.0), 39.9, 1e-9);
}

TEST(HeapSetupFile, LedgeRoundTrip) {
  fl::dem::LedgeParams p;
  p.width = 0.0304;
  p.ledge_height = 0.01;
  p.particle_wood.mu_s = 0.45;
  p.seed = 7;
  const auto q = fl::sim::ledge_from_toml(fl::sim::to_toml(p), "round-trip");
  EXPECT_DOUBLE_EQ(q.width, 0.0304);
  EXPECT_DOUBLE_EQ(q.ledge_height, 0.01);
  EXPECT_DOUBLE_EQ(q.particle_wood.mu_s, 0.45);
  EXPECT_EQ(q.seed, 7u);
  EXPECT_EQ(q.psd.classes.size(), p.psd.classes.size());
}

TEST(HeapSetupFile, InclineRoundTrip) {
  fl::dem::InclineParams p;
  p.periodic_width = 0.01;
  p.segment1_bottom_perspex = true;
  p.tilt_rate_deg = 0.556;
  const auto q = fl::sim::incline_from_toml(fl::sim::to_toml(p), "round-trip");
  EXPECT_DOUBLE_EQ(q.periodic_width, 0.01);
  EXPECT_TRUE(q.segment1_bottom_perspex);
  EXPECT_DOUBLE_EQ(q.tilt_rate_deg, 0.556);
}

TEST(HeapSetupFile, ShippedFilesAreTheDefaults) {
  for (const char* name : {"ledge", "incline"}) {
    const std::string path = std::string(FLOWLAYER_SOURCE_DIR) + "/datasets/setups/" + name + ".toml";
    std::ifstream in(path);
    ASSERT_TRUE(in) << path;
    std::ostringstream text;
    text << in.rdbuf();
    if (std::string(name) == "ledge") {
      const auto p = fl::sim::ledge_from_toml(text.str(), path);
      const fl::dem::LedgeParams d;
      EXPECT_EQ(fl::sim::to_toml(p), fl::sim::to_toml(d));
    } else {
      const auto p = fl::sim::incline_from_toml(text.str(), path);
      const fl::dem::InclineParams d;
      EXPECT_EQ(fl::sim::to_toml(p), fl::sim::to_toml(d));
    }
  }
}

TEST(HeapSetupFile, ErrorsNameFileLineAndKey) {
  const std::string text = "[geometry]\nlength = 0.2\nlenght = 0.3\n";
  try {
    (void)fl::sim::ledge_from_toml(text, "bad.toml");
    FAIL() << "no throw";
  } catch (const fl::InputError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("bad.toml"), std::string::npos) << w;
    EXPECT_NE(w.find("geometry.lenght"), std::string::npos) << w;
    EXPECT_NE(w.find('3'), std::string::npos) << w;
  }
  EXPECT_THROW((void)fl::sim::ledge_from_toml("[protocol]\nhatch_speed = \"fast\"\n", "bad.toml"), fl::InputError);
  EXPECT_THROW((void)fl::sim::ledge_from_toml("[protocol]\nhatch_speed = -1.0\n", "bad.toml"), fl::InputError);
  EXPECT_THROW((void)fl::sim::incline_from_toml("[setup]\nkind = \"ledge\"\n", "bad.toml"), fl::InputError);
}

}  // namespace
