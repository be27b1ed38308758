// flowlayer CLI — setup files (TOML) and run-file metadata of the ledge and inclined surface
// tests (datasets/setups/ledge.toml, datasets/setups/incline.toml; doc/heap.md).
#pragma once

#include "analysis/frame.hpp"
#include "dem/setups/incline.hpp"
#include "dem/setups/ledge.hpp"

#include <string>

namespace fl::tools {

/// The ledge parameters as TOML (stored in run files; readable by ledge_from_toml).
std::string ledge_to_toml(const dem::LedgeParams& p);
/// Ledge parameters from a setup file's TOML text; absent keys keep the values of `base`.
/// Throws fl::InputError naming `source`, the line and the key of any problem (unknown key,
/// wrong type, impossible value).
dem::LedgeParams ledge_from_toml(const std::string& text, const std::string& source,
                                 const dem::LedgeParams& base = dem::LedgeParams{});
/// kind "ledge"; Algorithm 1's ledge filter keeps the retained side y < ledge position
/// (axis 1, sign -1).
analysis::SetupMeta ledge_meta(const dem::LedgeParams& p, const std::string& setup_toml);

std::string incline_to_toml(const dem::InclineParams& p);
dem::InclineParams incline_from_toml(const std::string& text, const std::string& source,
                                     const dem::InclineParams& base = dem::InclineParams{});
analysis::SetupMeta incline_meta(const dem::InclineParams& p, const std::string& setup_toml);

}  // namespace fl::tools
