// flowlayer — per-frame checks behind `inspect` (the healthy-run check: fastest and
// fastest-spinning particle) and the choice of one frame from a stream behind `quiver` (by index
// or nearest in time), and the per-particle rows `quiver` writes (Figs. 11-12).
#pragma once

#include "analysis/frame.hpp"
#include "analysis/layer.hpp"

#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

namespace fl::analysis {

/// Speeds of one frame: |v| per particle (mean and maximum), |omega| per particle (maximum, when
/// the frame has angular velocities), and the ids of the fastest particles (the first one in
/// frame order on ties; -1, and maxima 0, when no particle moves or the frame is empty).
struct FrameSpeeds {
  double mean_speed = 0.0;  ///< [m/s]; 0 for an empty frame
  double max_speed = 0.0;   ///< [m/s]
  std::int64_t id_fastest = -1;
  std::optional<double> max_spin;  ///< [rad/s]; absent without angular velocities
  std::int64_t id_fastest_spin = -1;
};
FrameSpeeds frame_speeds(const Frame& f);

/// One frame out of a stream: the frame with a given 0-based index, or the first of the frames
/// nearest in time to a given time (none when every distance is infinite or NaN). Offer the frames in order until
/// offer() returns false.
class FramePick {
 public:
  static FramePick at_index(long index) { return FramePick(index, std::nullopt); }
  static FramePick nearest(double time) { return FramePick(0, time); }
  /// Consider `f` (moved from when taken). False when no later frame can change the choice.
  bool offer(Frame& f);
  [[nodiscard]] bool found() const { return found_; }
  [[nodiscard]] const Frame& frame() const { return best_; }
  [[nodiscard]] Frame& frame() { return best_; }
  /// Frames offered before the choice was final (all of them unless an index was found).
  [[nodiscard]] long seen() const { return seen_; }

 private:
  FramePick(long index, std::optional<double> time) : index_(index), time_(time) {}
  long index_;
  std::optional<double> time_;
  Frame best_;
  bool found_ = false;
  long seen_ = 0;
  double best_dt_ = std::numeric_limits<double>::infinity();
};

/// One particle of `quiver`: in-plane position and velocity (the view's axes), normalised speed,
/// flowing flag.
struct QuiverRow {
  std::int64_t id = 0;
  double s = 0.0, z = 0.0;    ///< [m] along the view's axis1 (x or y) and axis2 (z)
  double vs = 0.0, vz = 0.0;  ///< [m/s]
  double v_norm = 0.0;
  bool flowing = false;
};
/// The rows of every particle of `f` in frame order, in the plane of `v` (flowing_view of f).
std::vector<QuiverRow> quiver_rows(const Frame& f, const FlowingView& v);

}  // namespace fl::analysis
