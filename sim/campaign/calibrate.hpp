// flowlayer campaign — the calibration step of a campaign's records (the paper's Figs. 8-10):
// per case and KPI over a two-factor full factorial, the grid surface of the KPI's means, or over
// a scattered design a fitted quadratic with its leave-one-out error (analysis/calibration), the region of the plane
// where it lies inside the measured 95 % CI, the intersection of those regions, its parts and their centroids as
// candidate sets.
#pragma once

#include "analysis/calibration/gaussian_process.hpp"
#include "analysis/calibration/intersection.hpp"
#include "sim/campaign/campaign_file.hpp"
#include "sim/campaign/record.hpp"

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace fl::sim::campaign {

/// A measured KPI a case must reproduce: lo <= KPI <= hi (the measured mean +- its 95 % CI).
struct Target {
  std::string case_name, kpi;  ///< kpi as in records: coi, daor, saor, psi1, psi3
  double lo = 0.0, hi = 0.0;
  std::string source;  ///< the measured file and its condition
};

/// The targets the measured files give for every case of DIR: each case's setup kind and its
/// conditions (the drum's rpm, the incline's tilt rate) come from its first run's setup; KPI
/// names are matched as CoI, dAoR, sAoR, Psi1, Psi3. Entries without a CI are skipped.
std::vector<Target> targets_from(const std::filesystem::path& dir, const std::vector<Record>& records,
                                 const std::vector<std::filesystem::path>& measured);

/// How a case's KPI becomes a surface over the two factors: interpolated on a full factorial's
/// grid (none until every node has a run), or the full quadratic least-squares fit for a
/// scattered design (Latin hypercube, adaptive, an explicit list), its leave-one-out error stated.
/// An adaptive design's runs cluster along the CI bands' edges, where one global quadratic fits
/// badly: it gets the Gaussian process its own proposals use (analysis/calibration), its
/// leave-one-out error by refitting without each run at the fitted hyperparameters.
enum class SurfaceFit { Grid, Quadratic, Gaussian };

/// The design kind's surface: Grid for a full factorial, Gaussian for the adaptive design,
/// Quadratic for the other scattered designs.
[[nodiscard]] SurfaceFit surface_fit_for(DesignKind kind);

/// The surface of one case's KPI over the design's two factors, from its done runs with the KPI
/// defined (what the contour plots draw).
struct CaseSurface {
  std::string case_name, kpi;
  std::vector<calibration::Point> design;           ///< the design points with a done run (x: x factor)
  std::size_t nodes_expected = 0;                   ///< x levels times y levels
  std::size_t runs = 0;                             ///< done runs with the KPI
  std::optional<calibration::GridSurface> surface;  ///< Grid: when every node has a run (two levels or more each)
  /// Quadratic: when the runs determine one (6 design points or more, not all on one conic).
  std::optional<calibration::QuadraticSurface> fitted;
  /// Gaussian: the process fitted to the runs (one run or more), and its leave-one-out RMS.
  std::optional<calibration::GaussianProcess> process;
  std::optional<double> process_loo_rms;

  [[nodiscard]] bool defined() const { return surface.has_value() || fitted.has_value() || process.has_value(); }
  /// The surface at (x, y); defined() must hold.
  [[nodiscard]] double operator()(double x, double y) const;
  /// The grid's bounds, or the fitted samples' bounding box; defined() must hold.
  [[nodiscard]] calibration::Bounds bounds() const;
  /// "grid", "quadratic", "gaussian process" or "none".
  [[nodiscard]] std::string_view kind() const;
  /// A fitted surface's leave-one-out RMS error (absent for a grid or an undetermined one).
  [[nodiscard]] std::optional<double> loo_rms() const;
};

/// The two factors of the records, by name (x first); throws fl::InputError for another count.
std::pair<std::string, std::string> two_factors(const std::vector<Record>& records);
CaseSurface case_surface(const std::vector<Record>& records, const std::string& case_name, const std::string& kpi,
                         const std::string& x_factor, const std::string& y_factor, SurfaceFit fit = SurfaceFit::Grid);
/// Every case and KPI of the records, in case then KPI name order; throws as two_factors.
std::vector<CaseSurface> case_surfaces(const std::vector<Record>& records, SurfaceFit fit = SurfaceFit::Grid);

struct CaseRegion {
  Target target;
  std::size_t nodes = 0, nodes_expected = 0;  ///< design points with a done run; grid nodes
  calibration::MultiPolygon region;           ///< empty without a surface
  double area = 0.0;
  std::string surface = "none";   ///< CaseSurface::kind()
  std::size_t runs = 0;           ///< the runs the surface is made of
  std::optional<double> loo_rms;  ///< a fitted surface's leave-one-out RMS error
  [[nodiscard]] bool has_surface() const { return surface != "none"; }
};

struct Calibration {
  std::string x_factor, y_factor;  ///< the design's two factors (x: first, y: second by name order)
  std::vector<CaseRegion> regions;
  calibration::Intersection intersection;  ///< of the regions of complete grids
};

/// Throws fl::InputError when the records do not span exactly two factors.
Calibration calibrate(const std::vector<Record>& records, const std::vector<Target>& targets,
                      SurfaceFit fit = SurfaceFit::Grid);

/// calibration.md (for people) and calibration.json (for programs).
std::string calibration_markdown(const Calibration& c);
std::string calibration_json(const Calibration& c);

}  // namespace fl::sim::campaign
