// State files (checkpoints, beds): round trip of every kind of entry, atomic writing, and
// clear errors for wrong, missing or damaged content.
#include "analysis/io/error.hpp"
#include "analysis/io/state_file.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;
using fl::InputError;
using fl::io::StateFile;

namespace {
fs::path temp(const std::string& name) {
  return fs::temp_directory_path() / ("flowlayer_state_" + std::to_string(::getpid()) + "_" + name);
}
StateFile sample() {
  StateFile s;
  s.format = "flowlayer-state";
  s.version = 3;
  s.f64["time"] = 1.25;
  s.f64["tiny"] = 4.9e-324;  // denormal survives bit for bit
  s.i64["step"] = 1234567890123LL;
  s.text["setup_toml"] = "[geometry]\ndiameter = 0.084  # ünïcode\n";
  s.f64_arrays["position"] = {{0.1, 0.2, 0.3, -1.0, -2.0, 1.0 / 3.0}, 3};
  s.f64_arrays["empty"] = {{}, 6};
  s.i64_arrays["id"] = {{7, -1, 9}, 1};
  s.i64_arrays["pairs"] = {{1, 2, 3, 4}, 2};
  return s;
}
template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}
}  // namespace

TEST(StateFile, RoundTripKeepsEveryEntryExactly) {
  const fs::path p = temp("rt.h5");
  write_state_file(p, sample());
  EXPECT_FALSE(fs::exists(p.string() + ".partial"));
  const StateFile r = fl::io::read_state_file(p, "flowlayer-state");
  EXPECT_EQ(r.version, 3);
  EXPECT_EQ(r.get_f64("time"), 1.25);
  EXPECT_EQ(r.get_f64("tiny"), 4.9e-324);
  EXPECT_EQ(r.get_i64("step"), 1234567890123LL);
  EXPECT_EQ(r.get_text("setup_toml"), sample().text["setup_toml"]);
  const auto& x = r.get_f64_array("position", 3, 2);
  ASSERT_EQ(x.size(), 6u);
  EXPECT_EQ(std::memcmp(x.data(), sample().f64_arrays["position"].data.data(), 6 * sizeof(double)), 0);
  EXPECT_TRUE(r.get_f64_array("empty", 6).empty());
  EXPECT_EQ(r.get_i64_array("id", 1), (std::vector<std::int64_t>{7, -1, 9}));
  EXPECT_EQ(r.get_i64_array("pairs", 2, 2), (std::vector<std::int64_t>{1, 2, 3, 4}));
  fs::remove(p);
}

TEST(StateFile, MissingOrMisshapenEntriesAreNamed) {
  const fs::path p = temp("shape.h5");
  write_state_file(p, sample());
  const StateFile r = fl::io::read_state_file(p, "flowlayer-state");
  EXPECT_NE(error_of([&] { (void)r.get_f64("nope"); }).find("/@nope"), std::string::npos);
  EXPECT_NE(error_of([&] { (void)r.get_f64_array("position", 2); }).find("columns"), std::string::npos);
  EXPECT_NE(error_of([&] { (void)r.get_f64_array("position", 3, 5); }).find("rows"), std::string::npos);
  EXPECT_NE(error_of([&] { (void)r.get_text("kind"); }).find(p.string()), std::string::npos);
  fs::remove(p);
}

TEST(StateFile, WrongFormatTruncatedAndAbsentFilesFailClearly) {
  const fs::path p = temp("bad.h5");
  write_state_file(p, sample());
  EXPECT_NE(error_of([&] { (void)fl::io::read_state_file(p, "flowlayer-run"); }).find("/@format"), std::string::npos);
  // Truncate to half: HDF5 cannot open it, or a dataset read fails; either way the file is named.
  const auto size = fs::file_size(p);
  fs::resize_file(p, size / 2);
  const std::string e = error_of([&] { (void)fl::io::read_state_file(p, "flowlayer-state"); });
  EXPECT_NE(e.find(p.string()), std::string::npos) << e;
  EXPECT_NE(e, "no error");
  fs::remove(p);
  EXPECT_NE(error_of([&] { (void)fl::io::read_state_file(p, "flowlayer-state"); }).find("does not exist"),
            std::string::npos);
}

TEST(StateFile, AFailedWriteKeepsTheExistingFile) {
  const fs::path p = temp("keep.h5");
  write_state_file(p, sample());
  const auto before = fs::file_size(p);
  StateFile bad = sample();
  bad.f64_arrays["position"].data.pop_back();  // 5 values in 3 columns
  EXPECT_ANY_THROW(write_state_file(p, bad));
  EXPECT_EQ(fs::file_size(p), before);
  EXPECT_NO_THROW((void)fl::io::read_state_file(p, "flowlayer-state"));
  fs::remove(p);
  fs::remove(p.string() + ".partial");
}
