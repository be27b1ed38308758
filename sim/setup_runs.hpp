// flowlayer sim — a setup record's part of a run (DrumRun, LedgeRun, InclineRun) and its
// run-file metadata, chosen by the setup's kind: for callers that hold a sim::Setup of any kind
// (the campaign runner).
#pragma once

#include "analysis/frame.hpp"
#include "sim/driver.hpp"
#include "sim/setup.hpp"

#include <memory>
#include <string>

namespace fl::sim {

std::unique_ptr<SetupRun> make_setup_run(const Setup& setup);
analysis::SetupMeta setup_meta(const Setup& setup, const std::string& setup_toml);
/// [s] the protocol's first regular frame: the drum's rotation start + `drum_skip`, the ledge's
/// and the incline's hatch time.
double first_frame_time(const Setup& setup, double drum_skip);

}  // namespace fl::sim
