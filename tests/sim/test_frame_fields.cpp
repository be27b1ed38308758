// The optional per-particle fields of frames (sim/frame_fields.hpp): contact counts on a placed
// configuration whose contacts are known by construction, the force of the last evaluation, and
// the option's list.
#include "sim/frame_fields.hpp"

#include "analysis/io/error.hpp"
#include "sim/snapshot.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace fl::sim {
namespace {

using dem::Vec3;

/// Radii 1 mm. A on the floor (overlap 0.1 mm), B on A (centres 1.9 mm apart), C alone in the
/// air, D on the floor beside A but just clear of it (centres 2.05 mm apart).
dem::System placed() {
  dem::SystemConfig cfg;
  cfg.domain.lo = Vec3(-0.05, -0.05, -0.01);
  cfg.domain.hi = Vec3(0.05, 0.05, 0.1);
  dem::System s(cfg);
  const int m = s.add_material(dem::Material{"NaBH4", 1047.0, 33e6, 0.227});
  const int wm = s.add_material(dem::Material{"steel", 7900.0, 77e9, 0.29});
  s.set_interaction(m, wm, dem::Interaction{0.5, 0.5, 0.1});
  s.set_interaction(m, m, dem::Interaction{0.5, 0.5, 0.1});
  s.add_wall(dem::Wall::plane("floor", Vec3::Zero(), Vec3::UnitZ(), wm));
  s.add_particle(Vec3(0.0, 0.0, 0.0009), Vec3::Zero(), 0.001, m);      // A
  s.add_particle(Vec3(0.0, 0.0, 0.0028), Vec3::Zero(), 0.001, m);      // B
  s.add_particle(Vec3(0.02, 0.0, 0.03), Vec3::Zero(), 0.001, m);       // C
  s.add_particle(Vec3(0.00205, 0.0, 0.0009), Vec3::Zero(), 0.001, m);  // D
  s.set_timestep_fraction(0.2, 0.001, m);
  return s;
}

TEST(FrameFields, ContactCountsAreTheTouchingParticlesAndWalls) {
  dem::System s = placed();
  EXPECT_EQ(contact_counts(s), (std::vector<std::int32_t>{2, 1, 0, 1}));
}

TEST(FrameFields, SnapshotCarriesTheFieldsOnlyWhenAsked) {
  dem::System s = placed();
  s.step();  // the forces of an evaluation (the step may renumber the particles: rows by id below)
  const analysis::Frame plain = snapshot(s, analysis::SetupMeta{});
  EXPECT_FALSE(plain.force.has_value());
  EXPECT_TRUE(plain.contacts.empty());
  const analysis::Frame f = snapshot(s, analysis::SetupMeta{}, FrameFields{true, true});
  ASSERT_TRUE(f.force.has_value());
  ASSERT_EQ(f.force->rows(), 4);
  ASSERT_EQ(f.contacts.size(), 4u);
  const auto row = [&](std::int64_t id) {
    const auto it = std::find(f.id.begin(), f.id.end(), id);
    return static_cast<Eigen::Index>(it - f.id.begin());
  };
  const std::int64_t a = 0, b = 1, c = 2, d = 3;  // ids in the order of add_particle
  EXPECT_EQ(f.contacts[static_cast<std::size_t>(row(a))], 2);
  EXPECT_EQ(f.contacts[static_cast<std::size_t>(row(b))], 1);
  EXPECT_EQ(f.contacts[static_cast<std::size_t>(row(c))], 0);
  EXPECT_EQ(f.contacts[static_cast<std::size_t>(row(d))], 1);
  EXPECT_EQ(f.force->row(row(c)).norm(), 0.0) << "C touches nothing: no contact force (gravity is not in it)";
  EXPECT_GT(f.force->row(row(b)).z(), 0.0) << "B is pushed up by A";
  EXPECT_GT(f.force->row(row(d)).z(), 0.0) << "D is pushed up by the floor";
  EXPECT_EQ(f.force->row(row(d)).x(), 0.0) << "and not sideways: it does not touch A";
}

TEST(FrameFields, TheListNamesForceAndContacts) {
  const FrameFields both = parse_frame_fields("force,contacts", "--frame-fields");
  EXPECT_TRUE(both.force && both.contacts);
  const FrameFields none = parse_frame_fields("", "--frame-fields");
  EXPECT_FALSE(none.force || none.contacts);
  try {
    (void)parse_frame_fields("force,stress", "--frame-fields");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--frame-fields");
    EXPECT_EQ(e.value(), "stress");
  }
}

}  // namespace
}  // namespace fl::sim
