// flowlayer CLI — run-file metadata of the ledge and inclined surface tests (doc/heap.md).
// Their setup files (datasets/setups/ledge.toml, incline.toml) are read and written by
// sim/setup_io.hpp.
#pragma once

#include "analysis/frame.hpp"
#include "dem/setups/incline.hpp"
#include "dem/setups/ledge.hpp"

#include <string>

namespace fl::tools {

/// kind "ledge"; Algorithm 1's ledge filter keeps the retained side y < ledge position
/// (axis 1, sign -1).
analysis::SetupMeta ledge_meta(const dem::LedgeParams& p, const std::string& setup_toml);

analysis::SetupMeta incline_meta(const dem::InclineParams& p, const std::string& setup_toml);

}  // namespace fl::tools
