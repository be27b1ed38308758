#include "analysis/heap.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace fl::analysis {

namespace {
[[noreturn]] void bad(const std::string& what, double value) {
  throw std::invalid_argument("heap: " + what + " (value " + std::to_string(value) + ")");
}
}  // namespace

SurfaceProfile heap_surface(const Frame& frame, const SurfaceOptions& o) {
  if (o.axis != 0 && o.axis != 1) bad("surface axis must be 0 (x) or 1 (y)", o.axis);
  if (!std::isfinite(o.lo) || !std::isfinite(o.hi) || !(o.lo < o.hi)) bad("window needs finite lo < hi; lo", o.lo);
  if (!(o.bin_width > 0.0) || !std::isfinite(o.bin_width)) bad("bin_width must be > 0", o.bin_width);
  const auto nbins = static_cast<std::size_t>(std::max(1.0, std::ceil((o.hi - o.lo) / o.bin_width - 1e-9)));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> top(nbins, nan);
  const int cross = o.axis == 0 ? 1 : 0;
  const double v2max = o.max_speed * o.max_speed;
  for (std::size_t i = 0; i < frame.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    const double s = frame.position(k, o.axis), z = frame.position(k, 2);
    if (s < o.lo || s >= o.hi || z < o.z_min || z > o.z_max) continue;
    if (o.cross_range) {
      const double c = frame.position(k, cross);
      if (c < o.cross_range->first || c > o.cross_range->second) continue;
    }
    if (std::isfinite(o.max_speed) && frame.velocity.row(k).squaredNorm() > v2max) continue;
    const auto b = std::min(nbins - 1, static_cast<std::size_t>((s - o.lo) / o.bin_width));
    const double t = z + 0.5 * frame.diameter[k];
    if (std::isnan(top[b]) || t > top[b]) top[b] = t;
  }
  SurfaceProfile p;
  for (std::size_t b = 0; b < nbins; ++b) {
    if (std::isnan(top[b])) continue;
    const double lo = o.lo + static_cast<double>(b) * o.bin_width;
    const double hi = std::min(o.hi, lo + o.bin_width);
    p.s.push_back(0.5 * (lo + hi));
    p.z.push_back(top[b]);
  }
  return p;
}

HeapLine fit_heap_line(std::span<const double> s, std::span<const double> z) {
  if (s.size() != z.size()) bad("fit: s and z differ in length", static_cast<double>(s.size()));
  const std::size_t n = s.size();
  if (n < 2) bad("fit: need at least two points", static_cast<double>(n));
  double ms = 0.0, mz = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    ms += s[i];
    mz += z[i];
  }
  ms /= static_cast<double>(n);
  mz /= static_cast<double>(n);
  double sss = 0.0, ssz = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    sss += (s[i] - ms) * (s[i] - ms);
    ssz += (s[i] - ms) * (z[i] - mz);
  }
  if (!(sss > 0.0)) bad("fit: need at least two distinct s", s[0]);
  HeapLine l;
  l.slope = ssz / sss;
  l.intercept = mz - l.slope * ms;
  l.n = n;
  double r2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = z[i] - (l.intercept + l.slope * s[i]);
    r2 += r * r;
  }
  l.rmse = std::sqrt(r2 / static_cast<double>(n));
  return l;
}

double slope_angle_deg(const HeapLine& line) { return std::atan(std::abs(line.slope)) * 180.0 / std::numbers::pi; }

HeapAngle heap_angle(const Frame& frame, const SurfaceOptions& options) {
  HeapAngle a;
  a.profile = heap_surface(frame, options);
  if (a.profile.size() < 2)
    bad("fewer than two surface bins hold particles; bins", static_cast<double>(a.profile.size()));
  a.line = fit_heap_line(a.profile.s, a.profile.z);
  a.angle_deg = slope_angle_deg(a.line);
  return a;
}

std::pair<double, double> central_window(double lo, double hi, double fraction) {
  if (!(fraction > 0.0 && fraction <= 1.0)) bad("window fraction must be in (0, 1]", fraction);
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi)) bad("window needs finite lo < hi; lo", lo);
  const double c = 0.5 * (lo + hi), h = 0.5 * fraction * (hi - lo);
  return {c - h, c + h};
}

