// Synthetic drum frames with a known free surface, for the KPI tests.
//
// The bed fills the drum disc below the line z - cz = offset - tan(alpha) (x - cx) (descending
// toward +x, like our drum runs). It is built from a "skin" row of discs of radius r_skin whose
// centres lie r_skin below the line, spaced `skin_step` along it, so the top envelope is the line
// to within r_skin - sqrt(r_skin^2 - (skin_step/2)^2) (1.6 um for the defaults), plus a coarse
// bulk of larger discs kept at least their radius below the line. Discs stay inside the drum.
#pragma once

#include "analysis/frame.hpp"

#include <cmath>
#include <functional>
#include <vector>

namespace fl::kpi::test {

struct Disc {
  double x, z, r;
};

struct BedSpec {
  double radius = 0.042;  // drum radius [m] (84 mm GranuDrum)
  double cx = 0.0, cz = 0.0;
  double alpha = 0.0;   // [rad] surface angle, positive descending toward +x
  double offset = 0.0;  // [m] height of the line above the axis at x = cx
  double r_skin = 0.2e-3, skin_step = 0.05e-3;
  double r_bulk = 0.5e-3, bulk_step = 0.7e-3;
  /// Extra height [m] of the surface as a function of x (e.g. a per-half jitter); 0 by default.
  std::function<double(double)> extra;
};

inline double bed_surface(const BedSpec& s, double x) {
  return s.cz + s.offset - std::tan(s.alpha) * (x - s.cx) + (s.extra ? s.extra(x) : 0.0);
}

inline analysis::Frame bed_frame(const BedSpec& s, double time = 0.0) {
  std::vector<Disc> d;
  const double R = s.radius;
  const double ca = std::cos(s.alpha);
  // Skin: along the line direction, centres r below the line along its local normal.
  const double L = 2.0 * R / std::max(ca, 1e-3);
  const auto local_angle = [&](double x, double h) {
    return std::atan(-(bed_surface(s, x + h) - bed_surface(s, x - h)) / (2.0 * h));
  };
  for (double t = -L; t <= L; t += s.skin_step) {
    const double xl = s.cx + t * ca;
    const double zl = bed_surface(s, xl);
    const double a = s.extra ? local_angle(xl, 0.5 * s.skin_step) : s.alpha;
    const double x = xl - s.r_skin * std::sin(a), z = zl - s.r_skin * std::cos(a);
    if (std::hypot(x - s.cx, z - s.cz) <= R - s.r_skin) d.push_back({x, z, s.r_skin});
  }
  // Bulk: square grid, each disc at least its radius below the line, measured along the local
  // normal (the steepest slope within one radius when the surface is not straight).
  for (double z = s.cz - R; z <= s.cz + R; z += s.bulk_step) {
    for (double x = s.cx - R; x <= s.cx + R; x += s.bulk_step) {
      if (std::hypot(x - s.cx, z - s.cz) > R - s.r_bulk) continue;
      double c = ca;
      if (s.extra) {
        for (double dx : {-s.r_bulk, 0.0, s.r_bulk}) c = std::min(c, std::cos(local_angle(x + dx, 0.5 * s.r_bulk)));
      }
      const double below = (bed_surface(s, x) - z) * c;  // distance below the line along its normal
      if (below < s.r_bulk + 1e-6) continue;
      d.push_back({x, z, s.r_bulk});
    }
  }
  analysis::Frame f;
  f.resize(d.size(), false);
  f.time = time;
  for (std::size_t i = 0; i < d.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    f.id[i] = static_cast<std::int64_t>(i + 1);
    f.position(k, 0) = d[i].x;
    f.position(k, 1) = 0.0;
    f.position(k, 2) = d[i].z;
    f.velocity.row(k).setZero();
    f.diameter(k) = 2.0 * d[i].r;
    f.mass(k) = 1047.0 * M_PI / 6.0 * std::pow(2.0 * d[i].r, 3);
  }
  if (!f.material.empty()) std::fill(f.material.begin(), f.material.end(), 0);
  f.setup.kind = "drum";
  f.setup.drum_radius = R;
  f.setup.drum_center_x = s.cx;
  f.setup.drum_center_z = s.cz;
  return f;
}

/// Population standard deviation (divide by n), computed independently of the code under test.
inline double pop_std(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m += x;
  m /= static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - m) * (x - m);
  return std::sqrt(ss / static_cast<double>(v.size()));
}

}  // namespace fl::kpi::test
