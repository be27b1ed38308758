// flowlayer — the drum KPIs of one run: a run file (or another code's snapshot file) read frame
// by frame into kpi::DrumKpiAnalysis (analysis/kpi/drum.hpp), over the whole file or one result
// per consecutive time window of it, with the drum speed from the run's setup. `kpi drum` prints
// these; a campaign runner calls drum_run_kpis in-process. Conventions: doc/kpi.md.
#pragma once

#include "analysis/io/reader.hpp"
#include "analysis/kpi/drum.hpp"

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace fl::kpi {

struct DrumRunKpiOptions {
  DrumKpiOptions kpi;              ///< image, crop, frame count, piecewise segments
  std::optional<double> from, to;  ///< [s] frames used lie in [from, to] (1e-12 s slack)
  /// Split [from, to] into this many consecutive windows of equal width, one result each (needs
  /// both bounds, to > from). A frame on a window boundary belongs to the later window.
  int windows = 1;
  io::ReadOptions read;  ///< format, units, setup for files without drum metadata
  /// Throws std::invalid_argument naming the bad value (DrumKpiOptions::validate, windows).
  void validate() const;
};

struct DrumRunKpi {
  std::string run;            ///< the file, or "FILE [k/K]" for window k of K
  DrumKpiResult kpi;          ///< CoI, dAoR, free surface
  std::optional<double> rpm;  ///< from the run's setup TOML; absent when it gives none
};

/// One result per repetition: the whole file (windows = 1) or each window of [from, to]. Throws
/// std::invalid_argument for invalid options, fl::InputError naming the file for a file without
/// frames, a time window (field "--from/--to") or window (field "--windows") without frames, a
/// setup TOML that does not parse or whose rpm is not a number, and what DrumKpiAnalysis throws.
std::vector<DrumRunKpi> drum_run_kpis(const std::string& run_file, const DrumRunKpiOptions& o);

/// The drum speed in a setup TOML text: [protocol] rpm, else a top-level rpm; nullopt for an
/// empty text or neither key. fl::InputError naming `file` (field "setup_toml") for a text that
/// does not parse or an rpm that is not a number.
std::optional<double> rpm_from_setup(const std::string& setup_toml, const std::string& file);

/// `kpi drum --profile-out` CSV: the header, and the rows of repetition `run` (0-based): per
/// column of the averaged surface x, z, sigma (empty when undefined), frames, and the cubic and
/// piecewise-linear fits at x (empty when not fitted).
inline constexpr const char* kDrumProfileHeader = "run,x_m,z_m,sigma_m,n_frames,z_cubic_m,z_piecewise_m\n";
std::string drum_profile_rows(std::size_t run, const DrumKpiResult& r);

}  // namespace fl::kpi
