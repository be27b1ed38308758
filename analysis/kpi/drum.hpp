// flowlayer — rotating-drum KPIs measured the way the GranuDrum instrument's image analysis does
// it, so that simulation and experiment are measured alike:
//   frame -> binary image of the drum cross-section (particles projected on xz as discs)
//         -> interface per pixel column (first filled pixel from the top; NaN outside the crop circle)
//         -> N evenly spaced frames -> averaged interface (fit a line per interface, rotate by the
//            mean angle, NaN-mean per column, de-rotate)
//         -> cohesive index (sum of per-column population std / cropped diameter, x 800 / D_px),
//            dynamic angle of repose (averaged interface at +-D/10 from the drum axis),
//            free-surface profile (metres) with a cubic and a piecewise-linear fit.
// Convention: BenDJenkins/granudrum_analysis (granudrum_analysis.py, commit 1dc19f90); ASTM
// D8648 itself was not available (not verified).
// Formulas, parameters and the differences from that code: doc/kpi.md.
#pragma once

#include "analysis/frame.hpp"
#include "analysis/kpi/fit.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace fl::kpi {

/// The drum cross-section in the xz plane: axis position and inner radius [m].
struct DrumGeometry {
  double center_x = 0.0;
  double center_z = 0.0;
  double radius = 0.0;
};
/// From Frame::setup (kind "drum", drum_radius > 0). Throws fl::InputError naming `where` otherwise.
DrumGeometry drum_geometry(const analysis::SetupMeta& setup, const std::string& where);

/// Binary image of the drum's bounding square [cx - R, cx + R] x [cz - R, cz + R]: `px` x `px`
/// pixels, row 0 at the top (largest z), column 0 at the left (smallest x). A pixel is filled when
/// its centre lies inside a particle's projected disc.
class DrumImage {
 public:
  DrumImage(int px, const DrumGeometry& g);
  /// Fill the pixels whose centres lie in the disc of radius r about (x, z) [m].
  void fill_disc(double x, double z, double r);
  [[nodiscard]] bool filled(int row, int col) const {
    return data_[static_cast<std::size_t>(row) * static_cast<std::size_t>(px_) + static_cast<std::size_t>(col)] != 0;
  }
  [[nodiscard]] int size() const { return px_; }
  [[nodiscard]] double pixel() const { return pixel_; }  ///< [m] per pixel = D / px
  [[nodiscard]] const DrumGeometry& geometry() const { return g_; }
  [[nodiscard]] double column_x(int col) const;  ///< [m] x of the column centre
  /// Write a plain PBM (P1 would be large; this writes P4, binary) for inspection.
  void write_pbm(const std::string& path) const;

 private:
  int px_;
  DrumGeometry g_;
  double pixel_;
  std::vector<std::uint8_t> data_;
};

/// Render a frame: every particle's disc (radius diameter/2) projected on xz.
DrumImage render_drum(const analysis::Frame& f, const DrumGeometry& g, int px);

/// Interface of one image, one value per column: the height of the first filled pixel from the
/// top, in pixels above the image bottom (px - row, the top edge of that pixel, as in Jenkins'
/// find-first), or NaN when the column has no filled pixel or the point (column centre, height)
/// lies farther than (px/2)(1 - crop) from the image centre.
std::vector<double> find_interface(const DrumImage& img, double crop);

/// The frames used: N evenly spaced of `total` as in Jenkins' import_images (no randomness):
/// indices floor(k * total / N) - 1 for k = 1..N. n <= 0 or n >= total: all frames.
std::vector<std::size_t> select_frames(std::size_t total, long n);

