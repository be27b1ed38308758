// flowlayer — Algorithm 1 of the paper (Appendix D): the flowing layer of one frame per
// normalised-speed interval [vmin, vmax], its mean flow direction and angle theta, the binned
// layer thickness h (median over bin widths), the mean diameter d, the mean speed V and the
// inertial number I of eq. 14 with its regime. Plus the per-particle view behind the quiver
// plots (Figs. 11-12) and the per-interval summary over many frames (Fig. 13).
//
// Shape: a per-frame pass (LayerAnalysis::compute) with a reusable workspace — speeds are
// normalised and bucketed by the interval bounds once per frame, so every interval is an index
// range of one contiguous array; nothing is allocated per particle per interval.
// Every choice the paper leaves open is documented in doc/analysis.md.
#pragma once

#include "analysis/frame.hpp"
#include "analysis/huge_pages.hpp"
#include "analysis/regimes.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace fl::analysis {

/// A normalised-speed interval, both ends inclusive: vmin <= v/max(v) <= vmax.
struct Interval {
  double vmin = 0.1;
  double vmax = 1.0;
  /// Throws std::invalid_argument unless 0 <= vmin <= vmax <= 1 (all finite).
  void validate() const;
  friend bool operator==(const Interval&, const Interval&) = default;
};

/// Every [a, b] with a < b on the grid 0, step, 2 step, ..., 1 (step = 0.1: 55 intervals), in
/// the order a ascending then b ascending. Grid values are k/n exactly as decimal input parses.
std::vector<Interval> grid_intervals(int steps_per_unit = 10);

/// Parse "all" (grid_intervals()) or a comma list "0.1-1.0,0.3-0.7". Requires a < b.
/// Throws std::invalid_argument naming the offending item.
std::vector<Interval> parse_intervals(std::string_view text);

/// The plane the flow lies in. Auto: yz for setup kind "ledge", xz otherwise (drum, incline,
/// generic) — the axes conventions of DESIGN.md.
enum class FlowPlane { Auto, XZ, YZ };
/// Which speed: the projection on the flow plane, or the full 3D speed.
enum class SpeedMeasure { InPlane, Full3D };

struct LayerOptions {
  /// Bin widths along the flow axis x' for the thickness; in mean diameters of the flowing set
  /// (bins_in_diameters) or in metres. Default 1..5 mean diameters.
  std::vector<double> bin_widths = {1.0, 2.0, 3.0, 4.0, 5.0};
  bool bins_in_diameters = true;
  /// Speed normalisation and selection: Algorithm 1 uses the 3D speed |V| / max |V| (default);
  /// the Appendix D prose says the in-plane speed — choose InPlane for that.
  SpeedMeasure normalise_by = SpeedMeasure::Full3D;
  /// V: mean of the per-particle in-plane projected speeds (Appendix D, default) or 3D speeds.
  SpeedMeasure mean_speed = SpeedMeasure::InPlane;
  FlowPlane plane = FlowPlane::Auto;
  /// Drum filter: distance from the drum axis < drum_wall_fraction * R_drum (Algorithm 1: 0.95).
  double drum_wall_fraction = 0.95;
  InertialBounds bounds;
  /// Keep the thickness profile t_k along x' (median bin width) in every result.
  bool keep_profiles = false;
  /// Throws std::invalid_argument naming the offending value.
  void validate() const;
};

/// Why a result is undefined. Every degenerate case is explicit, never a silent zero or NaN.
enum class Undefined {
  None,
  NoParticles,      ///< the frame has no particles
  AtRest,           ///< the maximum speed of the frame is 0: speeds cannot be normalised
  TooFewFlowing,    ///< fewer than 2 particles in the flowing set
  NoFlowDirection,  ///< the mean in-plane velocity of the flowing set is 0: theta is undefined
  ZeroThickness,    ///< h = 0 (every non-empty bin holds one particle or one height)
  VerticalFlow,     ///< cos(theta) = 0: eq. 14 has no value
};
/// A short sentence for CSV "reason" columns and messages, e.g. "fewer than 2 flowing particles".
std::string_view describe(Undefined u);

/// One non-empty bin of the thickness profile along the flow.
struct ProfileBin {
  double x_center = 0.0;   ///< [m] bin centre on the flow axis x' (flow-aligned frame)
  double thickness = 0.0;  ///< [m] t_k = max z' - min z' of the flowing particles in the bin
  std::uint32_t count = 0;
};

struct LayerResult {
  Interval interval;
  std::size_t n_flowing = 0;
  std::optional<double> d_mean;                              ///< [m] mean diameter of the flowing set (n_flowing >= 1)
  std::optional<double> v_mean;                              ///< [m/s] mean speed of the flowing set (n_flowing >= 1)
  std::optional<double> theta;                               ///< [rad] signed flow angle atan2(r_z, r_x) (ledge: r_y)
  std::optional<double> h;                                   ///< [m] median over bin widths of h_b
  std::optional<double> inertial;                            ///< eq. 14
  Eigen::Vector3d flow_direction = Eigen::Vector3d::Zero();  ///< r-hat (3D unit) when theta is set
  std::vector<double> bin_width_m;                           ///< [m] the bin widths used (option order), when h is set
  std::vector<double> h_per_width;                           ///< [m] h_b per bin width (option order), when h is set
  Regime regime = Regime::Undefined;
  Undefined reason = Undefined::None;
  /// Least-squares slope d t_k / d x' over the bins (with >= 2 particles) of the median bin
  /// width: > 0 when the layer thickens along the flow. Set when >= 2 such bins exist.
  std::optional<double> thickness_slope;
  double profile_width = 0.0;       ///< [m] bin width of the profile (the median h_b's width)
  std::vector<ProfileBin> profile;  ///< non-empty bins, along x'; only with keep_profiles
  [[nodiscard]] bool defined() const { return reason == Undefined::None; }
};

