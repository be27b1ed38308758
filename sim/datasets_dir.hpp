// flowlayer sim — where the datasets the programs read at run time are (setups/ with the protocol
// overlays, campaigns/, measured/): an installed program finds them installed beside it
// (PREFIX/share/flowlayer/datasets for PREFIX/bin/flowlayer, located from the executable's own
// path, so any prefix and any working directory work); a program in the build tree falls back
// to the source tree's datasets/ (compiled in).
#pragma once

#include <filesystem>

namespace fl::sim {

/// The installed datasets directory beside this program when it exists, else the source tree's.
[[nodiscard]] std::filesystem::path datasets_directory();

/// The installed datasets directory of a program at `executable` (whether or not it exists):
/// the executable's directory joined with the install's relative path (compiled in).
[[nodiscard]] std::filesystem::path installed_datasets_directory(const std::filesystem::path& executable);

}  // namespace fl::sim
