// flowlayer — shared by the fuzz harnesses: the input bytes as a file (for readers that take a
// path) and the rule that only fl::InputError is an acceptable refusal.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace fl::fuzz {

/// Write `data` to a file of this process in the temporary directory (one file, reused for
/// every input) and return its path.
inline std::filesystem::path as_file(const std::uint8_t* data, std::size_t size, const char* suffix) {
  static const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("flowlayer_fuzz_" + std::to_string(static_cast<long>(::getpid())) + suffix);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

inline std::string as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace fl::fuzz
