// Per-frame speeds (the `inspect` check), the choice of one frame from a stream and the `quiver`
// rows (analysis/frame_stats.hpp), on frames built here whose speeds are Pythagorean triples.
#include "analysis/frame_stats.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <vector>

namespace fa = fl::analysis;

namespace {

/// Particles with ids 11, 12, ... and the given velocities (and spins when given).
fa::Frame frame(const std::vector<std::array<double, 3>>& v, const std::vector<std::array<double, 3>>& w = {},
                double time = 0.0) {
  fa::Frame f;
  f.resize(v.size(), !w.empty());
  f.time = time;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    f.id[i] = static_cast<std::int64_t>(11 + i);
    f.position.row(r) << 0.1 * static_cast<double>(i), 0.2 * static_cast<double>(i), 0.3 * static_cast<double>(i);
    for (int a = 0; a < 3; ++a) f.velocity(r, a) = v[i][static_cast<std::size_t>(a)];
    if (!w.empty())
      for (int a = 0; a < 3; ++a) (*f.angular_velocity)(r, a) = w[i][static_cast<std::size_t>(a)];
    f.diameter(r) = 1e-3;
    f.mass(r) = 1e-6;
  }
  return f;
}

}  // namespace

TEST(FrameSpeeds, MeanAndFastestParticleAndSpin) {
  // |v| = 5, 1, 3 (mean 3); |omega| = 2, 10, 3.
  const auto f = frame({{3, 4, 0}, {0, 0, -1}, {1, 2, 2}}, {{0, 0, 2}, {6, 0, 8}, {0, 3, 0}});
  const auto s = fa::frame_speeds(f);
  EXPECT_DOUBLE_EQ(s.mean_speed, 3.0);
  EXPECT_DOUBLE_EQ(s.max_speed, 5.0);
  EXPECT_EQ(s.id_fastest, 11);
  ASSERT_TRUE(s.max_spin);
  EXPECT_DOUBLE_EQ(*s.max_spin, 10.0);
  EXPECT_EQ(s.id_fastest_spin, 12);
}

TEST(FrameSpeeds, TiesGoToTheFirstParticleAndNoSpinsGiveNone) {
  const auto s = fa::frame_speeds(frame({{0, 3, 4}, {4, 0, 3}}));
  EXPECT_DOUBLE_EQ(s.max_speed, 5.0);
  EXPECT_EQ(s.id_fastest, 11);
  EXPECT_FALSE(s.max_spin);
  EXPECT_EQ(s.id_fastest_spin, -1);
  // At rest, or empty: maxima 0, no fastest particle.
  const auto rest = fa::frame_speeds(frame({{0, 0, 0}}));
  EXPECT_EQ(rest.id_fastest, -1);
  EXPECT_DOUBLE_EQ(rest.mean_speed, 0.0);
  const auto empty = fa::frame_speeds(frame({}));
  EXPECT_DOUBLE_EQ(empty.mean_speed, 0.0);
  EXPECT_EQ(empty.id_fastest, -1);
}

namespace {
/// Offer frames at times `t` until the pick is final.
fa::FramePick pick(fa::FramePick p, const std::vector<double>& t) {
  for (double x : t) {
    auto f = frame({{1, 0, 0}}, {}, x);
    if (!p.offer(f)) break;
  }
  return p;
}
}  // namespace

TEST(FramePick, ByIndexStopsAtThatFrame) {
  const auto p = pick(fa::FramePick::at_index(2), {0, 1, 2, 3});
  ASSERT_TRUE(p.found());
  EXPECT_DOUBLE_EQ(p.frame().time, 2.0);
  EXPECT_EQ(p.seen(), 2);  // frames 0 and 1 before it
  const auto past = pick(fa::FramePick::at_index(9), {0, 1, 2, 3});
  EXPECT_FALSE(past.found());
  EXPECT_EQ(past.seen(), 4);
}

TEST(FramePick, NearestInTimeFirstOfTies) {
  EXPECT_DOUBLE_EQ(pick(fa::FramePick::nearest(2.2), {0, 1, 2, 3}).frame().time, 2.0);
  EXPECT_DOUBLE_EQ(pick(fa::FramePick::nearest(1.5), {0, 1, 2, 3}).frame().time, 1.0);
  EXPECT_DOUBLE_EQ(pick(fa::FramePick::nearest(-5.0), {0, 1, 2, 3}).frame().time, 0.0);
  EXPECT_DOUBLE_EQ(pick(fa::FramePick::nearest(50.0), {0, 1, 2, 3}).frame().time, 3.0);
  const auto none = pick(fa::FramePick::nearest(1.0), {});
  EXPECT_FALSE(none.found());
  EXPECT_EQ(none.seen(), 0);
}

TEST(QuiverRows, TheViewsPlaneAndFlags) {
  const auto f = frame({{1, 2, 3}, {4, 5, 6}});
  fa::FlowingView v;
  v.axis1 = 1;  // the yz plane
  v.axis2 = 2;
  v.v_norm = {0.25, 1.0};
  v.flowing = {0, 1};
  const auto rows = fa::quiver_rows(f, v);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1].id, 12);
  EXPECT_DOUBLE_EQ(rows[1].s, 0.2);
  EXPECT_DOUBLE_EQ(rows[1].z, 0.3);
  EXPECT_DOUBLE_EQ(rows[1].vs, 5.0);
  EXPECT_DOUBLE_EQ(rows[1].vz, 6.0);
  EXPECT_DOUBLE_EQ(rows[0].v_norm, 0.25);
  EXPECT_FALSE(rows[0].flowing);
  EXPECT_TRUE(rows[1].flowing);
}
