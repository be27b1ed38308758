// flowlayer — heap KPIs of the ledge and inclined surface tests (see heap.hpp, doc/heap.md).
#include "analysis/kpi/heap.hpp"

#include "analysis/io/error.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <utility>

namespace fl::kpi {

// ---------------------------------------------------------------------------------------------
// D50

double mass_median_diameter(std::span<const double> d, std::span<const double> w) {
  if (d.empty()) throw std::invalid_argument("mass_median_diameter: no classes");
  if (d.size() != w.size()) throw std::invalid_argument("mass_median_diameter: diameters and fractions differ in size");
  double sum = 0.0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (!(d[i] > 0.0) || !std::isfinite(d[i]))
      throw std::invalid_argument("mass_median_diameter: diameter " + std::to_string(d[i]) + " is not > 0");
    if (!(w[i] >= 0.0) || !std::isfinite(w[i]))
      throw std::invalid_argument("mass_median_diameter: mass fraction " + std::to_string(w[i]) + " is negative");
    sum += w[i];
  }
  if (!(sum > 0.0)) throw std::invalid_argument("mass_median_diameter: mass fractions sum to 0");
  std::vector<std::size_t> order(d.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return d[a] < d[b]; });
  double cum = 0.0, d_prev = 0.0, cum_prev = 0.0;
  bool first = true;
  for (std::size_t i : order) {
    if (w[i] <= 0.0) continue;
    cum += w[i] / sum;
    if (cum >= 0.5) {
      if (first) return d[i];
      return d_prev + (0.5 - cum_prev) / (cum - cum_prev) * (d[i] - d_prev);
    }
    d_prev = d[i];
    cum_prev = cum;
    first = false;
  }
  return d_prev;  // rounding: the cumulative ends a hair below 0.5 only if every fraction is tiny
}

double mass_median_diameter(const dem::Psd& psd) {
  std::vector<double> d, w;
  for (const dem::PsdClass& c : psd.classes) {
    d.push_back(c.scale * psd.base_diameter);
    w.push_back(c.mass_fraction);
  }
  return mass_median_diameter(d, w);
}

double mass_median_diameter(const Psd& psd) {
  std::vector<double> d;
  for (double s : psd.scale) d.push_back(s * psd.base_diameter);
  return mass_median_diameter(d, psd.mass_fraction);
}

