// The protocols as setup files: each overlay of datasets/setups (KIND.PROTOCOL.toml) applied
// to the built-in defaults gives exactly the parameters of the C++ protocol it replaces
// (tools/cmd_simulate.cpp drum_protocol, tools/cmd_heap.cpp ledge_params / incline_params);
// the order defaults -> overlay -> user file; unknown protocols; $FLOWLAYER_SETUPS.
#include "analysis/io/error.hpp"
#include "members.hpp"
#include "sim/setup_io.hpp"

#include <gtest/gtest.h>

#include <unistd.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace fl::sim::test {
namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------
// The reference: the assignments of the C++ protocols, copied (the specification being moved).

dem::DrumParams drum_quick() {
  dem::DrumParams p;
  p.particle.shear_modulus = 3.3e6;
  p.timestep_fraction = 0.45;
  p.fill_rate = 0.11;
  p.fill_time = p.fill_mass / p.fill_rate;
  p.settle_time = 0.25;
  p.rotation_time = 1.0;
  return p;
}

dem::LedgeParams ledge_quick() {
  dem::LedgeParams p;
  p.particle.shear_modulus = 3.3e6;
  p.timestep_fraction = 0.32;
  return p;
}

dem::LedgeParams ledge_reduced() {
  dem::LedgeParams p;
  p.length /= 3.0;
  p.height /= 3.0;
  p.ledge_height = 0.004;
  p.width = 5.0 * dem::kLedgeD50;
  p.fill_mass = 0.289 / 9.0 * (p.width / 0.0152);
  p.fill_rate = p.fill_mass / 0.3;
  p.fill_bottom = 0.055;
  p.particle.shear_modulus = 0.33e6;
  p.timestep_fraction = 0.25;
  p.settle_time = 0.2;
  p.hatch_time = 0.5;
  p.hatch_travel = 0.05;
  p.quiet_time = 0.5;
  p.max_time = 4.0;
  return p;
}

dem::InclineParams incline_quick() {
  dem::InclineParams p;
  p.particle.shear_modulus = 3.3e6;
  p.timestep_fraction = 0.45;
  return p;
}

dem::InclineParams incline_reduced() {
  dem::InclineParams p;
  const double f = 1.0 / 3.0;
  for (double* v : {&p.bin_length, &p.bin_height, &p.segment1_length, &p.segment2_length, &p.side_wall_height,
                    &p.receiver_length, &p.receiver_depth, &p.receiver_drop, &p.receiver_offset, &p.pivot_depth})
    *v *= f;
  p.periodic_width = 5.0 * dem::kLedgeD50;
  p.fill_mass = 0.5 * f * f * (p.periodic_width / p.bin_width);
  p.fill_rate = p.fill_mass / 0.5;
  p.fill_bottom = 0.045;
  p.settle_time = 0.5;
  p.hatch_travel = 0.25;
  p.hatch_settle = 1.0;
  p.after_tilt = 2.0;
  p.particle.shear_modulus = 0.33e6;
  p.timestep_fraction = 0.38;
  return p;
}

// ---------------------------------------------------------------------------------------------

/// The shipped overlays, whatever the environment of the test run says.
class Protocols : public ::testing::Test {
 protected:
  void SetUp() override { ::unsetenv("FLOWLAYER_SETUPS"); }
};

TEST_F(Protocols, EachOverlayGivesTheParametersOfTheCppProtocol) {
  expect_same(resolve_setup(SetupKind::Drum, "quick").get<dem::DrumParams>(), drum_quick());
  expect_same(resolve_setup(SetupKind::Ledge, "quick").get<dem::LedgeParams>(), ledge_quick());
  expect_same(resolve_setup(SetupKind::Ledge, "reduced").get<dem::LedgeParams>(), ledge_reduced());
  expect_same(resolve_setup(SetupKind::Incline, "quick").get<dem::InclineParams>(), incline_quick());
  expect_same(resolve_setup(SetupKind::Incline, "reduced").get<dem::InclineParams>(), incline_reduced());
}

