// Provenance and units in the files the io library writes: the /provenance group of run files
// and state files (written, resumed, read back, damaged), and a `units` attribute on every
// dataset of a run file, read with the HDF5 C API (not the library's reader).
#include "analysis/io/error.hpp"
#include "analysis/io/provenance.hpp"
#include "analysis/io/runfile.hpp"
#include "analysis/io/state_file.hpp"
#include "io_test_util.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <map>
#include <string>
#include <vector>

namespace fl::io::test {
namespace {

using analysis::Frame;

Provenance sample_provenance(const std::string& command) {
  Provenance p;
  p.version = "9.8.7";
  p.commit = "0123456789ab-dirty";
  p.command = command;
  p.threads = 3;
  p.simd_kernel = "avx2";
  p.simd_lanes = 4;
  p.native_build = true;
  p.compile_flags = "-O3 -DNDEBUG -fno-math-errno -march=native";
  p.avx2_kernel_flags = "-mavx2 -mno-fma -ffp-contract=off";
  p.compiler = "GNU 12.2.0";
  p.dt = 1.0 / 3.0 * 1e-5;
  p.host = "node-17";
  p.date_utc = "2026-01-31T12:34:56Z";
  return p;
}

void expect_same(const Provenance& a, const Provenance& b) {
  EXPECT_EQ(a.version, b.version);
  EXPECT_EQ(a.commit, b.commit);
  EXPECT_EQ(a.command, b.command);
  EXPECT_EQ(a.threads, b.threads);
  EXPECT_EQ(a.simd_kernel, b.simd_kernel);
  EXPECT_EQ(a.simd_lanes, b.simd_lanes);
  EXPECT_EQ(a.native_build, b.native_build);
  EXPECT_EQ(a.compile_flags, b.compile_flags);
  EXPECT_EQ(a.avx2_kernel_flags, b.avx2_kernel_flags);
  EXPECT_EQ(a.compiler, b.compiler);
  EXPECT_EQ(a.dt, b.dt);
  EXPECT_EQ(a.host, b.host);
  EXPECT_EQ(a.date_utc, b.date_utc);
}

Frame frame(double time, bool omega_and_material) {
  Frame f;
  f.resize(2, omega_and_material);
  f.time = time;
  f.step = static_cast<std::int64_t>(time * 1000);
  f.id = {1, 2};
  f.position << 0.0, 0.0, 0.0, 0.01, 0.0, 0.0;
  f.velocity.setZero();
  if (omega_and_material) {
    f.angular_velocity->setZero();
    f.material = {0, 1};
  } else {
    f.material.clear();
  }
  f.diameter << 0.002, 0.002;
  f.mass << 1e-5, 1e-5;
  return f;
}

analysis::SetupMeta setup() {
  analysis::SetupMeta s;
  s.kind = "drum";
  s.setup_text = "kind = \"drum\"\n";
  return s;
}

/// Every dataset of the file (its full path) and its `units` attribute ("<none>" when absent).
std::map<std::string, std::string> dataset_units(const std::filesystem::path& path) {
  std::map<std::string, std::string> out;
  const hid_t f = H5Fopen(path.string().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(f, 0) << path;
  const auto visit = [](hid_t loc, const char* name, const H5O_info_t* info, void* data) -> herr_t {
    if (info->type != H5O_TYPE_DATASET) return 0;
    auto& m = *static_cast<std::map<std::string, std::string>*>(data);
    const std::string key = std::string("/") + name;
    if (H5Aexists_by_name(loc, name, "units", H5P_DEFAULT) <= 0) {
      m[key] = "<none>";
      return 0;
    }
    const hid_t a = H5Aopen_by_name(loc, name, "units", H5P_DEFAULT, H5P_DEFAULT);
    const hid_t t = H5Aget_type(a);
    char* s = nullptr;  // read with the attribute's own type: a variable-length string
    m[key] = H5Tget_class(t) == H5T_STRING && H5Tis_variable_str(t) > 0 && H5Aread(a, t, &s) >= 0 && s != nullptr
                 ? s
                 : "<not a string>";
    H5free_memory(s);
    H5Tclose(t);
    H5Aclose(a);
    return 0;
  };
  H5Ovisit(f, H5_INDEX_NAME, H5_ITER_INC, visit, &out);
  H5Fclose(f);
  return out;
}

class Provenances : public TempDir {};

TEST_F(Provenances, ARunFileStoresItsProvenanceAndEachResumeAddsItsOwn) {
  const auto path = tmp("run.h5");
  const Provenance first = sample_provenance("flowlayer simulate drum --out 'a b.h5'");
  RunFileOptions o;
  o.provenance = first;
  {
    RunFileWriter w(path, setup(), o);
    w.append(frame(0.1, false));
    // stopped here: the partial file already carries the provenance
  }
  FileProvenance p = read_provenance(path.string() + ".partial");
  ASSERT_TRUE(p.run.has_value());
  expect_same(*p.run, first);
  EXPECT_TRUE(p.resumes.empty());

  Provenance second = sample_provenance("flowlayer simulate drum --out run.h5 --resume");
  second.host = "node-18";
  second.threads = 1;
  second.simd_kernel = "scalar";
  second.simd_lanes = 1;
  Provenance third = second;
  third.date_utc = "2026-02-01T00:00:00Z";
  for (const Provenance* r : {&second, &third}) {
    RunFileOptions ro;
    ro.provenance = *r;
    RunFileWriter w = RunFileWriter::resume(path, -1, ro);
    w.append(frame(0.2 + static_cast<double>(w.frames_written()) * 0.1, false));
    if (r == &third) w.close();
  }
  p = read_provenance(path);
  ASSERT_TRUE(p.run.has_value());
  expect_same(*p.run, first);
  ASSERT_EQ(p.resumes.size(), 2u);
  expect_same(p.resumes[0], second);
  expect_same(p.resumes[1], third);
  EXPECT_EQ(open_frames(path)->frame_count(), 3);
}

TEST_F(Provenances, AFileWithoutProvenanceHasNoneAndAWriterWithoutOneWritesNone) {
  const auto path = tmp("plain.h5");
  RunFileWriter w(path, setup());
  w.append(frame(0.0, false));
  w.close();
  const FileProvenance p = read_provenance(path);
  EXPECT_FALSE(p.run.has_value());
  EXPECT_TRUE(p.resumes.empty());
  const hid_t f = H5Fopen(path.string().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_EQ(H5Lexists(f, "provenance", H5P_DEFAULT), 0);
  H5Fclose(f);
}

TEST_F(Provenances, AProvenanceLackingAFieldIsAnErrorNamingIt) {
  const auto path = tmp("damaged.h5");
  RunFileOptions o;
  o.provenance = sample_provenance("x");
  RunFileWriter w(path, setup(), o);
  w.append(frame(0.0, false));
  w.close();
  const hid_t f = H5Fopen(path.string().c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(H5Adelete_by_name(f, "provenance", "host", H5P_DEFAULT), 0);
  H5Fclose(f);
  try {
    (void)read_provenance(path);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "/provenance@host");
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
}

TEST_F(Provenances, AStateFileStoresItsProvenanceBesideItsEntries) {
  const auto path = tmp("bed.h5");
  StateFile s;
  s.format = "flowlayer-state";
  s.f64["time"] = 0.5;
  s.text["kind"] = "bed";
  s.f64_arrays["position"] = {{1.0, 2.0, 3.0}, 3};
  s.provenance = sample_provenance("flowlayer simulate drum --save-bed bed.h5");
  write_state_file(path, s);
  const StateFile r = read_state_file(path, "flowlayer-state");
  ASSERT_TRUE(r.provenance.has_value());
  expect_same(*r.provenance, *s.provenance);
  EXPECT_EQ(r.get_f64("time"), 0.5);
  EXPECT_EQ(r.get_text("kind"), "bed");
  EXPECT_EQ(r.get_f64_array("position", 3, 1), (std::vector<double>{1.0, 2.0, 3.0}));
  EXPECT_FALSE(r.has("provenance")) << "the group is no entry of the state";

  s.provenance.reset();
  write_state_file(path, s);
  EXPECT_FALSE(read_state_file(path, "flowlayer-state").provenance.has_value());
}

TEST_F(Provenances, EveryDatasetOfARunFileHasItsSiUnits) {
  const auto path = tmp("units.h5");
  RunFileOptions o;
  o.provenance = sample_provenance("x");
  RunFileWriter w(path, setup(), o);
  w.append(frame(0.0, true));
  w.append(frame(0.1, false));
  w.close();
  const std::map<std::string, std::string> units = dataset_units(path);
  const std::map<std::string, std::string> want = {
      {"/setup/setup_toml", "1"},         {"/frames/000000/id", "1"},
      {"/frames/000000/position", "m"},   {"/frames/000000/velocity", "m/s"},
      {"/frames/000000/diameter", "m"},   {"/frames/000000/mass", "kg"},
      {"/frames/000000/material", "1"},   {"/frames/000000/angular_velocity", "rad/s"},
      {"/frames/000001/id", "1"},         {"/frames/000001/position", "m"},
      {"/frames/000001/velocity", "m/s"}, {"/frames/000001/diameter", "m"},
      {"/frames/000001/mass", "kg"}};
  EXPECT_EQ(units, want);
}

/// A frame with every optional field: force, contacts and a wall mesh of one triangle.
Frame frame_with_walls(double time) {
  Frame f = frame(time, true);
  f.force.emplace(2, 3);
  *f.force << 1.0, 2.0, 3.0, -1.0, -2.0, -3.0;
  f.contacts = {1, 2};
  analysis::WallMesh& w = f.walls.emplace();
  w.vertices.resize(3, 3);
  w.vertices << 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0;
  w.triangles.resize(1, 3);
  w.triangles << 0, 1, 2;
  w.wall = {0};
  return f;
}

// The frame files of an unfinished run and the complete file merged from them: the same units on
// every dataset, walls, force and contacts included; the header holds the provenance meanwhile.
TEST_F(Provenances, EveryDatasetOfAFrameFileAndOfTheMergedFileHasItsSiUnits) {
  const auto path = tmp("walls.h5");
  RunFileOptions o;
  o.provenance = sample_provenance("x");
  RunFileWriter w(path, setup(), o);
  w.append(frame_with_walls(0.0));
  const std::map<std::string, std::string> frame_units = {{"/frames/000000/id", "1"},
                                                          {"/frames/000000/position", "m"},
                                                          {"/frames/000000/velocity", "m/s"},
                                                          {"/frames/000000/angular_velocity", "rad/s"},
                                                          {"/frames/000000/diameter", "m"},
                                                          {"/frames/000000/mass", "kg"},
                                                          {"/frames/000000/material", "1"},
                                                          {"/frames/000000/force", "N"},
                                                          {"/frames/000000/contacts", "1"},
                                                          {"/frames/000000/walls/vertices", "m"},
                                                          {"/frames/000000/walls/triangles", "1"},
                                                          {"/frames/000000/walls/wall", "1"}};
  EXPECT_EQ(dataset_units(path.string() + ".partial.d/000000.h5"), frame_units);
  EXPECT_EQ(dataset_units(path.string() + ".partial"),
            (std::map<std::string, std::string>{{"/setup/setup_toml", "1"}}));
  ASSERT_TRUE(read_provenance(path.string() + ".partial").run.has_value());
  w.close();
  std::map<std::string, std::string> want = frame_units;
  want["/setup/setup_toml"] = "1";
  EXPECT_EQ(dataset_units(path), want);
  const FileProvenance p = read_provenance(path);
  ASSERT_TRUE(p.run.has_value());
  expect_same(*p.run, sample_provenance("x"));
  Frame back;
  ASSERT_TRUE(open_frames(path)->next(back));
  ASSERT_TRUE(back.force.has_value() && back.walls.has_value());
  EXPECT_EQ((*back.force)(1, 2), -3.0);
  EXPECT_EQ(back.contacts, (std::vector<std::int32_t>{1, 2}));
  EXPECT_EQ(back.walls->vertices(2, 1), 1.0);
  EXPECT_EQ(back.walls->wall, (std::vector<std::int32_t>{0}));
  EXPECT_FALSE(back.time_in_steps);
}

// Resuming a complete file splits it into frame files: its provenance goes into the new header
// and, with the resume's own entry, into the file completed again.
TEST_F(Provenances, AResumedCompleteFileKeepsItsProvenanceAndAddsTheResumes) {
  const auto path = tmp("done.h5");
  RunFileOptions o;
  o.provenance = sample_provenance("first");
  RunFileWriter w(path, setup(), o);
  w.append(frame(0.0, false));
  w.close();
  RunFileOptions ro;
  ro.provenance = sample_provenance("again --resume");
  RunFileWriter r = RunFileWriter::resume(path, -1, ro);
  r.append(frame(0.1, false));
  r.close();
  const FileProvenance p = read_provenance(path);
  ASSERT_TRUE(p.run.has_value());
  EXPECT_EQ(p.run->command, "first");
  ASSERT_EQ(p.resumes.size(), 1u);
  EXPECT_EQ(p.resumes[0].command, "again --resume");
  EXPECT_EQ(open_frames(path)->frame_count(), 2);
}

}  // namespace
}  // namespace fl::io::test