namespace {

/// CSV rows "run,kpi,time_s,s_m,top_m,in_fit,fit_m" of a surface: the bins the fit used
/// (in_fit = 1), and for context the bins of [ctx_lo, ctx_hi] outside the fit window on the
/// same grid (in_fit = 0), in order along s, each with the fitted line's height there.
std::string profile_rows(const std::string& run, const char* kpi, const analysis::Frame& frame,
                         const analysis::SurfaceOptions& fit_options, const analysis::HeapAngle& fit, double ctx_lo,
                         double ctx_hi) {
  const double bw = fit_options.bin_width;
  struct Bin {
    double s, top;
    int in_fit;
  };
  std::vector<Bin> bins;
  for (std::size_t k = 0; k < fit.profile.size(); ++k) bins.push_back({fit.profile.s[k], fit.profile.z[k], 1});
  analysis::SurfaceOptions ctx = fit_options;
  ctx.lo = fit_options.lo - std::floor((fit_options.lo - ctx_lo) / bw) * bw;  // the fit's grid, from ctx_lo on
  ctx.hi = ctx_hi;
  if (ctx.lo < ctx.hi) {
    const analysis::SurfaceProfile c = analysis::heap_surface(frame, ctx);
    const double eps = 1e-9 * bw;
    for (std::size_t k = 0; k < c.size(); ++k)
      if (c.s[k] + 0.5 * bw <= fit_options.lo + eps || c.s[k] - 0.5 * bw >= fit_options.hi - eps)
        bins.push_back({c.s[k], c.z[k], 0});
  }
  std::sort(bins.begin(), bins.end(), [](const Bin& a, const Bin& b) { return a.s < b.s; });
  std::string out;
  for (const Bin& b : bins)
    out += fmt::format("{},{},{:.6g},{:.9g},{:.9g},{},{:.9g}\n", run, kpi, frame.time, b.s, b.top, b.in_fit,
                       fit.line.intercept + fit.line.slope * b.s);
  return out;
}

/// heap_angle() of one KPI's surface, its errors naming the run, the KPI and the frame (e.g. a
/// run stopped before the material reached the receiving bin).
analysis::HeapAngle surface_angle(const std::string& path, const std::string& kpi, const analysis::Frame& frame,
                                  const analysis::SurfaceOptions& so) {
  try {
    return analysis::heap_angle(frame, so);
  } catch (const std::invalid_argument& e) {
    throw InputError(path, 0, kpi,
                     fmt::format("no surface to fit in the frame at t = {:.4g} s, x in [{:.1f}, {:.1f}] mm ({}); did "
                                 "the run end before the material got there?",
                                 frame.time, so.lo * 1e3, so.hi * 1e3, e.what()));
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Ledge

LedgeKpi ledge_kpi(const analysis::Frame& f, const dem::LedgeParams& p, const LedgeKpiOptions& o) {
  LedgeKpi k;
  k.time = f.time;
  k.particles = f.size();
  k.d50 = mass_median_diameter(p.psd);
  analysis::SurfaceOptions& so = k.window;
  so.axis = 1;
  so.lo = o.window_lo * p.ledge_position();
  so.hi = o.window_hi * p.ledge_position();
  so.bin_width = o.bin_width.value_or(2.0 * k.d50);
  so.z_min = 0.0;
  so.max_speed = o.max_speed;
  k.fit = analysis::heap_angle(f, so);
  return k;
}

std::string ledge_profile_rows(const std::string& run, const LedgeKpi& k) {
  std::string out;
  const analysis::HeapAngle& a = k.fit;
  for (std::size_t i = 0; i < a.profile.size(); ++i)
    out += fmt::format("{},{:.6g},{:.6g},{:.6g}\n", run, a.profile.s[i], a.profile.z[i],
                       a.line.intercept + a.line.slope * a.profile.s[i]);
  return out;
}

// ---------------------------------------------------------------------------------------------
// Incline

InclineKpiAnalysis::InclineKpiAnalysis(const dem::InclineParams& p, const InclineKpiOptions& o, std::string source)
    : p_(p), o_(o), source_(std::move(source)) {
  k_.run = source_;
  k_.d50 = mass_median_diameter(p_.psd);
  k_.rate = p_.tilt_rate_deg;
  bin_ = o_.bin_width.value_or(2.0 * k_.d50);
}

void InclineKpiAnalysis::add(const analysis::Frame& f) {
  any_ = true;
  const double d50 = k_.d50;
  // The frame written at the tilt start (the first step at or after it) gives Psi_1.
  if (f.time <= p_.tilt_start() + 1e-3) {
    before_tilt_ = f;
    have_before_ = true;
  }
  if (f.time >= p_.tilt_start() - 1e-9 && have_before_) {
    if (!gate_) {
      // Psi_1 from the frame at the tilt start; the gate is two D50 past its heap's toe.
      analysis::SurfaceOptions so;
      so.axis = 0;
      so.lo = -p_.bin_length;
      so.hi = p_.x_end();
      so.bin_width = bin_;
      so.z_min = 0.0;
      const analysis::SurfaceProfile prof = analysis::heap_surface(before_tilt_, so);
      const auto win = analysis::full_heap_window(prof, 0.0, 2.0 * d50, d50);
      analysis::SurfaceOptions s1 = so;
      s1.lo = win.first;
      s1.hi = win.second + 0.5 * so.bin_width;
      k_.psi1_fit = surface_angle(source_, "Psi_1 (the heap at the tilt start)", before_tilt_, s1);
      k_.psi1 = k_.psi1_fit.angle_deg;
      k_.psi1_window = s1;
      k_.psi1_time = before_tilt_.time;
      k_.profile_rows += profile_rows(source_, "psi1", before_tilt_, s1, k_.psi1_fit, so.lo, so.hi);
      gate_ = win.second + 2.0 * d50;
      k_.gate = *gate_;
      for (std::size_t i = 0; i < before_tilt_.size(); ++i)
        k_.heap_mass += before_tilt_.mass[static_cast<Eigen::Index>(i)];
    }
    double m = 0.0;
    for (std::size_t i = 0; i < f.size(); ++i) {
      const auto r = static_cast<Eigen::Index>(i);
      const dem::Vec3 x(f.position(r, 0), f.position(r, 1), f.position(r, 2));
      if (dem::to_surface_frame(p_, x, f.time).x() > *gate_) m += f.mass[r];
    }
    if (k_.history_time.empty() || f.time > k_.history_time.back()) {
      k_.history_time.push_back(f.time);
      k_.history_mass.push_back(m);
    }
  }
  last_ = f;
}

InclineKpi InclineKpiAnalysis::finish() const {
  if (!any_) throw InputError(source_, 0, "frames", "the run file holds no frame");
  if (!have_before_ || !gate_) throw InputError(source_, 0, "frames", "no frame at the tilt start (Psi_1)");
  InclineKpi k = k_;
  analysis::SurfaceOptions& s3 = k.psi3_window;
  s3.axis = 0;
  const auto w3 = analysis::central_window(p_.receiver_x0(), p_.receiver_x1(), o_.psi3_fraction);
  s3.lo = w3.first;
  s3.hi = w3.second;
  s3.bin_width = bin_;
  s3.z_min = p_.receiver_floor();
  s3.z_max = -p_.receiver_drop + 0.05;
  k.psi3_fit = surface_angle(
      source_, "Psi_3 (the receiving bin's central " + fmt::format("{:.0f}", 100.0 * o_.psi3_fraction) + " %)", last_,
      s3);
  k.psi3 = k.psi3_fit.angle_deg;
  k.psi3_time = last_.time;
  k.psi3_peak = analysis::interior_peak(k.psi3_fit.profile, k.d50);
  k.psi3_falling = analysis::falling_flank(k.psi3_fit.profile);
  if (k.psi3_falling)
    k.psi3_peak_fraction = (k.psi3_falling->peak_s - p_.receiver_x0()) / (p_.receiver_x1() - p_.receiver_x0());
  k.profile_rows += profile_rows(source_, "psi3", last_, s3, k.psi3_fit, p_.receiver_x0(), p_.receiver_x1());
  analysis::DischargeOptions d;
  d.total_mass = k.heap_mass;
  d.initiation_fraction = o_.initiation_fraction;
  d.collapse_rate_fraction = o_.collapse_rate_fraction;
  k.discharge =
      analysis::discharge_angles(k.history_time, k.history_mass, p_.tilt_start(), p_.tilt_rate_deg, p_.tilt_end(), d);
  return k;
}

}  // namespace fl::kpi