/// The averaged interface (pixel units, one value per column) of several interfaces, Jenkins'
/// average_interface: fit a line to each interface, rotate all points about the image centre by
/// minus the mean angle, integerise x (nearest column), average points per column, fill interior
/// gaps linearly, NaN-mean over interfaces per column, then de-rotate the same way.
/// `mean_angle` (optional) receives the mean fitted angle [rad], positive when the interface rises
/// to the right. Throws std::invalid_argument if an interface has fewer than two finite points.
std::vector<double> average_interface(const std::vector<std::vector<double>>& interfaces, int px,
                                      double* mean_angle = nullptr);

/// Per-column deviation sigma(x) = sqrt( sum_k (avg(x) - y_k(x))^2 / N_x ) over the finite y_k(x)
/// (NaN where N_x = 0 or avg(x) is NaN), pixels.
std::vector<double> column_sigma(const std::vector<std::vector<double>>& interfaces, const std::vector<double>& avg);

/// CoI = sum_x sigma(x) / (px (1 - crop)) * (800 / px).
double cohesive_index(const std::vector<double>& sigma, int px, double crop);

/// Dynamic angle of repose [deg] from the averaged interface: the heights at the abscissae D/10
/// left and right of the drum axis (linear interpolation between column centres), angle =
/// atan2(z_left - z_right, x_right - x_left): positive when the surface descends toward +x (the
/// drum's flow direction in our run files; Jenkins' 180 - atan2(...) gives the same value there).
/// NaN when either height is undefined.
double dynamic_angle_deg(const std::vector<double>& avg, int px);

struct DrumKpiOptions {
  int image_px = 800;  ///< pixels across the drum diameter
  double crop = 0.10;  ///< fraction of the diameter cropped at the edge (10 %)
  long frames = 0;     ///< N evenly spaced frames; 0 = all
  int piecewise_segments = 4;
  /// Throws std::invalid_argument naming the bad value.
  void validate() const;
};

struct DrumKpiResult {
  double coi = 0.0;             ///< cohesive index, 800-px units
  double daor_deg = 0.0;        ///< dynamic angle of repose [deg]; NaN when undefined
  double mean_angle_deg = 0.0;  ///< mean of the per-frame fitted interface angles, same sign as daor
  std::size_t frames_seen = 0;
  std::size_t frames_used = 0;
  std::vector<double> frame_times;  ///< [s] of the frames used
  int image_px = 0;
  double crop = 0.0;
  DrumGeometry geometry;
  // Free-surface profile, one entry per column with a finite averaged interface:
  std::vector<double> x;                     ///< [m] column centre
  std::vector<double> z;                     ///< [m] averaged interface height
  std::vector<double> sigma;                 ///< [m] per-column deviation over the frames
  std::vector<int> n_frames;                 ///< frames with a finite interface at that column
  std::vector<double> cubic;                 ///< z = sum c_j (x - cx)^j, metres, relative to the drum axis x
  std::optional<PiecewiseLinear> piecewise;  ///< over (x - cx) [m] -> z [m]; absent if too few points
  double line_angle_deg = 0.0;               ///< angle of the straight-line fit over the whole averaged surface
};

/// Per-frame pass (prepare -> add -> finish): renders each frame, keeps its interface (a few kB),
/// and computes the KPIs over the selected frames at the end.
class DrumKpiAnalysis {
 public:
  explicit DrumKpiAnalysis(DrumKpiOptions o);
  /// Render and store the interface. `where` names the source in errors. The drum geometry comes
  /// from f.setup and must be the same for every frame.
  void add(const analysis::Frame& f, const std::string& where);
  [[nodiscard]] std::size_t frames() const { return interfaces_.size(); }
  /// Throws fl::InputError (naming `where`) when no frame was added or no interface was found.
  [[nodiscard]] DrumKpiResult finish(const std::string& where) const;
  [[nodiscard]] const std::vector<std::vector<double>>& interfaces() const { return interfaces_; }

 private:
  DrumKpiOptions o_;
  std::optional<DrumGeometry> g_;
  std::vector<std::vector<double>> interfaces_;
  std::vector<double> times_;
};

}  // namespace fl::kpi
