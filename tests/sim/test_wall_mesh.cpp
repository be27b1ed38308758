// The drum's walls in the run file's XDMF: a real drum (dem::build_drum) meshed at two frame times
// after the rotation start and written as a run file. Every XDMF reference resolves; the shell's
// and the plates' rim vertices lie on the drum radius, and between the frames they turned by
// omega * dt about +y, omega from the rpm (2 pi rpm / 60) — or not at all for static plates.
#include "analysis/io/reader.hpp"
#include "analysis/io/runfile.hpp"
#include "dem/setups/drum.hpp"
#include "sim/wall_mesh.hpp"
#include "tests/io/xdmf_check.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <vector>

namespace fl::sim {
namespace {

namespace fs = std::filesystem;

analysis::Frame one_particle(double t, const analysis::WallMesh& walls) {
  analysis::Frame f;
  f.resize(1, false);
  f.time = t;
  f.id[0] = 1;
  f.position.row(0) << 0.0, 0.0, -0.03;
  f.velocity.row(0).setZero();
  f.diameter[0] = 0.002;
  f.mass[0] = 1e-6;
  f.material.clear();
  f.walls = walls;
  return f;
}

/// The first vertex of each wall (the one at the wall's u axis) and every vertex of wall `k`.
struct WallVertices {
  std::vector<Eigen::Vector3d> all;
  Eigen::Vector3d first;
};
WallVertices vertices_of(const analysis::WallMesh& m, int k) {
  WallVertices out;
  int lowest = -1;
  for (Eigen::Index t = 0; t < m.triangles.rows(); ++t) {
    if (m.wall[static_cast<std::size_t>(t)] != k) continue;
    for (int c = 0; c < 3; ++c) {
      const int v = m.triangles(t, c);
      if (lowest < 0 || v < lowest) lowest = v;
      out.all.push_back(m.vertices.row(v).transpose());
    }
  }
  out.first = m.vertices.row(lowest).transpose();
  return out;
}

/// Signed angle about +y from a to b, in the xz plane.
double angle_about_y(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector2d p(a.x(), a.z()), q(b.x(), b.z());
  // Right-handed about +y: x turns towards -z.
  return std::atan2(p.y() * q.x() - p.x() * q.y(), p.dot(q));
}

double wrap(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

class WallMeshDrum : public ::testing::TestWithParam<dem::EndPlates> {};

TEST_P(WallMeshDrum, VerticesLieOnTheRadiusAndTurnByOmegaDtBetweenFrames) {
  dem::DrumParams p;
  p.rpm = 7.0;
  p.spin_up_time = 0.0;
  p.end_plates = GetParam();
  const dem::DrumSim sim = dem::build_drum(p);
  const double r = 0.5 * p.diameter, omega = 2.0 * std::numbers::pi * p.rpm / 60.0;
  const double t1 = p.rotation_start() + 0.125, t2 = p.rotation_start() + 0.9;
  const fs::path dir = fs::temp_directory_path() / ("flowlayer_wall_mesh_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path run = dir / "drum.h5";
  {
    io::RunFileWriter w(run, analysis::SetupMeta{});
    w.append(one_particle(0.0, wall_mesh(sim.system->walls(), 0.0)));
    w.append(one_particle(t1, wall_mesh(sim.system->walls(), t1)));
    w.append(one_particle(t2, wall_mesh(sim.system->walls(), t2)));
    w.close();
  }
  const auto items = fl::test::check_xdmf(io::xdmf_sidecar_path(run));
  EXPECT_EQ(items.size(), 3u * 5u + 3u * 3u);  // 3 frames: position + 4 arrays; 3 wall grids x 3
  std::vector<analysis::Frame> frames(3);
  auto reader = io::open_frames(run);
  for (auto& f : frames) ASSERT_TRUE(reader->next(f));
  fs::remove_all(dir);
  for (const auto& f : frames) ASSERT_TRUE(f.walls.has_value());

  for (const int k : {sim.drum_wall, sim.front_plate, sim.back_plate}) {
    SCOPED_TRACE("wall " + std::to_string(k));
    const WallVertices a = vertices_of(*frames[1].walls, k), b = vertices_of(*frames[2].walls, k);
    const WallVertices at0 = vertices_of(*frames[0].walls, k);
    ASSERT_FALSE(a.all.empty());
    for (const auto& v : a.all) {
      const double rho = std::hypot(v.x(), v.z());
      if (k == sim.drum_wall) {
        EXPECT_NEAR(rho, r, 1e-12);
      }
      if (k != sim.drum_wall) {
        EXPECT_TRUE(std::abs(rho - r) < 1e-12 || rho < 1e-12) << rho;  // rim or centre
      }
      if (k == sim.drum_wall) {
        EXPECT_NEAR(std::abs(v.y()), 0.5 * p.width, 1e-12);
      }
      if (k == sim.front_plate) {
        EXPECT_NEAR(v.y(), -0.5 * p.width, 1e-12);
      }
      if (k == sim.back_plate) {
        EXPECT_NEAR(v.y(), 0.5 * p.width, 1e-12);
      }
    }
    const bool turns = k == sim.drum_wall || p.end_plates == dem::EndPlates::Turning;
    EXPECT_NEAR(wrap(angle_about_y(a.first, b.first)), turns ? wrap(omega * (t2 - t1)) : 0.0, 1e-9);
    EXPECT_NEAR(wrap(angle_about_y(at0.first, a.first)), turns ? wrap(omega * 0.125) : 0.0, 1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(EndPlates, WallMeshDrum, ::testing::Values(dem::EndPlates::Turning, dem::EndPlates::Static));

}  // namespace
}  // namespace fl::sim
