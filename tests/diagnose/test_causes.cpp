// The registry of candidate causes: names, parameters, ranges and the values sampled around a
// base model.
#include "sim/diagnose/causes.hpp"

#include "analysis/io/error.hpp"
#include "sim/setup_io.hpp"

#include <gtest/gtest.h>

namespace fl::sim::diagnose {
namespace {

Setup drum_with(const std::string& overlay) {
  return read_setup(overlay, "test overlay", Setup::defaults(SetupKind::Drum));
}

const Cause& named(const std::string& name) {
  for (const Cause& c : causes_of(SetupKind::Drum))
    if (c.name == name) return c;
  throw std::logic_error("no cause " + name);
}

TEST(Causes, TheDrumHasTheIssuesNamesEachOnASetupKeyOfItsOwn) {
  for (const char* n :
       {"particle-friction", "particle-rolling", "rolling-model", "cohesion", "wall-friction", "wall-rolling",
        "end-plate-friction", "end-plate-motion", "restitution", "stiffness", "time-step", "scale"})
    EXPECT_NO_THROW((void)named(n)) << n;
  const sim::Setup base = sim::Setup::defaults(SetupKind::Drum);
  for (const SetupKind kind : {SetupKind::Drum, SetupKind::Ledge, SetupKind::Incline}) {
    const sim::Setup s = sim::Setup::defaults(kind);
    for (const Cause& c : causes_of(kind)) EXPECT_NO_THROW((void)cause_value(c, s)) << c.parameter;
  }
  EXPECT_DOUBLE_EQ(setup_value(base, "interactions.particle_drum.mu_s"), 0.5);  // datasets/setups/drum.toml
}

TEST(Causes, SampledValuesSpanTheRangeOnBothSidesOfTheBaseValue) {
  const Cause& wall = named("wall-friction");  // [0, 1]
  EXPECT_EQ(sample_values(wall, drum_with("interactions.particle_drum.mu_s = 0.5\n")), (std::vector<double>{0.0, 1.0}));
  EXPECT_EQ(sample_values(wall, drum_with("interactions.particle_drum.mu_s = 0.0\n")), (std::vector<double>{0.5, 1.0}));
  EXPECT_EQ(sample_values(wall, drum_with("interactions.particle_drum.mu_s = 1.0\n")), (std::vector<double>{0.0, 0.5}));
  const auto four = sample_values(wall, drum_with("interactions.particle_drum.mu_s = 0.2\n"), 4);
  const std::vector<double> expected = {0.0, 0.1, 0.6, 1.0};
  ASSERT_EQ(four.size(), expected.size());
  for (std::size_t k = 0; k < four.size(); ++k) EXPECT_NEAR(four[k], expected[k], 1e-15) << k;
}

TEST(Causes, TheEndPlatesMotionIsADiscreteCause) {
  const Cause& m = named("end-plate-motion");
  ASSERT_TRUE(m.discrete());
  const sim::Setup turning = sim::Setup::defaults(SetupKind::Drum);
  EXPECT_DOUBLE_EQ(cause_value(m, turning), 0.0);
  EXPECT_EQ(sample_values(m, turning), std::vector<double>{1.0});
  EXPECT_EQ(cause_overlay(m, 1.0, turning), "geometry.end_plates = \"static\"\n");
  EXPECT_DOUBLE_EQ(cause_value(m, drum_with(cause_overlay(m, 1.0, turning))), 1.0);
  EXPECT_EQ(cause_overlay(named("rolling-model"), 2.0, turning), "contact.rolling_model = \"epsd2\"\n");
  EXPECT_EQ(sample_values(named("rolling-model"), turning), (std::vector<double>{1.0, 2.0, 3.0}));
  EXPECT_EQ(cause_overlay(named("cohesion"), 20000.0, turning),
            "interactions.particle_particle.cohesion_energy_density = 20000.0\n");
}

TEST(Causes, TheStiffnessRangeIsRelativeToTheBaseModel) {
  const Cause& g = named("stiffness");
  const auto [lo, hi] = cause_range(g, drum_with("materials.particle.shear_modulus = 3.3e6\n"));
  EXPECT_DOUBLE_EQ(lo, 3.3e5);
  EXPECT_DOUBLE_EQ(hi, 3.3e7);
}

TEST(Causes, TheScaleIsTheSlicesWidthWithTheFillInProportion) {
  // datasets/setups/drum.toml: width 0.020 m, fill 0.0275 kg at 0.0275 kg/s (1 s).
  const sim::Setup drum = sim::Setup::defaults(SetupKind::Drum);
  const Cause& s = named("scale");
  EXPECT_EQ(s.parameter, "geometry.width");
  const auto [lo, hi] = cause_range(s, drum);
  EXPECT_DOUBLE_EQ(lo, 0.010);
  EXPECT_DOUBLE_EQ(hi, 0.040);
  const sim::Setup wide = drum_with(cause_overlay(s, 0.030, drum));
  EXPECT_DOUBLE_EQ(setup_value(wide, "geometry.width"), 0.030);
  EXPECT_NEAR(setup_value(wide, "protocol.fill_mass"), 0.04125, 1e-15);
  EXPECT_NEAR(setup_value(wide, "protocol.fill_rate"), 0.04125, 1e-15);
  EXPECT_DOUBLE_EQ(setup_value(wide, "protocol.fill_time"), 1.0);
}

TEST(Causes, TheInclinesScaleNeedsAPeriodicSlice) {
  const Cause s = select_causes(SetupKind::Incline, "scale").front();
  EXPECT_EQ(s.parameter, "geometry.periodic_width");
  const sim::Setup walled = sim::Setup::defaults(SetupKind::Incline);  // the paper's walled channel
  try {
    (void)sample_values(s, walled);
    ADD_FAILURE() << "no error";
  } catch (const fl::InputError& e) {
    EXPECT_EQ(e.field(), "geometry.periodic_width");
    EXPECT_NE(std::string(e.what()).find("periodic slice"), std::string::npos) << e.what();
  }
  // incline.reduced.toml: a 7.6 mm slice; 0.5x and 2x of it.
  const sim::Setup reduced = sim::resolve_setup(SetupKind::Incline, "reduced");
  const auto v = sample_values(s, reduced);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_NEAR(v[0], 0.0038, 1e-15);
  EXPECT_NEAR(v[1], 0.0152, 1e-15);
}

TEST(Causes, AnUnknownCauseIsAnErrorListingTheKnownOnes) {
  try {
    (void)select_causes(SetupKind::Drum, "wall-friction,humidity");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--causes");
    EXPECT_EQ(e.value(), "humidity");
    EXPECT_NE(std::string(e.what()).find("end-plate-friction"), std::string::npos);
  }
  const auto two = select_causes(SetupKind::Drum, "wall-friction,particle-rolling,wall-friction");
  ASSERT_EQ(two.size(), 2U);
  EXPECT_EQ(two[0].name, "wall-friction");
  EXPECT_EQ(two[1].name, "particle-rolling");
}

}  // namespace
}  // namespace fl::sim::diagnose
