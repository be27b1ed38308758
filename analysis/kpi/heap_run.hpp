// flowlayer — the heap KPIs of one run read from its files: our run file (its stored setup) or
// another code's snapshots read as one series in time order, with the run's setup given (the
// box's or the plate's geometry, the PSD, the protocol). `kpi ledge|incline` print these; the
// KPIs themselves are heap.hpp. doc/heap.md.
#pragma once

#include "analysis/io/reader.hpp"
#include "analysis/kpi/heap.hpp"

#include <string>
#include <vector>

namespace fl::kpi {

/// One run's frames and where its setup comes from.
struct HeapRun {
  /// A file, or several files and directories read as one series (io::open_series).
  std::vector<std::string> series;
  io::ReadOptions read;  ///< format, units, density for other codes' snapshots
  /// The run's setup TOML (a setup file's text, [setup] kind optional) for frames that carry no
  /// stored setup (other codes' snapshots); our run files use their own.
  std::string setup_toml;
  std::string setup_source = "--setup-file";  ///< names setup_toml in errors
};

/// The sAoR of the last frame of a ledge run. fl::InputError naming the run for one without
/// frames, "--setup-file" for frames without a stored setup when none is given, "/setup/kind"
/// for a stored setup of another test, "sAoR" (naming the run) for a surface it cannot fit.
LedgeKpi ledge_kpi(const HeapRun& run, const LedgeKpiOptions& o);
/// Psi_1, Psi_3, Psi_2, Psi_max of an incline run (InclineKpiAnalysis over its frames). As
/// ledge_kpi for the setup; frames whose times are step numbers (a dump read without a time
/// step) are an fl::InputError naming "--dt": the tilt start is a time in seconds.
InclineKpi incline_kpi(const HeapRun& run, const InclineKpiOptions& o);

/// The same of one of our run files (its stored setup).
LedgeKpi ledge_kpi(const std::string& run_file, const LedgeKpiOptions& o);
InclineKpi incline_kpi(const std::string& run_file, const InclineKpiOptions& o);

}  // namespace fl::kpi