/// Per-particle view of one frame and interval (the data behind the quiver plots).
struct FlowingView {
  int axis1 = 0;                      ///< first in-plane axis (0 = x, 1 = y)
  int axis2 = 2;                      ///< second in-plane axis (always z)
  double max_speed = 0.0;             ///< the normalisation speed
  std::vector<double> v_norm;         ///< normalised speed per particle (0 when max_speed is 0)
  std::vector<std::uint8_t> flowing;  ///< 1 when in the interval and passing the setup filter
};

/// Algorithm 1, one frame at a time, with a reusable workspace (one instance per thread).
class LayerAnalysis {
 public:
  /// Throws std::invalid_argument for invalid options.
  explicit LayerAnalysis(LayerOptions options = {});

  [[nodiscard]] const LayerOptions& options() const { return options_; }

  /// Run Algorithm 1 on `frame` for every interval; results in the order of `intervals`. The
  /// reference stays valid until the next compute(). Throws std::invalid_argument for an
  /// invalid interval or setup (unknown kind, drum without radius, bad ledge axis/sign, g <= 0).
  const std::vector<LayerResult>& compute(const Frame& frame, std::span<const Interval> intervals);
  [[nodiscard]] const std::vector<LayerResult>& results() const { return results_; }

 private:
  struct Bin {
    std::int64_t index;
    std::uint32_t count;
    double zmin;
    double zmax;
  };
  void compute_one(LayerResult& r, std::size_t begin, std::size_t end, const double* sums, double gravity, int a1,
                   int a2);
  struct Cell {
    double zmin;
    double zmax;
    std::uint64_t count;
  };
  void bin_pass(const double* p1, const double* p2, std::size_t n, double c, double s, double xmin, double xmax,
                double width, std::vector<Bin>& out);
  static void merge_bins(const std::vector<Bin>& base, std::int64_t factor, std::vector<Bin>& out);
  void finish_profile(LayerResult& r, const std::vector<Bin>& bins, double xmin, double width);

  LayerOptions options_;
  std::vector<LayerResult> results_;
  bool widths_are_multiples_ = false;
  std::vector<std::int64_t> width_factors_;
  double base_width_ = 1.0;
  // workspace (reused across intervals and frames)
  std::vector<double> bounds_;
  WorkArray<std::uint32_t> cls_;
  std::vector<std::size_t> class_offset_;
  std::vector<double> class_sums_;
  WorkArray<double> p1_, p2_;
  std::vector<Cell> cells_;
  std::vector<std::pair<std::int64_t, double>> sparse_;
  std::vector<Bin> base_bins_, bins_, chosen_bins_;
  std::vector<std::vector<Bin>> per_width_bins_;
  WorkArray<double> sel_speed_, mean_speed_;
  std::vector<std::size_t> scatter_cursor_;
  std::vector<std::size_t> order_;
};

/// Convenience: Algorithm 1 on one frame and one interval.
LayerResult flowing_layer(const Frame& frame, const Interval& interval, const LayerOptions& options = {});

/// Normalised speeds and flowing flags per particle (same rules as LayerAnalysis).
FlowingView flowing_view(const Frame& frame, const Interval& interval, const LayerOptions& options = {});

/// The axes (axis1, 2) of the flow plane for this setup and option.
int flow_axis1(const SetupMeta& setup, FlowPlane plane);

// ---------------------------------------------------------------------------------------------
// Sweep: per interval over many frames (Fig. 13: regimes coexisting across intervals)
// ---------------------------------------------------------------------------------------------

struct SweepRow {
  Interval interval;
  std::size_t frames = 0;   ///< frames seen
  std::size_t defined = 0;  ///< frames with a defined I
  // over the frames where the value is defined (unset when none)
  std::optional<double> h_mean, h_min, h_max;
  std::optional<double> i_mean, i_min, i_max;
  std::optional<double> v_mean;      ///< time-mean of V
  std::optional<double> theta_mean;  ///< [rad] time-mean of theta
  std::optional<double> slope_mean;  ///< time-mean of thickness_slope (h along the flow)
  std::optional<double> slope_min, slope_max;
  double n_flowing_mean = 0.0;
  /// Fraction of frames in each regime; they sum to 1 (frames > 0).
  double frac_quasi_static = 0.0, frac_dense = 0.0, frac_gaseous = 0.0, frac_undefined = 0.0;
};

/// Accumulates LayerResult rows frame by frame; rows() gives the summary per interval.
class SweepAccumulator {
 public:
  explicit SweepAccumulator(std::vector<Interval> intervals);
  /// Add one frame's results (as returned by LayerAnalysis::compute for the same intervals).
  /// Throws std::invalid_argument if the results do not match the intervals.
  void add(std::span<const LayerResult> results);
  [[nodiscard]] std::size_t frames() const { return frames_; }
  [[nodiscard]] std::vector<SweepRow> rows() const;

 private:
  struct Acc {
    std::size_t defined = 0, n_h = 0, n_v = 0, n_theta = 0, n_slope = 0;
    double h_sum = 0, h_min = 0, h_max = 0, i_sum = 0, i_min = 0, i_max = 0, v_sum = 0, theta_sum = 0;
    double slope_sum = 0, slope_min = 0, slope_max = 0, n_flowing_sum = 0;
    std::size_t qs = 0, dense = 0, gas = 0, undef = 0;
  };
  std::vector<Interval> intervals_;
  std::vector<Acc> acc_;
  std::size_t frames_ = 0;
};

}  // namespace fl::analysis
