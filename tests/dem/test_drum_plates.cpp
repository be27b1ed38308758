// The drum's end plates (dem/setups/drum.hpp, DrumParams::end_plates): turning with the shell by
// default, fixed with EndPlates::Static. The built walls' kinematics against omega x r, and a
// short run whose particles feel the difference once the drum turns.
#include "dem/setups/drum.hpp"
#include "drum_helpers.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace fl::dem;

namespace {

/// The built drum's walls moved to time t (a copy: the system's walls are left alone).
struct Walls {
  Wall shell, front, back;
};
Walls walls_at(const DrumSim& sim, double t) {
  const auto& w = sim.system->walls();
  Walls out{w.at(static_cast<std::size_t>(sim.drum_wall)), w.at(static_cast<std::size_t>(sim.front_plate)),
            w.at(static_cast<std::size_t>(sim.back_plate))};
  out.shell.update(t);
  out.front.update(t);
  out.back.update(t);
  return out;
}

TEST(DrumPlates, StaticPlatesStayAtRestWhileTheShellTurns) {
  DrumParams p;
  p.end_plates = EndPlates::Static;
  const DrumSim sim = build_drum(p);
  const double t = p.rotation_start() + 0.5, omega = p.rpm * 2.0 * M_PI / 60.0;
  const double R = 0.5 * p.diameter, hw = 0.5 * p.width;
  const Walls w = walls_at(sim, t);
  // The shell's point at (R, 0, 0) moves with omega about +y: omega y x R x = (0, 0, -omega R).
  const Vec3 v_shell = w.shell.velocity_at(Vec3(R, 0.0, 0.0));
  EXPECT_NEAR(v_shell.z(), -omega * R, 1e-12);
  EXPECT_NEAR(v_shell.x(), 0.0, 1e-12);
  for (const Wall* plate : {&w.front, &w.back}) {
    const double y = plate == &w.front ? -hw : hw;
    EXPECT_EQ(plate->velocity_at(Vec3(0.03, y, -0.02)), Vec3::Zero()) << plate->name();
    EXPECT_EQ(plate->angular_velocity(), Vec3::Zero()) << plate->name();
    EXPECT_EQ(plate->motion().type, Kinematics::Type::Fixed) << plate->name();
  }
}

TEST(DrumPlates, TurningPlatesAreTheDefaultAndMoveWithTheShell) {
  const DrumParams p;
  ASSERT_EQ(p.end_plates, EndPlates::Turning);
  const DrumSim sim = build_drum(p);
  const double omega = p.rpm * 2.0 * M_PI / 60.0, hw = 0.5 * p.width;
  const Walls w = walls_at(sim, p.rotation_start() + 0.5);
  // omega y x (x, y, z) = omega (z, 0, -x) at the plate point (0.03, -hw, -0.02).
  const Vec3 v = w.front.velocity_at(Vec3(0.03, -hw, -0.02));
  EXPECT_NEAR(v.x(), omega * -0.02, 1e-12);
  EXPECT_NEAR(v.y(), 0.0, 1e-12);
  EXPECT_NEAR(v.z(), -omega * 0.03, 1e-12);
  EXPECT_NEAR(w.back.angular_velocity().y(), omega, 1e-12);
}

TEST(DrumPlates, StaticPlatesChangeTheRunOnceTheDrumTurns) {
  DrumParams p = test::small_drum(1, 0.002, 0.12, 0.01, 4);
  DrumParams q = p;
  q.end_plates = EndPlates::Static;
  DrumSim a = build_drum(p), b = build_drum(q);
  // Identical until the rotation starts (the plates are at rest in both; the last step's
  // forces are those of a time before the start) ...
  const double before = p.rotation_start() - 2.0 * a.system->dt();
  test::advance_drum(a, before);
  test::advance_drum(b, before);
  ASSERT_LT(a.system->time(), p.rotation_start());
  EXPECT_EQ(test::first_difference(test::flatten(*a.system), test::flatten(*b.system)), -1);
  // ... and different after it: the particles on the plates feel them turning or not.
  test::advance_drum(a, p.end_time());
  test::advance_drum(b, p.end_time());
  ASSERT_GT(a.system->last_stats().wall_contacts, 0u);
  EXPECT_NE(test::first_difference(test::flatten(*a.system), test::flatten(*b.system)), -1);
}

}  // namespace
