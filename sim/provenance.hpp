// flowlayer sim — the provenance of one execution of a run (io::Provenance): this build's
// version, commit and compile flags (sim/build_info.hpp), the command line, the system's thread
// count, pair kernel and time step, the host name and the UTC date. The driver stores it in the
// run file, its checkpoints and beds; campaign records copy it.
#pragma once

#include "analysis/io/provenance.hpp"
#include "dem/system.hpp"

#include <string>

namespace fl::sim {

/// The provenance of running `sys` now under the command line `command`.
io::Provenance run_provenance(const dem::System& sys, const std::string& command);

/// The current UTC time in ISO 8601 ("2026-01-31T12:00:00Z").
std::string utc_now_iso8601();

/// This machine's host name ("unknown" when the system does not tell).
std::string host_name();

}  // namespace fl::sim
