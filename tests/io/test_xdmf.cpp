// The XDMF sidecar as an XDMF reader sees it: every DataItem resolves, next to the sidecar, to a
// dataset of the stated dimensions; references are bare file names whatever the writer's working
// directory; frames with walls get a second temporal collection of triangle grids.
#include "analysis/io/reader.hpp"
#include "analysis/io/runfile.hpp"
#include "io_test_util.hpp"
#include "xdmf_check.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <set>

namespace fl::io::test {
namespace {

using analysis::Frame;

Frame tiny_frame(double time, std::size_t n) {
  Frame f;
  f.resize(n, true);
  f.time = time;
  for (std::size_t i = 0; i < n; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    f.id[i] = static_cast<std::int64_t>(i);
    f.position.row(k) << 0.001 * static_cast<double>(i), 0.0, 0.0;
    f.velocity.row(k).setZero();
    f.angular_velocity->row(k).setZero();
    f.diameter[k] = 0.002;
    f.mass[k] = 1e-6;
    f.material[i] = 0;
  }
  return f;
}

/// A square (two triangles, wall 0) and one more triangle (wall 1): 7 vertices, 3 triangles.
analysis::WallMesh two_walls() {
  analysis::WallMesh m;
  m.vertices.resize(7, 3);
  m.vertices << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 0, 1, 1;
  m.triangles.resize(3, 3);
  m.triangles << 0, 1, 2, 0, 2, 3, 4, 5, 6;
  m.wall = {0, 0, 1};
  return m;
}

class Xdmf : public TempDir {};

TEST_F(Xdmf, EveryReferenceResolvesNextToTheSidecarToADatasetOfTheStatedShape) {
  // Written with a relative path from another working directory: the references stay the bare
  // file name, resolved against the sidecar's directory (not the writer's cwd).
  std::filesystem::create_directories(tmp("sub"));
  const auto old_cwd = std::filesystem::current_path();
  std::filesystem::current_path(tmp(""));
  {
    RunFileWriter w(std::filesystem::path("sub") / "run.h5", analysis::SetupMeta{});
    Frame a = tiny_frame(0.5, 3);
    a.walls = two_walls();
    w.append(a);
    w.append(tiny_frame(1.0, 2));  // a frame without walls: no wall grid for it
    Frame c = tiny_frame(1.5, 4);
    c.walls = two_walls();
    w.append(c);
    w.close();
  }
  std::filesystem::current_path(old_cwd);
  const auto items = fl::test::check_xdmf(tmp("sub/run.h5.xdmf"));
  std::set<std::string> grids, datasets;
  for (const auto& it : items) {
    EXPECT_EQ(it.file, "run.h5");
    grids.insert(it.grid);
    datasets.insert(it.dataset);
  }
  // 3 particle grids x (position + id, diameter, mass, velocity, angular_velocity, material) and
  // 2 wall grids x (triangles, vertices, wall).
  EXPECT_EQ(items.size(), 3u * 7u + 2u * 3u);
  EXPECT_EQ(grids, (std::set<std::string>{"000000", "000001", "000002", "walls 000000", "walls 000002"}));
  EXPECT_TRUE(datasets.count("/frames/000002/walls/vertices"));
  EXPECT_FALSE(datasets.count("/frames/000001/walls/vertices"));
  // The walls round-trip through the reader.
  auto r = open_frames(tmp("sub/run.h5"));
  Frame f;
  ASSERT_TRUE(r->next(f));
  ASSERT_TRUE(f.walls.has_value());
  EXPECT_EQ(f.walls->vertices, two_walls().vertices);
  EXPECT_EQ(f.walls->triangles, two_walls().triangles);
  EXPECT_EQ(f.walls->wall, two_walls().wall);
  ASSERT_TRUE(r->next(f));
  EXPECT_FALSE(f.walls.has_value());
}

TEST_F(Xdmf, WithoutWallsThereIsNoWallCollectionAndAResumedRunKeepsItsWalls) {
  const auto path = tmp("plain.h5");
  {
    RunFileWriter w(path, analysis::SetupMeta{});
    w.append(tiny_frame(0.0, 2));
    w.close();
  }
  EXPECT_EQ(read_text(xdmf_sidecar_path(path)).find("walls"), std::string::npos);
  const auto walled = tmp("walled.h5");
  {
    RunFileWriter w(walled, analysis::SetupMeta{});
    Frame a = tiny_frame(0.0, 2);
    a.walls = two_walls();
    w.append(a);
    w.close();
  }
  {
    RunFileWriter w = RunFileWriter::resume(walled, -1);  // the kept frame's walls are in the record
    w.append(tiny_frame(1.0, 2));
    w.close();
  }
  const auto items = fl::test::check_xdmf(xdmf_sidecar_path(walled));
  EXPECT_EQ(items.size(), 2u * 7u + 3u);
}

TEST_F(Xdmf, AWallMeshThatNamesAMissingVertexIsRefusedAndLeavesNoFrame) {
  RunFileWriter w(tmp("bad.h5"), analysis::SetupMeta{});
  Frame a = tiny_frame(0.0, 2);
  a.walls = two_walls();
  a.walls->triangles(2, 2) = 7;
  EXPECT_THROW(w.append(a), std::invalid_argument);
  EXPECT_EQ(w.frames_written(), 0);
}

}  // namespace
}  // namespace fl::io::test
