// flowlayer sim — the setup metadata a run file carries for the analysis (analysis::SetupMeta:
// Algorithm 1's drum and ledge filters, doc/heap.md); the setup itself is written by
// sim/setup_io.hpp.
#pragma once

#include "analysis/frame.hpp"
#include "dem/setups/drum.hpp"
#include "dem/setups/incline.hpp"
#include "dem/setups/ledge.hpp"

#include <string>

namespace fl::sim {

/// kind "drum": the drum's axis and radius for Algorithm 1's drum filter.
analysis::SetupMeta drum_meta(const dem::DrumParams& p, const std::string& setup_toml);

/// kind "ledge"; Algorithm 1's ledge filter keeps the retained side y < ledge position
/// (axis 1, sign -1).
analysis::SetupMeta ledge_meta(const dem::LedgeParams& p, const std::string& setup_toml);

analysis::SetupMeta incline_meta(const dem::InclineParams& p, const std::string& setup_toml);

}  // namespace fl::sim
