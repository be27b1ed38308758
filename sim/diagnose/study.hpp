// flowlayer diagnose — the discrepancy loop as a campaign: the base model at every measured
// condition with repetitions, the sensitivity runs of each candidate cause, the ranking of the
// causes against the measured residual pattern, the top cause's parameter fitted, the extended
// model re-run with repetitions and the gain measured on the fit set and on held-out
// observables. Every run is a campaign run in the work directory: interrupted, `diagnose` again
// resumes where it stopped. Definitions: doc/diagnose.md.
#pragma once

#include "analysis/diagnose/attribution.hpp"
#include "analysis/diagnose/residuals.hpp"
#include "analysis/io/reader.hpp"
#include "sim/campaign/runner.hpp"
#include "sim/diagnose/causes.hpp"
#include "sim/setup.hpp"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace fl::sim::diagnose {

using fl::diagnose::Attribution;
using fl::diagnose::Estimates;
using fl::diagnose::Residual;

/// One measured condition: the drum at one speed, the incline at one tilting rate, the ledge.
struct Condition {
  std::string name;     ///< "rpm60", "tilt1.9", "ledge": the suffix of its observables' names
  std::string overlay;  ///< the setup keys it sets ("protocol.rpm = 60\n")
};

/// What one repetition of measured frames gave (diagnose --frames).
struct FramesRepetition {
  std::string name;       ///< the file, or "FIRST .. LAST (N files)" of a series
  std::string condition;  ///< its condition's name
  std::size_t frames_used = 0, frames_seen = 0;
  /// [s] when the bed is in its regime by the frames' setup (kpi::steady_from), when it tells.
  std::optional<double> steady_from;
  bool start_up_skipped = false;  ///< the frames before steady_from were left out
};

/// What was measured: per condition, estimates of observables named "NAME@CONDITION".
struct MeasuredSet {
  std::vector<Condition> conditions;
  Estimates estimates;
  std::vector<std::string> sources;           ///< the files (or series) it came from
  std::vector<FramesRepetition> repetitions;  ///< measured frames: each repetition
};

/// Measured KPIs from a datasets/measured TOML: the entries of the base model's setup kind with a
/// CI (CoI -> coi, dAoR -> daor, sAoR -> saor, Psi1 -> psi1, ...), one condition per drum speed
/// or tilting rate. fl::InputError when the file has no such entry.
[[nodiscard]] MeasuredSet measured_from_toml(const std::filesystem::path& file, SetupKind kind);

/// How measured frames are read and which of them are used.
struct FramesOptions {
  std::optional<double> rpm;  ///< [rpm] drum speed of other codes' snapshots
  std::size_t windows = 4;    ///< a condition with one repetition: its CI over this many windows
  /// [s] the first frame time used; unset: the start-up rule of `kpi drum` (kpi::steady_from of
  /// the frames' setup: our run files' own, other codes' snapshots `read`'s), when it tells.
  std::optional<double> from;
  /// Format, density, time step, length scale and the drum's setup for other codes' snapshots;
  /// our run files carry their own setup.
  io::ReadOptions read;
};

/// Measured drum frames: each repetition a series (io::open_series: one file, or several files
/// and directories read as one run in time order; io::group_repetitions groups a command line),
/// its observables (diagnose/drum_observables.hpp) over the frames after the start-up, one
/// condition per drum speed (a run file's from its setup, else `rpm`; another code's snapshots
/// `rpm`, else the speed in `read`'s setup); the CI over the repetitions of a condition, or over
/// `windows` consecutive windows of its frames when it has one. fl::InputError naming "--dt" for
/// frames whose times are step numbers when a start-up or `from` needs seconds, "rpm" for a
/// repetition without a drum speed, "frames" for one without frames in the window.
[[nodiscard]] MeasuredSet measured_from_frames(const std::vector<std::vector<std::string>>& repetitions,
                                               const FramesOptions& o);

