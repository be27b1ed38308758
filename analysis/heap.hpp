// flowlayer analysis — heap KPIs of the ledge and inclined surface tests (paper §2.2, §3.2, §3.4,
// Tables 1, 2, 11, 12): the static angle of repose as the slope of the least-squares (least
// RMSE) line through the material-air surface of the projected heap, as the experiments' image
// analysis does; Psi_1 over the full heap width; Psi_3 over the central 60 % of the receiving
// bin; Psi_2 (flow initiation) and Psi_max (collapse) from the discharge history. The KPIs of
// whole runs, and their mean +- 95 % CI over repetitions, are fl::kpi (analysis/kpi/heap.hpp,
// stats.hpp). Conventions and every open choice: doc/heap.md.
//
// The surface: particles are projected onto the vertical plane spanned by `axis` (0 = x, 1 = y)
// and z; along `axis` the window is cut into bins of `bin_width`, and in each bin the surface
// height is the highest particle top (z + d/2). A bin with no particle is left out.
#pragma once

#include "analysis/frame.hpp"

#include <cstddef>
#include <limits>
#include <optional>
#include <span>
#include <utility>
#include <vector>

namespace fl::analysis {

struct SurfaceOptions {
  int axis = 1;                                             ///< horizontal axis of the projection: 0 = x, 1 = y
  double lo = 0.0, hi = 0.0;                                ///< [m] window along axis (lo < hi)
  double bin_width = 3.04e-3;                               ///< [m] 2 D50 by default
  double z_min = -std::numeric_limits<double>::infinity();  ///< ignore particles with centre below
  double z_max = std::numeric_limits<double>::infinity();   ///< ignore particles with centre above
  /// Ignore particles faster than this (airborne or still flowing) [m/s].
  double max_speed = std::numeric_limits<double>::infinity();
  /// Keep only particles with the other horizontal coordinate in this range (e.g. the central
  /// part of a channel); absent: all.
  std::optional<std::pair<double, double>> cross_range;
};

/// The material-air surface: bin centres s along the axis and the highest particle top z.
struct SurfaceProfile {
  std::vector<double> s;
  std::vector<double> z;
  [[nodiscard]] std::size_t size() const { return s.size(); }
};

/// Throws std::invalid_argument for axis not 0/1, lo >= hi, bin_width <= 0 or non-finite values.
SurfaceProfile heap_surface(const Frame& frame, const SurfaceOptions& options);

struct HeapLine {
  double intercept = 0.0;  ///< z at s = 0 [m]
  double slope = 0.0;      ///< dz/ds
  double rmse = 0.0;       ///< [m] root-mean-square residual
  std::size_t n = 0;
};
/// Least-squares straight line z = intercept + slope * s (minimises the RMSE). Throws
/// std::invalid_argument with fewer than two distinct s.
HeapLine fit_heap_line(std::span<const double> s, std::span<const double> z);

/// Angle of a fitted line in degrees, atan(|slope|) (a heap descends either way).
double slope_angle_deg(const HeapLine& line);

struct HeapAngle {
  double angle_deg = 0.0;
  HeapLine line;
  SurfaceProfile profile;  ///< the bins used by the fit
};
/// Surface, then the line fit over it. Throws std::invalid_argument when fewer than two bins
/// hold particles.
HeapAngle heap_angle(const Frame& frame, const SurfaceOptions& options);

/// The central `fraction` of [lo, hi]: [c - f (hi - lo) / 2, c + f (hi - lo) / 2]. Psi_3 uses
/// fraction 0.6 of the receiving bin (Table 2). Throws for fraction outside (0, 1] or lo >= hi.
std::pair<double, double> central_window(double lo, double hi, double fraction);

/// The full width of a heap along a profile that falls from a plateau (or a wall) toward a toe:
/// from the bin farthest from the high side whose top is still within `plateau_tolerance` of the
/// highest top, to the last bin before the first bin whose top is below `base_z + toe_height`.
/// Which side is high is found from the profile. Returns the [lo, hi] bin centres; throws
/// std::invalid_argument if fewer than two bins remain.
std::pair<double, double> full_heap_window(const SurfaceProfile& profile, double base_z, double toe_height,
                                           double plateau_tolerance);

/// A surface that rises to a peak inside its window and falls again (a tent, e.g. a pile under a
/// stream that lands mid-bin): one line through it averages two flanks of opposite slope, so its
/// angle is lower than either. interior_peak() finds the highest bin; when it has at least two
/// bins on each side and the surface drops by more than `drop` from it to both ends, it returns
/// the least-squares line of each flank (the peak bin belongs to both). Otherwise nothing.
struct PeakFlanks {
  double peak_s = 0.0, peak_z = 0.0;
  HeapLine low_side, high_side;  ///< the flank at s < peak_s and at s > peak_s
  double low_side_deg = 0.0, high_side_deg = 0.0;
};
std::optional<PeakFlanks> interior_peak(const SurfaceProfile& profile, double drop);

/// The flank of a surface from its highest bin toward +s (in the receiving bin: downstream, away
/// from where the stream lands): the least-squares line over the bins from the highest one to the
/// end. Nothing when the highest bin is the first (the whole profile is that flank) or when fewer
/// than three bins remain from it.
struct FallingFlank {
  double peak_s = 0.0, peak_z = 0.0;
  HeapLine line;
  double angle_deg = 0.0;
  std::size_t bins = 0;  ///< bins in the fit, the highest included
};
std::optional<FallingFlank> falling_flank(const SurfaceProfile& profile);

/// Psi_2 and Psi_max from a discharge history (reported, not used for validation, as in the
/// paper §2.2). The history is the mass that has passed a gate downstream of the heap at times
/// t (increasing); the tilt angle at time t is tilt_deg(t).
struct DischargeOptions {
  double initiation_fraction = 0.005;   ///< Psi_2: first time the passed mass exceeds this fraction of `total_mass`
  double collapse_rate_fraction = 0.5;  ///< Psi_max: first time the mass rate reaches this fraction of its peak
  double total_mass = 0.0;              ///< [kg] mass of the heap (> 0)
};
struct DischargeAngles {
  std::optional<double> psi2_deg;     ///< absent when the flow never starts
  std::optional<double> psi_max_deg;  ///< absent when there is no outflow
  std::optional<double> t_initiation, t_collapse;
};
/// tilt(t) is given as (t_start, rate_deg_per_s, t_end): 0 before t_start, rate * (t - t_start)
/// up to t_end, constant after. Throws std::invalid_argument for mismatched sizes, decreasing
/// times or total_mass <= 0.
DischargeAngles discharge_angles(std::span<const double> t, std::span<const double> passed_mass, double tilt_start,
                                 double tilt_rate_deg, double tilt_end, const DischargeOptions& options);

}  // namespace fl::analysis
