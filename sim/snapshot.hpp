// flowlayer sim — turning a DEM system into an analysis Frame (the run file's unit), and the
// summary line on the contact resolution of a run.
#pragma once

#include "analysis/frame.hpp"
#include "dem/system.hpp"
#include "sim/frame_fields.hpp"

#include <string>

namespace fl::sim {

/// Copy the system's particles into a Frame (time, step, ids, x, v, omega, d, m, material) with
/// the walls at the frame's time (wall_mesh) and the optional fields asked for (FrameFields).
analysis::Frame snapshot(const dem::System& sys, const analysis::SetupMeta& setup, const FrameFields& fields = {});

/// The summary line on how well the time step resolved the stiffest contact of the run
/// (dem::ContactResolution), and a warning on stderr when it went past the explicit limit.
void print_contact_resolution(const dem::System& sys);

}  // namespace fl::sim