struct StudyOptions {
  std::filesystem::path dir;        ///< the work directory (a campaign directory)
  std::string causes;               ///< comma list (empty: every cause of the kind)
  std::vector<std::string> fit;     ///< observable names (without @condition) the fit uses; empty: the KPIs
  std::size_t repetitions = 3;      ///< of the base model and of each sensitivity value
  std::size_t fit_repetitions = 3;  ///< of the extended model
  std::size_t levels = 2;           ///< sampled values per cause besides the base value
  std::size_t fit_iterations = 3;   ///< extended models run at most (the secondary calibration)
  double frame_interval = 0.05;     ///< [s]
  /// [s] drum: frames from this long after the rotation starts; unset: from when the bed is in
  /// its regime (kpi::steady_from: spin-up + max(0.5 s, 1/6 revolution)), as `kpi drum` reads runs.
  std::optional<double> skip;
  campaign::RunnerOptions runner;  ///< workers, executable
  bool no_run = false;             ///< report from the records alone: a run without one is an error
};

struct Gain {
  std::size_t n = 0;  ///< observables in the set
  double chi2_before = 0.0, chi2_after = 0.0;
  /// 1 − chi2_after / chi2_before (0 when chi2_before is 0).
  [[nodiscard]] double gain() const { return chi2_before > 0.0 ? 1.0 - chi2_after / chi2_before : 0.0; }
  /// The reduction exceeds twice the standard deviation of chi² over n observables that agree
  /// (2 sqrt(2 n)): below that the gain is within the noise.
  [[nodiscard]] bool beyond_noise() const;
};

/// A sampled model whose runs failed (all or some): a sensitivity value of a cause or an extended
/// model. A value whose runs all failed is left out of the cause's response (and of the fit).
struct FailedModel {
  std::string cause;   ///< the cause's name
  double value = 0.0;  ///< its parameter value (a discrete cause: the choice's index)
  std::size_t failed = 0, runs = 0;
  std::string error;       ///< the first failed run's message
  bool extension = false;  ///< an extended model of the secondary calibration
};

struct Diagnosis {
  std::string base_file;
  SetupKind kind = SetupKind::Drum;
  MeasuredSet measured;
  std::vector<Cause> causes;
  fl::diagnose::PooledSd pooled;                       ///< run-to-run sd pooled over the base and sensitivity models
  Estimates base;                                      ///< the base model's estimates (CIs from the pooled sd)
  std::vector<Residual> before;                        ///< measured against the base model
  std::vector<std::string> unscaled;                   ///< observables without any CI: not compared
  std::vector<Attribution> ranking;                    ///< best first
  std::vector<std::string> fit_names, held_out_names;  ///< full observable names
  std::optional<double> extended_value;                ///< the top cause's fitted value (the best model run)
  std::vector<std::pair<double, double>> fit_path;     ///< each extended model run: value, chi² of the fit set
  Estimates extended;                                  ///< the extended model's estimates
  std::vector<Residual> after;                         ///< measured against the extended model
  Gain fit_gain, held_out_gain;
  std::vector<FailedModel> failed;  ///< models whose runs failed, in the order they ran
  std::size_t runs = 0;
};

/// The whole loop: base and sensitivity runs, residuals, ranking, then (when the top cause
/// removes any part of chi²) the secondary calibration of its parameter on the fit set. Runs what is missing in the
/// work directory. A sensitivity or extended model whose runs fail (a heap that does not form at zero wall friction:
/// its KPIs are undefined) is recorded in Diagnosis::failed and, when all its runs failed, left out of the response;
/// throws fl::InputError for bad input and std::runtime_error naming the run when a base model run failed or the
/// runner was stopped.
[[nodiscard]] Diagnosis diagnose(const Setup& base, const std::string& base_file, const MeasuredSet& measured,
                                 const StudyOptions& o);

}  // namespace fl::sim::diagnose
