// flowlayer — the drum KPIs of one run: a run file (or another code's snapshot files, one
// series in time order) read frame by frame into kpi::DrumKpiAnalysis (analysis/kpi/drum.hpp),
// over the whole run or one result per consecutive time window of it, with the drum speed and
// the start-up from the run's setup. `kpi drum` prints these. Conventions: doc/kpi.md.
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
  /// Without `from`: leave out the frames before the bed is in its regime (steady_from of the
  /// run's setup), when the setup tells it.
  bool skip_start_up = false;
  /// Throws std::invalid_argument naming the bad value (DrumKpiOptions::validate, windows).
  void validate() const;
};

struct DrumRunKpi {
  std::string run;            ///< the file, or "FILE [k/K]" for window k of K
  DrumKpiResult kpi;          ///< CoI, dAoR, free surface
  std::optional<double> rpm;  ///< from the run's setup TOML; absent when it gives none
  /// [s] when the bed is in its regime (steady_from), when the run's setup tells it.
  std::optional<double> steady_from;
  bool start_up_skipped = false;  ///< frames before steady_from were left out (skip_start_up)
  bool time_in_steps = false;     ///< the frame times are step numbers (a dump without a time step)
};

/// One result per repetition: the whole file (windows = 1) or each window of [from, to]. Throws
/// std::invalid_argument for invalid options, fl::InputError naming the file for a file without
/// frames, a time window (field "--from/--to") or window (field "--windows") without frames, a
/// setup TOML that does not parse or whose rpm is not a number, and what DrumKpiAnalysis throws.
/// Frames with times in step numbers (a dump without a time step) and a time window are an
/// fl::InputError naming "--dt".
std::vector<DrumRunKpi> drum_run_kpis(const std::string& run_file, const DrumRunKpiOptions& o);
/// The same for a series: files or directories read as one run in time order
/// (io::SeriesReader); the result is named by the one argument, or "FIRST .. LAST (N files)".
std::vector<DrumRunKpi> drum_run_kpis(const std::vector<std::string>& series, const DrumRunKpiOptions& o);

/// The drum speed in a setup TOML text: [protocol] rpm, else a top-level rpm; nullopt for an
/// empty text or neither key. fl::InputError naming `file` (field "setup_toml") for a text that
/// does not parse or an rpm that is not a number.
std::optional<double> rpm_from_setup(const std::string& setup_toml, const std::string& file);

/// The start-up rule: the bed is taken as in its regime from rotation start + spin-up +
/// max(0.5 s, the time of 1/6 revolution) — the drum has to turn the settled bed up to its
/// dynamic angle (about 60 deg of rotation: 9.5 s at 1 rpm) and the flow over it needs about
/// half a second to settle (60 rpm: steady from the first half revolution); records in
/// datasets/results/drum.md. From the setup TOML's [protocol] fill_time + settle_time
/// (rotation start), spin_up_time (0 when absent) and rpm; nullopt when the text lacks them or
/// the drum does not turn. fl::InputError naming `file` for a value that is not a number.
std::optional<double> steady_from(const std::string& setup_toml, const std::string& file);
inline constexpr double kStartUpMinSeconds = 0.5;
inline constexpr double kStartUpRevolutions = 1.0 / 6.0;

/// `kpi drum --profile-out` CSV: the header, and the rows of repetition `run` (0-based): per
/// column of the averaged surface x, z, sigma (empty when undefined), frames, and the cubic and
/// piecewise-linear fits at x (empty when not fitted).
inline constexpr const char* kDrumProfileHeader = "run,x_m,z_m,sigma_m,n_frames,z_cubic_m,z_piecewise_m\n";
std::string drum_profile_rows(std::size_t run, const DrumKpiResult& r);

}  // namespace fl::kpi
