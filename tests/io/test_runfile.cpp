// Run file: write -> read round trip (bit-exact), XDMF sidecar, atomic writes, resume, corrupt files.
#include "analysis/io/runfile.hpp"

#include "analysis/io/error.hpp"
#include "analysis/io/reader.hpp"
#include "io_test_util.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <regex>
#include <set>

namespace fl::io::test {
namespace {

using analysis::Frame;
using analysis::SetupMeta;

SetupMeta drum_setup() {
  SetupMeta s;
  s.kind = "drum";
  s.drum_radius = 0.0705;
  s.drum_center_x = -1.0 / 3.0;
  s.drum_center_z = 0.1 + 1e-17;
  s.ledge_axis = 2;
  s.ledge_position = -0.0123;
  s.ledge_sign = -1;
  s.gravity = 9.80665;
  s.setup_text = "# drum \xc2\xb5 test\n[drum]\nradius = 0.0705\nrpm = 15\n";
  return s;
}

/// A frame whose values exercise every bit of a double (irrational, tiny, huge, negative zero).
Frame make_frame(std::size_t n, double time, std::int64_t step, bool omega, bool material, unsigned seed) {
  Frame f;
  f.resize(n, omega);
  f.time = time;
  f.step = step;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    f.id[i] = static_cast<std::int64_t>(1000000000000LL + 7 * static_cast<long long>(i));
    for (int c = 0; c < 3; ++c) {
      f.position(k, c) = u(rng) / 3.0;
      f.velocity(k, c) = u(rng) * 1e-300;
      if (omega) (*f.angular_velocity)(k, c) = u(rng) * 1e300;
    }
    f.diameter[k] = 1e-3 * (1.0 + std::fabs(u(rng)));
    f.mass[k] = std::nextafter(1e-6, 1.0) * (1.0 + std::fabs(u(rng)));
    if (material) f.material[i] = static_cast<std::int32_t>(i % 3) - 1;
  }
  if (n > 0) f.velocity(0, 0) = -0.0;
  if (!material) f.material.clear();
  return f;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_frames_bit_equal(const Frame& a, const Frame& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_TRUE(same_bits(a.time, b.time));
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.material, b.material);
  ASSERT_EQ(a.angular_velocity.has_value(), b.angular_velocity.has_value());
  for (Eigen::Index k = 0; k < static_cast<Eigen::Index>(a.size()); ++k) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_TRUE(same_bits(a.position(k, c), b.position(k, c))) << "position " << k << "," << c;
      EXPECT_TRUE(same_bits(a.velocity(k, c), b.velocity(k, c))) << "velocity " << k << "," << c;
      if (a.angular_velocity) {
        EXPECT_TRUE(same_bits((*a.angular_velocity)(k, c), (*b.angular_velocity)(k, c)));
      }
    }
    EXPECT_TRUE(same_bits(a.diameter[k], b.diameter[k]));
    EXPECT_TRUE(same_bits(a.mass[k], b.mass[k]));
  }
}

void expect_setup_equal(const SetupMeta& a, const SetupMeta& b) {
  EXPECT_EQ(a.kind, b.kind);
  EXPECT_TRUE(same_bits(a.drum_radius, b.drum_radius));
  EXPECT_TRUE(same_bits(a.drum_center_x, b.drum_center_x));
  EXPECT_TRUE(same_bits(a.drum_center_z, b.drum_center_z));
  EXPECT_EQ(a.ledge_axis, b.ledge_axis);
  EXPECT_TRUE(same_bits(a.ledge_position, b.ledge_position));
  EXPECT_EQ(a.ledge_sign, b.ledge_sign);
  EXPECT_TRUE(same_bits(a.gravity, b.gravity));
  EXPECT_EQ(a.setup_text, b.setup_text);
}

std::vector<Frame> read_all(const std::filesystem::path& p) {
  auto r = open_frames(p);
  std::vector<Frame> out;
  Frame f;
  while (r->next(f)) out.push_back(f);
  return out;
}

class RunFile : public TempDir, public ::testing::WithParamInterface<int> {};
class RunFileT : public TempDir {};

