// Walls: shapes, and kinematics that move them as scheduled (positions at given times).
#include "dem/walls.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace fl::dem;

TEST(Schedule, PiecewiseLinearValueAndExactIntegral) {
  const Schedule s({{1.0, 0.0}, {3.0, 2.0}, {3.0, 5.0}});
  EXPECT_DOUBLE_EQ(s.value(0.5), 0.0);
  EXPECT_DOUBLE_EQ(s.value(2.0), 1.0);
  EXPECT_DOUBLE_EQ(s.value(3.0), 5.0);  // after the jump
  EXPECT_DOUBLE_EQ(s.value(10.0), 5.0);
  // Integral: 0 on [0,1], triangle 2 on [1,3], then 5/s.
  EXPECT_NEAR(s.integral(2.0), 0.5, 1e-12);
  EXPECT_NEAR(s.integral(3.0), 2.0, 1e-12);
  EXPECT_NEAR(s.integral(4.0), 7.0, 1e-12);
  EXPECT_NEAR(Schedule::step(1.0, 2.0).integral(3.0), 4.0, 1e-12);
  EXPECT_NEAR(Schedule::constant(3.0).integral(2.0), 6.0, 1e-12);
}

TEST(Walls, RotatingRectangleIsWhereTheScheduleSaysAtGivenTimes) {
  // A plate centred 0.1 m from a pivot, tilting about +y at 1.9 deg/s from t = 2 s (the
  // inclined surface test's fast rate).
  const double rate = 1.9 * M_PI / 180.0;
  Wall w = Wall::rectangle("plate", Vec3(0.1, 0.0, 0.0), Vec3::UnitZ(), Vec3::UnitX(), 0.1, 0.03, 0)
               .with_motion(Kinematics::rotation(Vec3::Zero(), Vec3::UnitY(), Schedule::step(2.0, rate)));
  w.update(1.0);
  EXPECT_NEAR((w.point() - Vec3(0.1, 0.0, 0.0)).norm(), 0.0, 1e-15);
  for (double t : {5.0, 12.0, 23.0}) {
    w.update(t);
    const double a = rate * (t - 2.0);
    // Rotation about +y by a maps x -> (cos a, 0, -sin a).
    EXPECT_NEAR(w.point().x(), 0.1 * std::cos(a), 1e-12) << t;
    EXPECT_NEAR(w.point().z(), -0.1 * std::sin(a), 1e-12) << t;
    EXPECT_NEAR(w.normal().dot(Vec3(std::sin(a), 0.0, std::cos(a))), 1.0, 1e-12);
    const Vec3 v = w.velocity_at(w.point());
    EXPECT_NEAR(v.norm(), rate * 0.1, 1e-12);
  }
}

TEST(Walls, TranslatingHatchMovesAtItsSpeed) {
  Wall w = Wall::rectangle("hatch", Vec3(0.0, 0.0, 0.05), Vec3::UnitX(), Vec3::UnitY(), 0.03, 0.05, 0)
               .with_motion(
                   Kinematics::translation(Vec3::UnitZ(), Schedule({{2.0, 0.0}, {2.0, 0.5}, {2.2, 0.5}, {2.2, 0.0}})));
  w.update(2.1);
  EXPECT_NEAR(w.point().z(), 0.05 + 0.05, 1e-12);
  w.update(5.0);
  EXPECT_NEAR(w.point().z(), 0.05 + 0.1, 1e-12);
  EXPECT_NEAR(w.velocity_at(w.point()).norm(), 0.0, 1e-15);
}

TEST(Walls, CylinderInnerContactGeometry) {
  const Wall w = Wall::cylinder("drum", Vec3::Zero(), Vec3::UnitY(), 0.042, 0.01, 0);
  const auto c = w.contact(Vec3(0.0, 0.0, -0.0415), 0.001);
  ASSERT_TRUE(c.has_value());
  EXPECT_NEAR(c->delta, 0.0005, 1e-15);
  EXPECT_NEAR(c->n.z(), 1.0, 1e-15);  // from the wall toward the axis
  EXPECT_NEAR(c->point.z(), -0.042, 1e-15);
  EXPECT_FALSE(w.contact(Vec3(0.0, 0.0, -0.040), 0.001).has_value());
  EXPECT_FALSE(w.contact(Vec3(0.0, 0.02, -0.0415), 0.001).has_value());  // beyond the half length
}

TEST(Walls, RotatingDrumSurfaceVelocity) {
  const double omega = 2.0 * M_PI;  // 60 rpm
  Wall w = Wall::cylinder("drum", Vec3::Zero(), Vec3::UnitY(), 0.042, 0.01, 0)
               .with_motion(Kinematics::rotation(Vec3::Zero(), Vec3::UnitY(), Schedule::constant(omega)));
  w.update(0.3);
  const Vec3 v = w.velocity_at(Vec3(0.0, 0.0, -0.042));
  EXPECT_NEAR(v.x(), -omega * 0.042, 1e-12);  // the bottom moves toward -x for omega > 0 about +y
  EXPECT_NEAR(v.z(), 0.0, 1e-15);
}

TEST(Walls, RectangleEdgeContactUsesTheClosestPoint) {
  const Wall w = Wall::rectangle("ledge", Vec3::Zero(), Vec3::UnitZ(), Vec3::UnitX(), 0.01, 0.01, 0);
  const auto c = w.contact(Vec3(0.0105, 0.0, 0.0), 0.001);
  ASSERT_TRUE(c.has_value());
  EXPECT_NEAR(c->n.x(), 1.0, 1e-12);
  EXPECT_NEAR(c->delta, 0.0005, 1e-12);
}
