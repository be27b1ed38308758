// flowlayer — durable file replacement (POSIX): a file appears under its name complete or not
// at all, after a crash (kill -9) or a power cut alike. The environment variable FLOWLAYER_SYNC=0
// skips the fsync calls (tests, scratch runs): kill -9 still finds every file whole or absent, a
// power cut may lose the files written last. Not a public API.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace fl::io::detail {

/// Write `bytes` to `temp`, fsync it, rename it onto `target` and fsync the directory. On any
/// failure `temp` is removed and std::runtime_error names `target` and the system's reason.
/// `temp` must lie in `target`'s directory (a rename within one file system).
void write_file_durably(const std::filesystem::path& target, const std::filesystem::path& temp,
                        const std::vector<unsigned char>& bytes);
/// fsync a file that was written by other means (HDF5's own driver); std::runtime_error.
void sync_file(const std::filesystem::path& path);
/// Rename `from` onto `to` and fsync the directory of `to`; std::runtime_error naming both.
void rename_durably(const std::filesystem::path& from, const std::filesystem::path& to);

}  // namespace fl::io::detail