TEST_P(RunFile, WriteThenReadIsBitExactIncludingSetup) {
  const auto path = tmp("run.h5");
  const SetupMeta setup = drum_setup();
  const std::vector<Frame> frames = {make_frame(40000, 0.5, 1000, true, true, 1),
                                     make_frame(3, 1.0 / 3.0, -1, false, false, 2),
                                     make_frame(1, 7.25, 123456789012LL, true, false, 3)};
  {
    RunFileOptions o;
    o.compression = GetParam();
    RunFileWriter w(path, setup, o);
    for (const Frame& f : frames) w.append(f);
    EXPECT_EQ(w.frames_written(), 3);
    w.close();
  }
  EXPECT_FALSE(std::filesystem::exists(tmp("run.h5.partial")));
  EXPECT_EQ(detect_format(path), Format::RunFile);
  auto r = open_frames(path);
  EXPECT_EQ(r->frame_count(), 3);
  EXPECT_EQ(r->path(), path);
  Frame f;
  for (const Frame& want : frames) {
    ASSERT_TRUE(r->next(f));
    expect_frames_bit_equal(want, f);
    expect_setup_equal(setup, f.setup);
  }
  EXPECT_FALSE(r->next(f));
}
INSTANTIATE_TEST_SUITE_P(Compression, RunFile, ::testing::Values(0, 4));

