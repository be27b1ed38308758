// Setup files: the drum setup round-trips through TOML, the shipped file is the paper's
// drum, and bad files are reported with file, line and key.
#include "analysis/io/error.hpp"
#include "sim/setup_io.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

using fl::sim::drum_from_toml;
using fl::sim::to_toml;

namespace {
std::string read(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

TEST(SetupFile, DrumParametersRoundTripThroughToml) {
  fl::dem::DrumParams p;
  p.diameter = 0.1;
  p.rpm = 10.0;
  p.particle_particle = {0.4, 0.429, 0.367};
  p.particle_plates = {0.5, 0.0, 0.0};
  p.law.rolling = fl::dem::RollingModel::A;
  p.psd.classes = {{1.0, 40.0}, {1.5, 60.0}};
  p.seed = 99;
  const fl::dem::DrumParams q = drum_from_toml(to_toml(p), "roundtrip.toml");
  EXPECT_EQ(q.diameter, p.diameter);
  EXPECT_EQ(q.rpm, p.rpm);
  EXPECT_EQ(q.particle_particle.mu_s, 0.429);
  EXPECT_EQ(q.particle_particle.mu_r, 0.367);
  EXPECT_EQ(q.particle_plates.mu_s, 0.0);
  EXPECT_EQ(q.law.rolling, fl::dem::RollingModel::A);
  ASSERT_EQ(q.psd.classes.size(), 2u);
  EXPECT_EQ(q.psd.classes[1].scale, 1.5);
  EXPECT_EQ(q.seed, 99u);
  EXPECT_EQ(to_toml(q), to_toml(p));
}

TEST(SetupFile, ShippedDrumFileIsThePapersDrum) {
  const std::string path = std::string(FLOWLAYER_SOURCE_DIR) + "/datasets/setups/drum.toml";
  const fl::dem::DrumParams p = drum_from_toml(read(path), path);
  // Values from the paper (Fig. 6, Tables 3, 4, 7; §4.3), not from the code's defaults.
  EXPECT_EQ(p.diameter, 0.084);
  EXPECT_EQ(p.width, 0.020);
  EXPECT_EQ(p.fill_mass, 0.0275);
  EXPECT_EQ(p.particle.density, 1047.0);
  EXPECT_EQ(p.particle.shear_modulus, 33e6);
  EXPECT_EQ(p.particle.poisson, 0.227);
  EXPECT_EQ(p.particle_particle.mu_s, 0.643);
  EXPECT_EQ(p.particle_particle.mu_r, 0.284);
  EXPECT_EQ(p.particle_particle.restitution, 0.5);
  EXPECT_EQ(p.timestep_fraction, 0.6);
  EXPECT_EQ(p.settle_time, 1.0);
  EXPECT_EQ(p.rotation_time, 20.0);
  EXPECT_EQ(p.psd.base_diameter, 1.862e-3);
  ASSERT_EQ(p.psd.classes.size(), 6u);
  EXPECT_EQ(p.psd.classes[2].mass_fraction, 52.559);
}

TEST(SetupFile, UnknownKeyIsReportedWithFileLineAndKey) {
  const std::string text = "[protocol]\nrpm = 10\nrmp = 60\n";
  try {
    drum_from_toml(text, "typo.toml");
    FAIL();
  } catch (const fl::InputError& e) {
    EXPECT_EQ(e.file(), "typo.toml");
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.field(), "protocol.rmp");
  }
}

TEST(SetupFile, WrongTypeAndImpossibleValuesAreReported) {
  try {
    drum_from_toml("[geometry]\ndiameter = \"big\"\n", "type.toml");
    FAIL();
  } catch (const fl::InputError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.field(), "geometry.diameter");
  }
  try {
    drum_from_toml("[protocol]\ntimestep_fraction = 1.5\n", "dt.toml");
    FAIL();
  } catch (const fl::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("timestep_fraction"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("dt.toml"), std::string::npos) << e.what();
  }
  try {
    drum_from_toml("[protocol\nrpm = 1\n", "syntax.toml");
    FAIL();
  } catch (const fl::InputError& e) {
    EXPECT_EQ(e.line(), 1);
  }
}
