// flowlayer sim — the optional per-particle fields of a run's frames (`simulate --frame-fields`):
// the contact force on each particle and its number of contacts. Off by default, so a run file
// without them holds exactly the datasets it always held.
#pragma once

#include "dem/system.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace fl::sim {

struct FrameFields {
  bool force = false;     ///< frames/NNNNNN/force [N,3]: the contact force of the last evaluation
  bool contacts = false;  ///< frames/NNNNNN/contacts [N]: touching particles and walls
  bool operator==(const FrameFields&) const = default;
};

/// A comma-separated list of `force`, `contacts` (empty: none); fl::InputError naming `option`
/// and the unknown name otherwise.
FrameFields parse_frame_fields(const std::string& list, const std::string& option);
/// The list parse_frame_fields reads: "force,contacts", "force", "contacts" or "" (none).
std::string to_string(const FrameFields& f);

/// Per particle: how many other particles (|x_i - x_j| < r_i + r_j, minimum image) and walls
/// (Wall::contact at the system's time) it touches now.
std::vector<std::int32_t> contact_counts(const dem::System& sys);

}  // namespace fl::sim
