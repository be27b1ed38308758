// Helpers of the export tests: the tiny drum setup, deck lines and their numbers, running an
// engine in a folder.
#pragma once

#include "sim/setup.hpp"
#include "sim/setup_io.hpp"

#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace fl::test_export {

inline sim::Setup tiny_drum_setup() {
  const std::filesystem::path f = std::filesystem::path(FLOWLAYER_SOURCE_DIR) / "tests/diagnose/data/tiny_drum.toml";
  return sim::read_setup(sim::read_text_file(f), f.string());
}

/// The first line of `text` that contains `key` ("" if none).
inline std::string line_with(const std::string& text, const std::string& key) {
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    if (l.find(key) != std::string::npos) return l;
  return "";
}

/// The numbers that follow `key` in `line`, up to the first word that is not a number.
inline std::vector<double> numbers_after(const std::string& line, const std::string& key) {
  std::vector<double> v;
  const auto at = line.find(key);
  if (at == std::string::npos) return v;
  std::istringstream in(line.substr(at + key.size()));
  for (std::string w; in >> w;) {
    char* end = nullptr;
    const double x = std::strtod(w.c_str(), &end);
    if (end != w.c_str() + w.size()) break;
    v.push_back(x);
  }
  return v;
}

/// The first number after `key` on the first line that starts with it (NaN if none).
inline double field_after(const std::string& text, const std::string& key) {
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) {
    if (l.rfind(key, 0) != 0) continue;
    const auto v = numbers_after(l, key);
    if (!v.empty()) return v.front();
  }
  return std::nan("");
}

/// The path of an engine binary on PATH ("" if none).
inline std::string find_binary(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::istringstream in(path ? path : "");
  for (std::string dir; std::getline(in, dir, ':');) {
    const auto p = std::filesystem::path(dir) / name;
    if (std::filesystem::exists(p)) return p.string();
  }
  return "";
}

}  // namespace fl::test_export
