// Run files and state files damaged on purpose (through the HDF5 C API): every damage is an
// fl::InputError naming the file and the HDF5 path, found before anything is read into memory.
#include "analysis/io/error.hpp"
#include "analysis/io/reader.hpp"
#include "analysis/io/runfile.hpp"
#include "analysis/io/state_file.hpp"
#include "io_test_util.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <string>
#include <vector>

namespace fl::io::test {
namespace {

using analysis::Frame;

class CorruptHdf5 : public TempDir {};

/// The message of the fl::InputError `f` throws ("no error" when it throws none). Any other
/// exception (std::bad_alloc from an absurd allocation) fails the test.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

void expect_parts(const std::string& what, std::initializer_list<std::string> parts) {
  for (const std::string& p : parts) EXPECT_NE(what.find(p), std::string::npos) << what;
}

void read_every_frame(const std::filesystem::path& p) {
  auto r = open_frames(p);
  Frame f;
  while (r->next(f)) {
  }
}

Frame small_frame() {
  Frame f;
  f.resize(3, false);
  f.material.clear();
  for (std::size_t i = 0; i < 3; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    f.id[i] = static_cast<std::int64_t>(i + 1);
    f.position.row(k) << 0.01 * static_cast<double>(i), 0.0, 0.0;
    f.velocity.row(k) << 0.0, 0.0, 0.0;
    f.diameter[k] = 0.001;
    f.mass[k] = 1e-6;
  }
  return f;
}

void write_run(const std::filesystem::path& p) {
  RunFileWriter w(p, analysis::SetupMeta{});
  w.append(small_frame());
  w.close();
}

/// Replace dataset `path` of file `file` by an unwritten chunked one of shape `dims` (HDF5 stores
/// nothing for it: reading gives the fill value).
void replace_with_unwritten(const std::filesystem::path& file, const std::string& path, hid_t type,
                            const std::vector<hsize_t>& dims) {
  hid_t f = H5Fopen(file.string().c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  if (H5Lexists(f, path.c_str(), H5P_DEFAULT) > 0) {
    ASSERT_GE(H5Ldelete(f, path.c_str(), H5P_DEFAULT), 0);
  }
  hid_t s = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
  hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  std::vector<hsize_t> chunk(dims.size(), 1);
  H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data());
  hid_t d = H5Dcreate2(f, path.c_str(), type, s, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  ASSERT_GE(d, 0);
  H5Dclose(d);
  H5Pclose(dcpl);
  H5Sclose(s);
  H5Fclose(f);
}

/// Replace `path` by a one-dimensional dataset of `n` variable-length strings.
void replace_with_string_array(const std::filesystem::path& file, const std::string& path, hsize_t n) {
  hid_t f = H5Fopen(file.string().c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  if (H5Lexists(f, path.c_str(), H5P_DEFAULT) > 0) {
    ASSERT_GE(H5Ldelete(f, path.c_str(), H5P_DEFAULT), 0);
  }
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  hid_t s = H5Screate_simple(1, &n, nullptr);
  hid_t d = H5Dcreate2(f, path.c_str(), t, s, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(d, 0);
  std::vector<const char*> text(n, "x");
  ASSERT_GE(H5Dwrite(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, text.data()), 0);
  H5Dclose(d);
  H5Sclose(s);
  H5Tclose(t);
  H5Fclose(f);
}

TEST_F(CorruptHdf5, RunFileAnnouncingATrillionParticlesIsRefusedBeforeAllocating) {
  const auto p = tmp("run.h5");
  write_run(p);
  const hsize_t n = 1000000000000ULL;
  const std::string g = "/frames/000000/";
  replace_with_unwritten(p, g + "id", H5T_STD_I64LE, {n});
  replace_with_unwritten(p, g + "position", H5T_IEEE_F64LE, {n, 3});
  replace_with_unwritten(p, g + "velocity", H5T_IEEE_F64LE, {n, 3});
  replace_with_unwritten(p, g + "diameter", H5T_IEEE_F64LE, {n});
  replace_with_unwritten(p, g + "mass", H5T_IEEE_F64LE, {n});
  expect_parts(error_of([&] { read_every_frame(p); }), {"run.h5", "/frames/000000/id", "1000000000000"});
}

TEST_F(CorruptHdf5, RunFileDatasetsOfTheWrongRankTypeOrLengthAreNamed) {
  const auto p = tmp("run.h5");
  write_run(p);
  replace_with_unwritten(p, "/frames/000000/position", H5T_IEEE_F64LE, {3});
  expect_parts(error_of([&] { read_every_frame(p); }), {"/frames/000000/position", "[N,3]"});
  write_run(p);
  replace_with_unwritten(p, "/frames/000000/velocity", H5T_IEEE_F64LE, {3, 3, 1});
  expect_parts(error_of([&] { read_every_frame(p); }), {"/frames/000000/velocity", "[N,3]"});
  write_run(p);
  replace_with_string_array(p, "/frames/000000/diameter", 3);
  expect_parts(error_of([&] { read_every_frame(p); }), {"/frames/000000/diameter", "numbers"});
  write_run(p);
  replace_with_unwritten(p, "/frames/000000/angular_velocity", H5T_IEEE_F64LE, {4, 3});
  expect_parts(error_of([&] { read_every_frame(p); }), {"/frames/000000/angular_velocity", "4 rows", "3 particles"});
}

TEST_F(CorruptHdf5, RunFileSetupTextThatIsAnArrayIsRefused) {
  const auto p = tmp("run.h5");
  write_run(p);
  replace_with_string_array(p, "/setup/setup_toml", 5);
  expect_parts(error_of([&] { read_every_frame(p); }), {"run.h5", "/setup/setup_toml", "single"});
}

TEST_F(CorruptHdf5, EveryTruncationOfARunFileIsAnInputError) {
  const auto p = tmp("run.h5");
  write_run(p);
  const std::string bytes = read_text(p);
  const auto cut = tmp("cut.h5");
  for (std::size_t len = 0; len < bytes.size(); len += bytes.size() / 23 + 1) {
    write_text(cut, bytes.substr(0, len));
    const std::string e = error_of([&] { read_every_frame(cut); });
    EXPECT_NE(e.find("cut.h5"), std::string::npos) << len << " bytes: " << e;
  }
}

StateFile small_state() {
  StateFile s;
  s.format = "flowlayer-state";
  s.i64["step"] = 7;
  s.f64_arrays["position"] = {{0.1, 0.2, 0.3}, 3};
  s.text["kind"] = "bed";
  return s;
}

TEST_F(CorruptHdf5, StateFileAttributeHoldingAnArrayIsRefused) {
  const auto p = tmp("state.h5");
  write_state_file(p, small_state());
  hid_t f = H5Fopen(p.string().c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const hsize_t n = 1000;
  hid_t s = H5Screate_simple(1, &n, nullptr);
  hid_t a = H5Acreate2(f, "count", H5T_STD_I64LE, s, H5P_DEFAULT, H5P_DEFAULT);
  const std::vector<std::int64_t> v(n, 5);
  ASSERT_GE(H5Awrite(a, H5T_NATIVE_INT64, v.data()), 0);
  H5Aclose(a);
  H5Sclose(s);
  H5Fclose(f);
  expect_parts(error_of([&] { (void)read_state_file(p, "flowlayer-state"); }), {"state.h5", "/@count", "single"});
}

TEST_F(CorruptHdf5, StateFileStringArrayIsRefused) {
  const auto p = tmp("state.h5");
  write_state_file(p, small_state());
  replace_with_string_array(p, "/kind", 4);
  expect_parts(error_of([&] { (void)read_state_file(p, "flowlayer-state"); }), {"state.h5", "/kind", "single"});
}

TEST_F(CorruptHdf5, StateFileArrayLargerThanItsStorageIsRefusedBeforeAllocating) {
  const auto p = tmp("state.h5");
  write_state_file(p, small_state());
  replace_with_unwritten(p, "/position", H5T_IEEE_F64LE, {8589934592ULL, 3});
  expect_parts(error_of([&] { (void)read_state_file(p, "flowlayer-state"); }), {"state.h5", "/position", "8589934592"});
  // rows x cols overflows 64 bits
  replace_with_unwritten(p, "/position", H5T_IEEE_F64LE, {1ULL << 40, 1ULL << 40});
  expect_parts(error_of([&] { (void)read_state_file(p, "flowlayer-state"); }), {"state.h5", "/position"});
}

TEST_F(CorruptHdf5, EveryTruncationOfAStateFileIsAnInputError) {
  const auto p = tmp("state.h5");
  write_state_file(p, small_state());
  const std::string bytes = read_text(p);
  const auto cut = tmp("cut.h5");
  for (std::size_t len = 0; len < bytes.size(); len += bytes.size() / 23 + 1) {
    write_text(cut, bytes.substr(0, len));
    const std::string e = error_of([&] { (void)read_state_file(cut, "flowlayer-state"); });
    EXPECT_NE(e.find("cut.h5"), std::string::npos) << len << " bytes: " << e;
  }
}

}  // namespace
}  // namespace fl::io::test
