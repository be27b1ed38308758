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

/// Where the input files go: /dev/shm (memory, no disk write) when the system has it, else the
/// temporary directory.
inline std::filesystem::path scratch_directory() {
  std::error_code ec;
  if (std::filesystem::is_directory("/dev/shm", ec)) return "/dev/shm";
  return std::filesystem::temp_directory_path();
}

/// The path of this process's input file with this suffix (one file, reused for every input).
inline std::filesystem::path scratch_path(const char* suffix) {
  return scratch_directory() / ("flowlayer_fuzz_" + std::to_string(static_cast<long>(::getpid())) + suffix);
}

/// Write `data` to this process's input file with this suffix and return its path.
inline std::filesystem::path as_file(const std::uint8_t* data, std::size_t size, const char* suffix) {
  const auto path = scratch_path(suffix);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

inline std::string as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace fl::fuzz