TEST_F(RunFileT, FileHasTheDocumentedSchema) {
  const auto path = tmp("schema.h5");
  {
    RunFileWriter w(path, drum_setup());
    w.append(make_frame(5, 0.0, 0, true, true, 4));
    w.close();
  }
  hid_t f = H5Fopen(path.string().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  for (const char* p : {"/setup", "/setup/setup_toml", "/frames", "/frames/000000", "/frames/000000/id",
                        "/frames/000000/position", "/frames/000000/velocity", "/frames/000000/angular_velocity",
                        "/frames/000000/diameter", "/frames/000000/mass", "/frames/000000/material"}) {
    EXPECT_GT(H5Lexists(f, p, H5P_DEFAULT), 0) << p;
  }
  EXPECT_GT(H5Aexists(f, "format"), 0);
  EXPECT_GT(H5Aexists(f, "version"), 0);
  EXPECT_GT(H5Aexists_by_name(f, "/frames/000000", "time", H5P_DEFAULT), 0);
  EXPECT_GT(H5Aexists_by_name(f, "/frames/000000", "step", H5P_DEFAULT), 0);
  for (const char* a : {"kind", "drum_radius", "drum_center_x", "drum_center_z", "ledge_axis", "ledge_position",
                        "ledge_sign", "gravity"}) {
    EXPECT_GT(H5Aexists_by_name(f, "/setup", a, H5P_DEFAULT), 0) << a;
  }
  // Dataset types as documented: id int64, material int32, the rest float64, position [N,3].
  const auto check = [&](const char* p, H5T_class_t cls, std::size_t size, int rank) {
    hid_t d = H5Dopen2(f, p, H5P_DEFAULT);
    hid_t t = H5Dget_type(d);
    hid_t s = H5Dget_space(d);
    EXPECT_EQ(H5Tget_class(t), cls) << p;
    EXPECT_EQ(H5Tget_size(t), size) << p;
    EXPECT_EQ(H5Sget_simple_extent_ndims(s), rank) << p;
    H5Sclose(s);
    H5Tclose(t);
    H5Dclose(d);
  };
  check("/frames/000000/id", H5T_INTEGER, 8, 1);
  check("/frames/000000/material", H5T_INTEGER, 4, 1);
  check("/frames/000000/position", H5T_FLOAT, 8, 2);
  check("/frames/000000/diameter", H5T_FLOAT, 8, 1);
  H5Fclose(f);
}

TEST_F(RunFileT, XdmfSidecarReferencesExistingDatasetsWithTheirShapes) {
  const auto path = tmp("drum run.h5");
  {
    RunFileWriter w(path, drum_setup());
    w.append(make_frame(4, 0.25, 10, true, true, 5));
    w.append(make_frame(2, 0.5, 20, false, false, 6));
    w.close();
  }
  const auto xdmf = xdmf_sidecar_path(path);
  EXPECT_EQ(xdmf, tmp("drum run.h5.xdmf"));
  ASSERT_TRUE(std::filesystem::exists(xdmf));
  EXPECT_FALSE(std::filesystem::exists(tmp("drum run.h5.xdmf.partial")));
  const std::string x = read_text(xdmf);
  EXPECT_NE(x.find("<Xdmf Version=\"3.0\">"), std::string::npos);
  EXPECT_NE(x.find("CollectionType=\"Temporal\""), std::string::npos);
  EXPECT_NE(x.find("TopologyType=\"Polyvertex\""), std::string::npos);
  EXPECT_NE(x.find("<Time Value=\"0.25\"/>"), std::string::npos);
  EXPECT_NE(x.find("<Time Value=\"0.5\"/>"), std::string::npos);
  for (const char* name : {"id", "diameter", "velocity", "mass", "angular_velocity", "material"}) {
    EXPECT_NE(x.find("Attribute Name=\"" + std::string(name) + "\""), std::string::npos) << name;
  }
  hid_t f = H5Fopen(path.string().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const std::regex item(R"re(<DataItem Dimensions="([0-9 ]+)"[^>]*Format="HDF">([^<:]+):([^<]+)</DataItem>)re");
  int refs = 0;
  std::set<std::string> frames;
  for (auto it = std::sregex_iterator(x.begin(), x.end(), item); it != std::sregex_iterator(); ++it) {
    ++refs;
    const std::string dims = (*it)[1], file = (*it)[2], ds = (*it)[3];
    EXPECT_EQ(file, "drum run.h5");
    ASSERT_GT(H5Lexists(f, ds.c_str(), H5P_DEFAULT), 0) << ds;
    hid_t d = H5Dopen2(f, ds.c_str(), H5P_DEFAULT);
    hid_t s = H5Dget_space(d);
    hsize_t shape[2] = {0, 0};
    const int rank = H5Sget_simple_extent_dims(s, shape, nullptr);
    const std::string want =
        rank == 2 ? std::to_string(shape[0]) + " " + std::to_string(shape[1]) : std::to_string(shape[0]);
    EXPECT_EQ(dims, want) << ds;
    H5Sclose(s);
    H5Dclose(d);
    frames.insert(ds.substr(0, ds.rfind('/')));
  }
  H5Fclose(f);
  // frame 0: position + 6 attributes; frame 1: position + 4 attributes
  EXPECT_EQ(refs, 7 + 5);
  EXPECT_EQ(frames, (std::set<std::string>{"/frames/000000", "/frames/000001"}));
}

TEST_F(RunFileT, WriterDestroyedWithoutCloseLeavesTheExistingFileUntouched) {
  const auto path = tmp("run.h5");
  const Frame good = make_frame(10, 1.0, 1, false, true, 7);
  {
    RunFileWriter w(path, drum_setup());
    w.append(good);
    w.close();
  }
  const std::string before = read_text(path);
  const std::string xdmf_before = read_text(xdmf_sidecar_path(path));
  {
    RunFileWriter w(path, SetupMeta{});
    w.append(make_frame(3, 2.0, 2, false, false, 8));
    w.append(make_frame(3, 3.0, 3, false, false, 9));
    // destroyed without close(): e.g. an exception or Ctrl-C in the simulation loop
  }
  EXPECT_EQ(read_text(path), before);
  EXPECT_EQ(read_text(xdmf_sidecar_path(path)), xdmf_before);
  const auto old_frames = read_all(path);
  ASSERT_EQ(old_frames.size(), 1u);
  expect_frames_bit_equal(good, old_frames[0]);
  // The partial file is kept, readable, with both frames.
  const auto partial = tmp("run.h5.partial");
  ASSERT_TRUE(std::filesystem::exists(partial));
  EXPECT_EQ(read_all(partial).size(), 2u);
}

TEST_F(RunFileT, ResumeAnInterruptedRunKeepsTheFirstFramesAndAppends) {
  const auto path = tmp("run.h5");
  const SetupMeta setup = drum_setup();
  const Frame f0 = make_frame(6, 0.1, 100, true, true, 10), f1 = make_frame(6, 0.2, 200, true, true, 11),
              f2 = make_frame(6, 0.3, 300, true, true, 12), g2 = make_frame(7, 0.3, 300, false, true, 13);
  {
    RunFileWriter w(path, setup);
    w.append(f0);
    w.append(f1);
    w.append(f2);
  }  // interrupted: only run.h5.partial exists
  ASSERT_FALSE(std::filesystem::exists(path));
  {
    RunFileWriter w = RunFileWriter::resume(path, 2);  // checkpoint was after frame 1
    EXPECT_EQ(w.frames_written(), 2);
    EXPECT_EQ(w.path(), path);
    w.append(g2);
    w.close();
  }
  ASSERT_TRUE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(tmp("run.h5.partial")));
  auto r = open_frames(path);
  EXPECT_EQ(r->frame_count(), 3);
  Frame f;
  for (const Frame* want : {&f0, &f1, &g2}) {
    ASSERT_TRUE(r->next(f));
    expect_frames_bit_equal(*want, f);
    expect_setup_equal(setup, f.setup);
  }
  EXPECT_FALSE(r->next(f));
  // The sidecar lists the resumed frames.
  const std::string x = read_text(xdmf_sidecar_path(path));
  EXPECT_NE(x.find("/frames/000002/position"), std::string::npos);
  EXPECT_EQ(x.find("/frames/000003/"), std::string::npos);
}

TEST_F(RunFileT, ResumeAClosedRunLeavesItUntouchedUntilClose) {
  const auto path = tmp("run.h5");
  const Frame f0 = make_frame(4, 0.1, 1, false, false, 14), f1 = make_frame(4, 0.2, 2, false, false, 15);
  {
    RunFileWriter w(path, drum_setup());
    w.append(f0);
    w.append(f1);
    w.close();
  }
  const std::string before = read_text(path);
  {
    RunFileWriter w = RunFileWriter::resume(path, -1);  // keep all
    EXPECT_EQ(w.frames_written(), 2);
    w.append(make_frame(4, 0.3, 3, false, false, 16));
    EXPECT_EQ(read_text(path), before);
  }  // not closed: the final file is still the old one
  EXPECT_EQ(read_text(path), before);
  {
    RunFileWriter w = RunFileWriter::resume(tmp("run.h5.partial"), 1);
    w.close();
  }
  const auto frames = read_all(path);
  ASSERT_EQ(frames.size(), 1u);
  expect_frames_bit_equal(f0, frames[0]);
}

TEST_F(RunFileT, ResumeRefusesToKeepMoreFramesThanTheFileHas) {
  const auto path = tmp("run.h5");
  {
    RunFileWriter w(path, drum_setup());
    w.append(make_frame(4, 0.1, 1, false, false, 17));
    w.close();
  }
  try {
    (void)RunFileWriter::resume(path, 5);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("has only 1 frames"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)RunFileWriter::resume(tmp("missing.h5"), 0), InputError);
}

// A partial file carries the identity of the run writing it: resume() with another identity, or
// with another setup, is refused before a frame is deleted; close() drops the identity, so two
// complete runs of one setup hold the same attributes.
TEST_F(RunFileT, ResumeRefusesThePartialFileOfAnotherRunBeforeDeletingAnything) {
  const auto path = tmp("run.h5");
  const SetupMeta setup = drum_setup();
  RunFileOptions a;
  a.run_id = "aaaa";
  {
    RunFileWriter w(path, setup, a);
    w.append(make_frame(5, 0.1, 1, false, false, 30));
    w.append(make_frame(5, 0.2, 2, false, false, 31));
  }  // interrupted
  const std::string before = read_text(tmp("run.h5.partial"));
  RunFileOptions b;
  b.run_id = "bbbb";
  try {
    (void)RunFileWriter::resume(path, 1, b);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "/@partial_id");
    EXPECT_EQ(e.value(), "aaaa");
    EXPECT_NE(std::string(e.what()).find("bbbb"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read_text(tmp("run.h5.partial")), before);
  RunFileOptions other_setup = a;
  other_setup.expect_setup_text = setup.setup_text + "\n# another setup\n";
  EXPECT_THROW((void)RunFileWriter::resume(path, 1, other_setup), InputError);
  EXPECT_EQ(read_text(tmp("run.h5.partial")), before);
  RunFileOptions same = a;
  same.expect_setup_text = setup.setup_text;
  {
    RunFileWriter w = RunFileWriter::resume(path, 1, same);
    EXPECT_EQ(w.frames_written(), 1);
    w.close();
  }
  EXPECT_EQ(read_all(path).size(), 1u);
  // The complete file has no identity left: resuming it as run aaaa finds no partial file.
  EXPECT_THROW((void)RunFileWriter::resume(path, -1, a), InputError);
  EXPECT_FALSE(std::filesystem::exists(tmp("run.h5.partial")));
  // ... and a partial file without an identity is not any run's.
  {
    RunFileWriter w(tmp("anon.h5"), setup);
    w.append(make_frame(5, 0.1, 1, false, false, 32));
  }
  EXPECT_THROW((void)RunFileWriter::resume(tmp("anon.h5"), 1, a), InputError);
}

// An unfinished run is a header plus one file per frame: a frame file half written (a kill -9
// inside its write leaves it under its temporary name) or damaged after the checkpoint is removed
// by resume(), never fatal; with keep_frames = -1 a damaged last frame is dropped. A kept frame
// that is damaged is an error naming its file.
TEST_F(RunFileT, ResumeDropsHalfWrittenAndDamagedFramesAfterTheCheckpoint) {
  const auto path = tmp("run.h5");
  RunFileOptions id;
  id.run_id = "cafe";
  const Frame f0 = make_frame(5, 0.1, 1, true, true, 40), f1 = make_frame(5, 0.2, 2, true, true, 41),
              f2 = make_frame(6, 0.3, 3, true, true, 42);
  {
    RunFileWriter w(path, drum_setup(), id);
    w.append(f0);
    w.append(f1);
    w.append(f2);
  }  // killed
  const std::filesystem::path dir = tmp("run.h5.partial.d");
  ASSERT_TRUE(std::filesystem::is_regular_file(dir / "000002.h5"));
  const std::string whole = read_text(dir / "000002.h5");
  std::ofstream(dir / "000003.h5.partial", std::ios::binary) << whole.substr(0, whole.size() / 2);
  std::ofstream(dir / "000002.h5", std::ios::binary | std::ios::trunc) << whole.substr(0, whole.size() / 2);
  EXPECT_EQ(open_frames(tmp("run.h5.partial"))->frame_count(), 3) << "three frame files, the last one damaged";
  {
    RunFileWriter w = RunFileWriter::resume(path, -1, id);
    EXPECT_EQ(w.frames_written(), 2) << "the damaged last frame is dropped";
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "000002.h5"));
  EXPECT_FALSE(std::filesystem::exists(dir / "000003.h5.partial"));
  std::ofstream(dir / "000001.h5", std::ios::binary | std::ios::trunc) << "not HDF5";
  try {
    (void)RunFileWriter::resume(path, 2, id);
    FAIL() << "a damaged frame the checkpoint needs is an error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("000001.h5"), std::string::npos) << e.what();
  }
  {
    RunFileWriter w = RunFileWriter::resume(path, 1, id);  // a checkpoint after frame 0
    w.append(f2);
    w.close();
  }
  const auto frames = read_all(path);
  ASSERT_EQ(frames.size(), 2u);
  expect_frames_bit_equal(f0, frames[0]);
  expect_frames_bit_equal(f2, frames[1]);
  EXPECT_FALSE(std::filesystem::exists(dir));
  EXPECT_FALSE(std::filesystem::exists(tmp("run.h5.partial")));
}

// An unfinished run of earlier versions is one HDF5 file, RUN.partial, with its frames inside:
// resume() splits it into frame files, its identity kept, and drops an incomplete last frame.
TEST_F(RunFileT, ResumeTakesOverTheSingleFilePartialOfEarlierVersions) {
  const auto path = tmp("run.h5");
  const Frame f0 = make_frame(4, 0.1, 1, false, true, 50), f1 = make_frame(4, 0.2, 2, false, true, 51);
  {
    RunFileWriter w(tmp("old.h5"), drum_setup());
    w.append(f0);
    w.append(f1);
    w.append(make_frame(4, 0.3, 3, false, true, 52));
    w.close();
  }
  std::filesystem::rename(tmp("old.h5"), tmp("run.h5.partial"));
  {  // the identity an earlier version stored, and a last frame cut short
    const hid_t f = H5Fopen(tmp("run.h5.partial").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    const hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, H5T_VARIABLE);
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t a = H5Acreate2(f, "partial_id", t, space, H5P_DEFAULT, H5P_DEFAULT);
    const char* v = "beef";
    H5Awrite(a, t, &v);
    H5Aclose(a);
    H5Sclose(space);
    H5Tclose(t);
    H5Ldelete(f, "/frames/000002/mass", H5P_DEFAULT);
    H5Fclose(f);
  }
  RunFileOptions id;
  id.run_id = "beef";
  {
    RunFileWriter w = RunFileWriter::resume(path, -1, id);
    EXPECT_EQ(w.frames_written(), 2);
    w.close();
  }
  const auto frames = read_all(path);
  ASSERT_EQ(frames.size(), 2u);
  expect_frames_bit_equal(f0, frames[0]);
  expect_frames_bit_equal(f1, frames[1]);
}

TEST_F(RunFileT, AppendRejectsEmptyAndInvalidFrames) {
  RunFileWriter w(tmp("run.h5"), SetupMeta{});
  EXPECT_THROW(w.append(Frame{}), std::invalid_argument);
  Frame bad = make_frame(3, 0.0, 0, false, false, 18);
  bad.position(1, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(w.append(bad), InputError);
  EXPECT_EQ(w.frames_written(), 0);
  w.append(make_frame(3, 0.0, 0, false, false, 19));
  w.close();
  EXPECT_EQ(read_all(tmp("run.h5")).size(), 1u);
}

TEST_F(RunFileT, SetupOptionOverridesTheStoredSetup) {
  const auto path = tmp("run.h5");
  {
    RunFileWriter w(path, drum_setup());
    w.append(make_frame(2, 0.0, 0, false, false, 20));
    w.close();
  }
  ReadOptions o;
  o.setup = SetupMeta{};
  o.setup->kind = "ledge";
  auto r = open_frames(path, o);
  Frame f;
  ASSERT_TRUE(r->next(f));
  EXPECT_EQ(f.setup.kind, "ledge");
}

/// Expect InputError whose message contains every one of `parts`.
template <class F>
void expect_input_error(F&& f, std::initializer_list<std::string> parts) {
  try {
    f();
    FAIL() << "expected fl::InputError";
  } catch (const InputError& e) {
    for (const std::string& p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
}

TEST_F(RunFileT, TruncatedFileIsAnInputErrorAndHdf5PrintsNothing) {
  const auto path = tmp("run.h5");
  {
    RunFileWriter w(path, drum_setup());
    w.append(make_frame(2000, 0.0, 0, true, true, 21));
    w.append(make_frame(2000, 0.1, 1, true, true, 22));
    w.close();
  }
  const std::string bytes = read_text(path);
  const auto cut = tmp("cut.h5");
  write_text(cut, bytes.substr(0, bytes.size() / 2));
  testing::internal::CaptureStderr();
  expect_input_error(
      [&] {
        auto r = open_frames(cut);
        Frame f;
        while (r->next(f)) {
        }
      },
      {"cut.h5"});
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  write_text(cut, bytes.substr(0, 6));  // not even a full signature
  expect_input_error([&] { open_frames(cut, Format::RunFile); }, {"cut.h5", "not an HDF5 file"});
}

TEST_F(RunFileT, MissingDatasetIsNamedWithItsFrameGroup) {
  const auto path = tmp("run.h5");
  {
    RunFileWriter w(path, drum_setup());
    w.append(make_frame(3, 0.0, 0, false, false, 23));
    w.append(make_frame(3, 0.1, 1, false, false, 24));
    w.close();
  }
  hid_t f = H5Fopen(path.string().c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  ASSERT_GE(H5Ldelete(f, "/frames/000001/velocity", H5P_DEFAULT), 0);
  H5Fclose(f);
  auto r = open_frames(path);
  Frame fr;
  ASSERT_TRUE(r->next(fr));
  expect_input_error([&] { r->next(fr); }, {"run.h5", "/frames/000001/velocity", "missing"});
}

TEST_F(RunFileT, WrongShapeAndForeignHdf5FilesAreRejected) {
  const auto path = tmp("foreign.h5");
  hid_t f = H5Fcreate(path.string().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  H5Fclose(f);
  expect_input_error([&] { open_frames(path); }, {"foreign.h5", "/@format", "not a flowlayer run file"});

  const auto run = tmp("run.h5");
  {
    RunFileWriter w(run, SetupMeta{});
    w.append(make_frame(3, 0.0, 0, false, false, 25));
    w.close();
  }
  f = H5Fopen(run.string().c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  H5Ldelete(f, "/frames/000000/mass", H5P_DEFAULT);
  const hsize_t dims[1] = {2};
  hid_t s = H5Screate_simple(1, dims, nullptr);
  hid_t d = H5Dcreate2(f, "/frames/000000/mass", H5T_IEEE_F64LE, s, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const double m[2] = {1.0, 1.0};
  H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, m);
  H5Dclose(d);
  H5Sclose(s);
  H5Fclose(f);
  auto r = open_frames(run);
  Frame fr;
  expect_input_error([&] { r->next(fr); }, {"run.h5", "/frames/000000/mass", "2 rows", "3 particles"});
}

}  // namespace
}  // namespace fl::io::test
