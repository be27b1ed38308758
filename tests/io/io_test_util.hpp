// Shared helpers of the io tests: data paths, a fresh temporary directory per test, file writing.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace fl::io::test {

inline std::filesystem::path data(const std::string& name) {
  return std::filesystem::path(FLOWLAYER_IO_TEST_DATA) / name;
}

/// A fresh, empty directory named after the running test; removed when the test passes.
class TempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "_" + info->name();
    for (char& c : name) {
      if (c == '/') c = '_';  // parameterised tests: "Suite/Name/0"
    }
    dir_ = std::filesystem::temp_directory_path() / ("flowlayer_io_" + name);
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) std::filesystem::remove_all(dir_);
  }
  [[nodiscard]] std::filesystem::path tmp(const std::string& name) const { return dir_ / name; }

 public:
  static void write_text(const std::filesystem::path& p, const std::string& text) {
    std::ofstream out(p, std::ios::binary);
    out << text;
  }
  static std::string read_text(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }

 protected:
 private:
  std::filesystem::path dir_;
};

}  // namespace fl::io::test