TEST_F(Protocols, PaperIsTheBuiltInDefaults) {
  expect_same(resolve_setup(SetupKind::Drum, "paper").get<dem::DrumParams>(), dem::DrumParams{});
  expect_same(resolve_setup(SetupKind::Ledge, "paper").get<dem::LedgeParams>(), dem::LedgeParams{});
  expect_same(resolve_setup(SetupKind::Incline, "paper").get<dem::InclineParams>(), dem::InclineParams{});
}

TEST_F(Protocols, TheShippedOverlaysAreListed) {
  EXPECT_EQ(protocol_names(SetupKind::Drum), (std::vector<std::string>{"paper", "quick"}));
  EXPECT_EQ(protocol_names(SetupKind::Ledge), (std::vector<std::string>{"paper", "quick", "reduced"}));
  EXPECT_EQ(protocol_names(SetupKind::Incline), (std::vector<std::string>{"paper", "quick", "reduced"}));
}

TEST_F(Protocols, UnknownProtocolListsTheAvailableOnes) {
  try {
    (void)resolve_setup(SetupKind::Ledge, "fast");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--protocol");
    EXPECT_EQ(e.value(), "fast");
    EXPECT_NE(std::string(e.what()).find("paper, quick, reduced"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)resolve_setup(SetupKind::Drum, "reduced"), InputError);
  EXPECT_THROW((void)resolve_setup(SetupKind::Drum, "../setups/drum.quick"), InputError);
}

class TempDir {
 public:
  TempDir() : path_(fs::temp_directory_path() / ("flowlayer_sim_" + std::to_string(::getpid()))) {
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  [[nodiscard]] const fs::path& path() const { return path_; }
  void write(const std::string& name, const std::string& text) const { std::ofstream(path_ / name) << text; }

 private:
  fs::path path_;
};

TEST_F(Protocols, TheUserSetupFileComesAfterTheOverlay) {
  const TempDir dir;
  dir.write("user.toml", "[protocol]\nrotation_time = 3.0\nsettle_time = 0.5\n");
  const auto p = resolve_setup(SetupKind::Drum, "quick", dir.path() / "user.toml").get<dem::DrumParams>();
  dem::DrumParams expected = drum_quick();
  expected.rotation_time = 3.0;
  expected.settle_time = 0.5;
  expect_same(p, expected);
  EXPECT_THROW((void)resolve_setup(SetupKind::Drum, "paper", dir.path() / "missing.toml"), InputError);
  dir.write("wrong.toml", "[setup]\nkind = \"incline\"\n");
  try {
    (void)resolve_setup(SetupKind::Drum, "quick", dir.path() / "wrong.toml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), (dir.path() / "wrong.toml").string());
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.field(), "setup.kind");
  }
}

TEST_F(Protocols, TheEnvironmentChoosesTheOverlayDirectory) {
  const TempDir dir;
  dir.write("drum.slow.toml", "[protocol]\nrpm = 5.0\n");
  dir.write("drum.broken.toml", "[protocol]\nrpm = \"fast\"\n");
  dir.write("ledge.other.toml", "");
  ASSERT_EQ(::setenv("FLOWLAYER_SETUPS", dir.path().c_str(), 1), 0);
  EXPECT_EQ(setups_directory(), dir.path());
  EXPECT_EQ(protocol_names(SetupKind::Drum), (std::vector<std::string>{"paper", "broken", "slow"}));
  EXPECT_EQ(resolve_setup(SetupKind::Drum, "slow").get<dem::DrumParams>().rpm, 5.0);
  EXPECT_THROW((void)resolve_setup(SetupKind::Drum, "quick"), InputError);
  try {
    (void)resolve_setup(SetupKind::Drum, "broken");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), (dir.path() / "drum.broken.toml").string());
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.field(), "protocol.rpm");
  }
  ASSERT_EQ(::unsetenv("FLOWLAYER_SETUPS"), 0);
  EXPECT_EQ(setups_directory(), fs::path(FLOWLAYER_SOURCE_DIR) / "datasets/setups");
}

}  // namespace
}  // namespace fl::sim::test
