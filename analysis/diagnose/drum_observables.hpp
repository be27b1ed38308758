// flowlayer diagnose — what a drum run shows, measured alike on our run files and on other codes'
// snapshots: the instrument KPIs (cohesive index, dynamic angle of repose, analysis/kpi/drum.hpp)
// and spatially resolved fields that tell the causes of a discrepancy apart — the dynamic angle
// next to the end plates and in the middle of the width, the free-surface speed there, the bed's
// speed at the shell relative to the shell's, the free surface's height along the flow and the
// flowing layer's thickness and inertial number (Algorithm 1). Definitions: doc/diagnose.md.
#pragma once

#include "analysis/frame.hpp"
#include "analysis/io/reader.hpp"
#include "analysis/kpi/drum.hpp"
#include "analysis/layer.hpp"

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace fl::diagnose {

/// The observables of a drum run, in report order: name -> value. An observable the frames do
/// not define (no frame with a surface in a band, no drum speed for the shell ratio) is absent.
using Observables = std::map<std::string, double>;

/// The observable names a drum run can give, in report order, whether each is one of the
/// instrument's KPIs (the rest are fields) and whether diagnose fits on it by default (the KPIs
/// and the fields that tell causes apart: the angle and surface speed per band, the shell ratio;
/// the free surface's shape and the flowing layer are held out).
struct ObservableInfo {
  std::string name;
  std::string unit;
  bool kpi = false;
  bool fit = false;
  std::string what;  ///< one line for reports
};
[[nodiscard]] const std::vector<ObservableInfo>& drum_observable_info();
[[nodiscard]] const ObservableInfo* find_observable(const std::string& name);

struct DrumObservableOptions {
  /// Fraction of the particle bed's width (along the drum axis) on each side counted as "next to
  /// the end plates"; the middle band is the rest's central part of the same total width.
  double plate_band = 0.25;
  /// Drum speed [rpm] when the frames' setup gives none (other codes' snapshots).
  std::optional<double> rpm;
};

/// One pass over the frames (prepare -> add -> finish).
class DrumObservables {
 public:
  explicit DrumObservables(DrumObservableOptions o = {});
  /// `where` names the source in errors; the drum geometry comes from f.setup (kind "drum").
  void add(const analysis::Frame& f, const std::string& where);
  /// Throws fl::InputError naming `where` when no frame was added or the instrument KPIs are
  /// undefined.
  [[nodiscard]] Observables finish(const std::string& where) const;

 private:
  void add_bands(const analysis::Frame& f, const kpi::DrumGeometry& g, const std::string& where);
  void add_shell(const analysis::Frame& f, const kpi::DrumGeometry& g, const std::string& where);
  void add_layer(const analysis::Frame& f);

  DrumObservableOptions o_;
  kpi::DrumKpiAnalysis whole_, plates_, middle_;
  analysis::LayerAnalysis layer_;
  std::vector<double> vsurf_plates_, vsurf_middle_, shell_ratio_, layer_h_, layer_i_;
};

/// The observables of a drum run file (or any snapshot file open_frames reads, with `read`).
[[nodiscard]] Observables drum_observables(const std::string& file, const DrumObservableOptions& o = {},
                                           const io::ReadOptions& read = {});

}  // namespace fl::diagnose
