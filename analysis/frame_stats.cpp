#include "analysis/frame_stats.hpp"

#include <cmath>
#include <utility>

namespace fl::analysis {

FrameSpeeds frame_speeds(const Frame& f) {
  FrameSpeeds s;
  double vsum = 0.0, wmax = 0.0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    const double v = f.velocity.row(r).norm();
    vsum += v;
    if (v > s.max_speed) {
      s.max_speed = v;
      s.id_fastest = f.id[i];
    }
    if (f.angular_velocity) {
      const double w = f.angular_velocity->row(r).norm();
      if (w > wmax) {
        wmax = w;
        s.id_fastest_spin = f.id[i];
      }
    }
  }
  s.mean_speed = f.size() > 0 ? vsum / static_cast<double>(f.size()) : 0.0;
  if (f.angular_velocity) s.max_spin = wmax;
  return s;
}

bool FramePick::offer(Frame& f) {
  if (time_) {
    const double d = std::abs(f.time - *time_);
    if (d < best_dt_) {
      best_dt_ = d;
      best_ = f;
      found_ = true;
    }
  } else if (seen_ == index_) {
    best_ = std::move(f);
    found_ = true;
    return false;
  }
  ++seen_;
  return true;
}

std::vector<QuiverRow> quiver_rows(const Frame& f, const FlowingView& v) {
  std::vector<QuiverRow> rows(f.size());
  for (std::size_t i = 0; i < f.size(); ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    rows[i] = QuiverRow{
        f.id[i],     f.position(r, v.axis1), f.position(r, v.axis2), f.velocity(r, v.axis1), f.velocity(r, v.axis2),
        v.v_norm[i], v.flowing[i] != 0};
  }
  return rows;
}

}  // namespace fl::analysis
