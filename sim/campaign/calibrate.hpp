// flowlayer campaign — the calibration step of a campaign's records (the paper's Figs. 8-10):
// per case and KPI over a two-factor full factorial, the grid surface of the KPI's means
// (analysis/calibration), the region of the plane where it lies inside the measured 95 % CI, the
// intersection of those regions, its parts and their centroids as candidate sets.
#pragma once

#include "analysis/calibration/intersection.hpp"
#include "sim/campaign/record.hpp"

#include <filesystem>
#include <optional>
#include <string>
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

/// The grid surface of one case's KPI over the design's two factors, from its done runs with the
/// KPI defined (what the contour plots draw).
struct CaseSurface {
  std::string case_name, kpi;
  std::vector<calibration::Point> design;           ///< the grid nodes with a done run (x: x factor)
  std::size_t nodes_expected = 0;                   ///< x levels times y levels
  std::optional<calibration::GridSurface> surface;  ///< when every node has a run (two levels or more each)
};

/// The two factors of the records, by name (x first); throws fl::InputError for another count.
std::pair<std::string, std::string> two_factors(const std::vector<Record>& records);
CaseSurface case_surface(const std::vector<Record>& records, const std::string& case_name, const std::string& kpi,
                         const std::string& x_factor, const std::string& y_factor);
/// Every case and KPI of the records, in case then KPI name order; throws as two_factors.
std::vector<CaseSurface> case_surfaces(const std::vector<Record>& records);

struct CaseRegion {
  Target target;
  std::size_t nodes = 0, nodes_expected = 0;  ///< grid nodes with a done run
  calibration::MultiPolygon region;           ///< empty when the grid is incomplete
  double area = 0.0;
};

struct Calibration {
  std::string x_factor, y_factor;  ///< the design's two factors (x: first, y: second by name order)
  std::vector<CaseRegion> regions;
  calibration::Intersection intersection;  ///< of the regions of complete grids
};

/// Throws fl::InputError when the records do not span exactly two factors.
Calibration calibrate(const std::vector<Record>& records, const std::vector<Target>& targets);

/// calibration.md (for people) and calibration.json (for programs).
std::string calibration_markdown(const Calibration& c);
std::string calibration_json(const Calibration& c);

}  // namespace fl::sim::campaign
