#include "sim/datasets_dir.hpp"

#include <system_error>

#ifndef FLOWLAYER_SOURCE_DATASETS_DIR
#error "FLOWLAYER_SOURCE_DATASETS_DIR (the source tree's datasets) must be defined"
#endif
#ifndef FLOWLAYER_INSTALLED_DATASETS_REL
#error "FLOWLAYER_INSTALLED_DATASETS_REL (the installed datasets relative to the installed program) must be defined"
#endif

namespace fl::sim {

namespace fs = std::filesystem;

fs::path installed_datasets_directory(const fs::path& executable) {
  return (executable.parent_path() / FLOWLAYER_INSTALLED_DATASETS_REL).lexically_normal();
}

fs::path datasets_directory() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = installed_datasets_directory(self);
    if (fs::is_directory(installed / "setups", ec)) return installed;
  }
  return FLOWLAYER_SOURCE_DATASETS_DIR;
}

}  // namespace fl::sim