std::pair<double, double> full_heap_window(const SurfaceProfile& p, double base_z, double toe_height,
                                           double plateau_tolerance) {
  const std::size_t n = p.size();
  if (n < 2) bad("full heap window: need at least two bins", static_cast<double>(n));
  const auto imax = static_cast<std::size_t>(std::max_element(p.z.begin(), p.z.end()) - p.z.begin());
  const auto imin = static_cast<std::size_t>(std::min_element(p.z.begin(), p.z.end()) - p.z.begin());
  const bool falls_forward = imin > imax;  // high side at small s
  const double zmax = p.z[imax];
  // Walk from the high end toward the low end.
  std::vector<std::size_t> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = falls_forward ? k : n - 1 - k;
  // The plateau edge: the bin farthest from the high end whose top is within tolerance of the highest.
  std::size_t first = 0;
  for (std::size_t k = 0; k < n; ++k)
    if (p.z[order[k]] >= zmax - plateau_tolerance) first = k;
  std::size_t last = n - 1;
  for (std::size_t k = first; k < n; ++k) {
    if (p.z[order[k]] < base_z + toe_height) {
      last = k == 0 ? 0 : k - 1;
      break;
    }
  }
  if (last <= first) bad("full heap window: fewer than two bins between plateau and toe", static_cast<double>(n));
  const double a = p.s[order[first]], b = p.s[order[last]];
  return {std::min(a, b), std::max(a, b)};
}

std::optional<PeakFlanks> interior_peak(const SurfaceProfile& p, double drop) {
  const std::size_t n = p.size();
  if (n < 5) return std::nullopt;
  const auto ip = static_cast<std::size_t>(std::max_element(p.z.begin(), p.z.end()) - p.z.begin());
  if (ip < 2 || ip + 2 >= n) return std::nullopt;
  if (!(p.z[ip] - p.z.front() > drop && p.z[ip] - p.z.back() > drop)) return std::nullopt;
  PeakFlanks f;
  f.peak_s = p.s[ip];
  f.peak_z = p.z[ip];
  f.low_side = fit_heap_line(std::span(p.s).first(ip + 1), std::span(p.z).first(ip + 1));
  f.high_side = fit_heap_line(std::span(p.s).subspan(ip), std::span(p.z).subspan(ip));
  f.low_side_deg = slope_angle_deg(f.low_side);
  f.high_side_deg = slope_angle_deg(f.high_side);
  return f;
}

std::optional<FallingFlank> falling_flank(const SurfaceProfile& p) {
  const std::size_t n = p.size();
  if (n < 4) return std::nullopt;
  const auto ip = static_cast<std::size_t>(std::max_element(p.z.begin(), p.z.end()) - p.z.begin());
  if (ip == 0 || n - ip < 3) return std::nullopt;
  FallingFlank f;
  f.peak_s = p.s[ip];
  f.peak_z = p.z[ip];
  f.line = fit_heap_line(std::span(p.s).subspan(ip), std::span(p.z).subspan(ip));
  f.angle_deg = slope_angle_deg(f.line);
  f.bins = n - ip;
  return f;
}

DischargeAngles discharge_angles(std::span<const double> t, std::span<const double> m, double tilt_start,
                                 double tilt_rate_deg, double tilt_end, const DischargeOptions& o) {
  if (t.size() != m.size()) bad("discharge history: t and mass differ in length", static_cast<double>(t.size()));
  if (!(o.total_mass > 0.0)) bad("discharge history: total_mass must be > 0", o.total_mass);
  for (std::size_t k = 1; k < t.size(); ++k)
    if (!(t[k] > t[k - 1])) bad("discharge history: times must increase; t", t[k]);
  auto tilt = [&](double tt) {
    const double te = std::min(std::max(tt, tilt_start), tilt_end);
    return tilt_rate_deg * (te - tilt_start);
  };
  DischargeAngles a;
  const double m0 = m.empty() ? 0.0 : m[0];
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (m[k] - m0 > o.initiation_fraction * o.total_mass) {
      a.t_initiation = t[k];
      a.psi2_deg = tilt(t[k]);
      break;
    }
  }
  if (t.size() >= 2) {
    std::vector<double> rate(t.size() - 1);
    double peak = 0.0;
    for (std::size_t k = 0; k + 1 < t.size(); ++k) {
      rate[k] = (m[k + 1] - m[k]) / (t[k + 1] - t[k]);
      peak = std::max(peak, rate[k]);
    }
    if (peak > 0.0) {
      for (std::size_t k = 0; k < rate.size(); ++k) {
        if (rate[k] >= o.collapse_rate_fraction * peak) {
          a.t_collapse = 0.5 * (t[k] + t[k + 1]);
          a.psi_max_deg = tilt(*a.t_collapse);
          break;
        }
      }
    }
  }
  return a;
}

}  // namespace fl::analysis
