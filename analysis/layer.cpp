#include "analysis/layer.hpp"

#include "analysis/huge_pages.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace fl::analysis {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::uint32_t kSkip = std::numeric_limits<std::uint32_t>::max();

std::string num(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

enum class Filter { None, Drum, Ledge };

/// Setup and plane, resolved once per frame.
struct Resolved {
  int a1 = 0;
  int a2 = 2;
  Filter filter = Filter::None;
  double cx = 0.0, cz = 0.0, r2 = 0.0;  // drum: squared distance limit
  int ledge_axis = 1;
  double ledge_pos = 0.0;
  double ledge_sign = 1.0;
  double gravity = 9.81;
};

Resolved resolve(const SetupMeta& s, const LayerOptions& o) {
  Resolved r;
  r.a1 = flow_axis1(s, o.plane);
  if (s.kind == "drum") {
    if (!(std::isfinite(s.drum_radius) && s.drum_radius > 0.0)) {
      throw std::invalid_argument("drum setup needs a drum radius > 0 (value " + num(s.drum_radius) + ")");
    }
    if (!(std::isfinite(s.drum_center_x) && std::isfinite(s.drum_center_z))) {
      throw std::invalid_argument("drum centre must be finite");
    }
    r.filter = Filter::Drum;
    r.cx = s.drum_center_x;
    r.cz = s.drum_center_z;
    const double lim = o.drum_wall_fraction * s.drum_radius;
    r.r2 = lim * lim;
  } else if (s.kind == "ledge") {
    if (s.ledge_axis < 0 || s.ledge_axis > 2) {
      throw std::invalid_argument("ledge axis must be 0, 1 or 2 (value " + std::to_string(s.ledge_axis) + ")");
    }
    if (s.ledge_sign != 1 && s.ledge_sign != -1) {
      throw std::invalid_argument("ledge sign must be +1 or -1 (value " + std::to_string(s.ledge_sign) + ")");
    }
    if (!std::isfinite(s.ledge_position)) throw std::invalid_argument("ledge position must be finite");
    r.filter = Filter::Ledge;
    r.ledge_axis = s.ledge_axis;
    r.ledge_pos = s.ledge_position;
    r.ledge_sign = static_cast<double>(s.ledge_sign);
  } else if (s.kind == "generic" || s.kind == "incline" || s.kind.empty()) {
    r.filter = Filter::None;
  } else {
    throw std::invalid_argument("unknown setup kind '" + s.kind + "' (expected drum, ledge, incline or generic)");
  }
  if (!(std::isfinite(s.gravity) && s.gravity > 0.0)) {
    throw std::invalid_argument("gravity must be finite and > 0 (value " + num(s.gravity) + ")");
  }
  r.gravity = s.gravity;
  return r;
}

/// The setup filter of Algorithm 1 (drum: Vx >= 0, Vz <= 0, inside 0.95 R; ledge: retained side).
inline bool passes(const Resolved& r, const double* p, const double* v) {
  switch (r.filter) {
    case Filter::None:
      return true;
    case Filter::Drum: {
      const double dx = p[0] - r.cx;
      const double dz = p[2] - r.cz;
      return v[0] >= 0.0 && v[2] <= 0.0 && dx * dx + dz * dz < r.r2;
    }
    case Filter::Ledge:
      return r.ledge_sign * (p[r.ledge_axis] - r.ledge_pos) > 0.0;
  }
  return true;
}

double parse_double(std::string_view s, std::string_view item) {
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
  double v = 0.0;
  const auto* first = s.data();
  const auto* last = s.data() + s.size();
  if (!s.empty() && *first == '+') ++first;
  const auto res = std::from_chars(first, last, v);
  if (s.empty() || res.ec != std::errc() || res.ptr != last || !std::isfinite(v)) {
    throw std::invalid_argument("interval '" + std::string(item) + "': '" + std::string(s) + "' is not a number");
  }
  return v;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

void Interval::validate() const {
  if (!(std::isfinite(vmin) && std::isfinite(vmax) && 0.0 <= vmin && vmin <= vmax && vmax <= 1.0)) {
    throw std::invalid_argument("interval [" + num(vmin) + ", " + num(vmax) + "] must satisfy 0 <= vmin <= vmax <= 1");
  }
}

std::vector<Interval> grid_intervals(int steps_per_unit) {
  if (steps_per_unit < 1) throw std::invalid_argument("grid_intervals: steps_per_unit must be >= 1");
  std::vector<Interval> out;
  const double n = static_cast<double>(steps_per_unit);
  for (int a = 0; a < steps_per_unit; ++a) {
    for (int b = a + 1; b <= steps_per_unit; ++b)
      out.push_back({static_cast<double>(a) / n, static_cast<double>(b) / n});
  }
  return out;
}

std::vector<Interval> parse_intervals(std::string_view text) {
  std::string_view t = text;
  while (!t.empty() && t.front() == ' ') t.remove_prefix(1);
  while (!t.empty() && t.back() == ' ') t.remove_suffix(1);
  if (t == "all") return grid_intervals(10);
  if (t.empty()) throw std::invalid_argument("intervals: empty list (expected 'all' or e.g. '0.1-1.0,0.3-0.7')");
  std::vector<Interval> out;
  std::size_t pos = 0;
  while (pos <= t.size()) {
    const std::size_t comma = t.find(',', pos);
    const std::string_view item = t.substr(pos, comma == std::string_view::npos ? std::string_view::npos : comma - pos);
    // the separator: a '-' that is neither the first character nor part of an exponent
    std::size_t dash = std::string_view::npos;
    for (std::size_t k = 1; k < item.size(); ++k) {
      if (item[k] == '-' && item[k - 1] != 'e' && item[k - 1] != 'E') {
        dash = k;
        break;
      }
    }
    if (dash == std::string_view::npos) {
      throw std::invalid_argument("interval '" + std::string(item) + "': expected 'a-b', e.g. '0.1-1.0'");
    }
    Interval iv{parse_double(item.substr(0, dash), item), parse_double(item.substr(dash + 1), item)};
    if (!(0.0 <= iv.vmin && iv.vmin < iv.vmax && iv.vmax <= 1.0)) {
      throw std::invalid_argument("interval '" + std::string(item) + "': needs 0 <= a < b <= 1");
    }
    out.push_back(iv);
    if (comma == std::string_view::npos) break;
    pos = comma + 1;
  }
  return out;
}

std::string_view describe(Undefined u) {
  switch (u) {
    case Undefined::None:
      return "";
    case Undefined::NoParticles:
      return "frame has no particles";
    case Undefined::AtRest:
      return "maximum speed is 0 (all particles at rest)";
    case Undefined::TooFewFlowing:
      return "fewer than 2 flowing particles";
    case Undefined::NoFlowDirection:
      return "mean in-plane velocity of the flowing set is 0 (no flow direction)";
    case Undefined::ZeroThickness:
      return "layer thickness h is 0";
    case Undefined::VerticalFlow:
      return "flow is vertical (cos theta = 0)";
  }
  return "?";
}

void LayerOptions::validate() const {
  if (bin_widths.empty()) throw std::invalid_argument("at least one bin width is needed");
  for (double w : bin_widths) {
    if (!(std::isfinite(w) && w > 0.0))
      throw std::invalid_argument("bin width must be finite and > 0 (value " + num(w) + ")");
  }
  if (!(std::isfinite(drum_wall_fraction) && drum_wall_fraction > 0.0)) {
    throw std::invalid_argument("drum wall fraction must be finite and > 0 (value " + num(drum_wall_fraction) + ")");
  }
  bounds.validate();
}

int flow_axis1(const SetupMeta& setup, FlowPlane plane) {
  switch (plane) {
    case FlowPlane::XZ:
      return 0;
    case FlowPlane::YZ:
      return 1;
    case FlowPlane::Auto:
      break;
  }
  return setup.kind == "ledge" ? 1 : 0;
}

// ---------------------------------------------------------------------------------------------

LayerAnalysis::LayerAnalysis(LayerOptions options) : options_(std::move(options)) {
  options_.validate();
  const double wmin = *std::min_element(options_.bin_widths.begin(), options_.bin_widths.end());
  base_width_ = wmin;
  widths_are_multiples_ = true;
  width_factors_.clear();
  for (double w : options_.bin_widths) {
    const double ratio = w / wmin;
    const double f = std::round(ratio);
    if (!(std::abs(ratio - f) <= 1e-9 * f) || f > 1e6) widths_are_multiples_ = false;
    width_factors_.push_back(static_cast<std::int64_t>(f));
  }
  per_width_bins_.resize(options_.bin_widths.size());
}

namespace {
void reset(LayerResult& r, const Interval& iv) {
  r.interval = iv;
  r.n_flowing = 0;
  r.d_mean.reset();
  r.v_mean.reset();
  r.theta.reset();
  r.h.reset();
  r.inertial.reset();
  r.flow_direction.setZero();
  r.bin_width_m.clear();
  r.h_per_width.clear();
  r.regime = Regime::Undefined;
  r.reason = Undefined::None;
  r.thickness_slope.reset();
  r.profile_width = 0.0;
  r.profile.clear();
}
constexpr int kSums = 5;  // per class: sum vx, vy, vz, d, mean-speed
}  // namespace

const std::vector<LayerResult>& LayerAnalysis::compute(const Frame& frame, std::span<const Interval> intervals) {
  for (const auto& iv : intervals) iv.validate();
  results_.resize(intervals.size());
  for (std::size_t k = 0; k < intervals.size(); ++k) reset(results_[k], intervals[k]);
  if (intervals.empty()) return results_;

  const std::size_t n_all = frame.size();
  if (n_all == 0) {
    for (auto& r : results_) r.reason = Undefined::NoParticles;
    return results_;
  }
  const Resolved res = resolve(frame.setup, options_);
  const int a1 = res.a1;
  const int a2 = res.a2;
  const double* P = frame.position.data();
  const double* V = frame.velocity.data();
  const double* D = frame.diameter.data();

  // 1. speeds and the normalisation speed (over every particle of the frame, before filters)
  resize_huge(sel_speed_, n_all);
  resize_huge(mean_speed_, n_all);
  double vmax_all = 0.0;
  const bool sel3d = options_.normalise_by == SpeedMeasure::Full3D;
  const bool mean3d = options_.mean_speed == SpeedMeasure::Full3D;
  for (std::size_t i = 0; i < n_all; ++i) {
    const double* v = V + 3 * i;
    const double s3 = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    const double sp = std::sqrt(v[a1] * v[a1] + v[a2] * v[a2]);
    const double s = sel3d ? s3 : sp;
    sel_speed_[i] = s;
    mean_speed_[i] = mean3d ? s3 : sp;
    vmax_all = std::max(vmax_all, s);
  }
  if (!(vmax_all > 0.0)) {
    for (auto& r : results_) r.reason = Undefined::AtRest;
    return results_;
  }

  // 2. bucket the filtered particles by the interval bounds (a counting sort by normalised speed):
  //    classes 0:(-inf,u0) 1:{u0} 2:(u0,u1) 3:{u1} ... 2m:(u_{m-1},inf); [u_p,u_q] = classes 2p+1..2q+1
  bounds_.clear();
  for (const auto& iv : intervals) {
    bounds_.push_back(iv.vmin);
    bounds_.push_back(iv.vmax);
  }
  std::sort(bounds_.begin(), bounds_.end());
  bounds_.erase(std::unique(bounds_.begin(), bounds_.end()), bounds_.end());
  const std::size_t n_class = 2 * bounds_.size() + 1;
  class_offset_.assign(n_class + 1, 0);
  class_sums_.assign(n_class * kSums, 0.0);
  resize_huge(cls_, n_all);
  for (std::size_t i = 0; i < n_all; ++i) {
    if (!passes(res, P + 3 * i, V + 3 * i)) {
      cls_[i] = kSkip;
      continue;
    }
    const double vn = sel_speed_[i] / vmax_all;
    const std::size_t j =
        static_cast<std::size_t>(std::upper_bound(bounds_.begin(), bounds_.end(), vn) - bounds_.begin());
    const std::size_t c = (j > 0 && bounds_[j - 1] == vn) ? 2 * (j - 1) + 1 : 2 * j;
    cls_[i] = static_cast<std::uint32_t>(c);
    ++class_offset_[c + 1];
    double* cs = class_sums_.data() + kSums * c;
    const double* v = V + 3 * i;
    cs[0] += v[0];
    cs[1] += v[1];
    cs[2] += v[2];
    cs[3] += D[i];
    cs[4] += mean_speed_[i];
  }
  for (std::size_t c = 0; c < n_class; ++c) class_offset_[c + 1] += class_offset_[c];
  const std::size_t n_kept = class_offset_[n_class];
  resize_huge(p1_, n_kept);
  resize_huge(p2_, n_kept);
  {
    // scatter the in-plane positions into class order (cursor per class, reusing a copy)
    std::vector<std::size_t>& cursor = scatter_cursor_;
    cursor.assign(class_offset_.begin(), class_offset_.end() - 1);
    for (std::size_t i = 0; i < n_all; ++i) {
      const std::uint32_t c = cls_[i];
      if (c == kSkip) continue;
      const std::size_t k = cursor[c]++;
      p1_[k] = P[3 * i + a1];
      p2_[k] = P[3 * i + a2];
    }
  }

  // 3. each interval is a class range, i.e. an index range of p1_/p2_
  for (auto& r : results_) {
    const auto lo =
        static_cast<std::size_t>(std::lower_bound(bounds_.begin(), bounds_.end(), r.interval.vmin) - bounds_.begin());
    const auto hi =
        static_cast<std::size_t>(std::lower_bound(bounds_.begin(), bounds_.end(), r.interval.vmax) - bounds_.begin());
    const std::size_t c0 = 2 * lo + 1;
    const std::size_t c1 = 2 * hi + 1;  // inclusive
    double sums[kSums] = {0, 0, 0, 0, 0};
    for (std::size_t c = c0; c <= c1; ++c) {
      for (int q = 0; q < kSums; ++q) sums[q] += class_sums_[kSums * c + static_cast<std::size_t>(q)];
    }
    compute_one(r, class_offset_[c0], class_offset_[c1 + 1], sums, res.gravity, a1, a2);
  }
  return results_;
}

void LayerAnalysis::compute_one(LayerResult& r, std::size_t begin, std::size_t end, const double* sums, double gravity,
                                int a1, int a2) {
  const std::size_t n = end - begin;
  r.n_flowing = n;
  if (n == 0) {
    r.reason = Undefined::TooFewFlowing;
    return;
  }
  const double dn = static_cast<double>(n);
  const double d_mean = sums[3] / dn;
  r.d_mean = d_mean;
  r.v_mean = sums[4] / dn;
  const Eigen::Vector3d rv(sums[0] / dn, sums[1] / dn, sums[2] / dn);
  const double r1 = rv[a1];
  const double r2 = rv[a2];
  const double rip = std::hypot(r1, r2);
  if (rip > 0.0) {
    r.theta = std::atan2(r2, r1);
    r.flow_direction = rv / rv.norm();
  }
  if (n < 2) {
    r.reason = Undefined::TooFewFlowing;
    return;
  }
  if (!(rip > 0.0)) {
    r.reason = Undefined::NoFlowDirection;
    return;
  }
  const double c = r1 / rip;
  const double s = r2 / rip;

  // rotate into the flow-aligned frame: x' = c p1 + s p2 along the flow, z' = -s p1 + c p2 normal
  // to it (in-plane). This pass finds the span of x'; the bin passes recompute x' and z' (the
  // same expressions, so the same values) instead of storing them.
  double xmin = kInf;
  double xmax = -kInf;
  const double* p1 = p1_.data() + begin;
  const double* p2 = p2_.data() + begin;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = c * p1[i] + s * p2[i];
    xmin = std::min(xmin, x);
    xmax = std::max(xmax, x);
  }

  // thickness per bin width
  const std::size_t nb = options_.bin_widths.size();
  r.bin_width_m.resize(nb);
  r.h_per_width.resize(nb);
  const double scale = options_.bins_in_diameters ? d_mean : 1.0;
  auto mean_thickness = [](const std::vector<Bin>& bins) {
    double sum = 0.0;
    for (const auto& b : bins) sum += b.zmax - b.zmin;
    return bins.empty() ? 0.0 : sum / static_cast<double>(bins.size());
  };
  if (widths_are_multiples_) {
    const double base = base_width_ * scale;
    bin_pass(p1, p2, n, c, s, xmin, xmax, base, base_bins_);
    for (std::size_t k = 0; k < nb; ++k) {
      r.bin_width_m[k] = static_cast<double>(width_factors_[k]) * base;
      if (width_factors_[k] == 1) {
        r.h_per_width[k] = mean_thickness(base_bins_);
      } else {
        merge_bins(base_bins_, width_factors_[k], bins_);
        r.h_per_width[k] = mean_thickness(bins_);
      }
    }
  } else {
    for (std::size_t k = 0; k < nb; ++k) {
      r.bin_width_m[k] = options_.bin_widths[k] * scale;
      bin_pass(p1, p2, n, c, s, xmin, xmax, r.bin_width_m[k], per_width_bins_[k]);
      r.h_per_width[k] = mean_thickness(per_width_bins_[k]);
    }
  }
  // median over the bin widths (mean of the two middle values for an even count)
  order_.resize(nb);
  for (std::size_t k = 0; k < nb; ++k) order_[k] = k;
  std::sort(order_.begin(), order_.end(), [&](std::size_t a, std::size_t b) {
    return r.h_per_width[a] < r.h_per_width[b] || (r.h_per_width[a] == r.h_per_width[b] && a < b);
  });
  const std::size_t mid = (nb - 1) / 2;  // the lower middle: its width gives the profile
  const double h =
      (nb % 2 == 1) ? r.h_per_width[order_[mid]] : 0.5 * (r.h_per_width[order_[mid]] + r.h_per_width[order_[mid + 1]]);
  r.h = h;

  // thickness profile along the flow for the median width
  const std::size_t kc = order_[mid];
  if (widths_are_multiples_) {
    if (width_factors_[kc] == 1) {
      finish_profile(r, base_bins_, xmin, r.bin_width_m[kc]);
    } else {
      merge_bins(base_bins_, width_factors_[kc], chosen_bins_);
      finish_profile(r, chosen_bins_, xmin, r.bin_width_m[kc]);
    }
  } else {
    finish_profile(r, per_width_bins_[kc], xmin, r.bin_width_m[kc]);
  }

  if (!(h > 0.0)) {
    r.reason = Undefined::ZeroThickness;
    return;
  }
  if (!(c != 0.0)) {
    r.reason = Undefined::VerticalFlow;
    return;
  }
  const double inertial = inertial_number(*r.v_mean, d_mean, h, *r.theta, gravity);
  if (!std::isfinite(inertial)) {
    r.reason = Undefined::VerticalFlow;
    return;
  }
  r.inertial = inertial;
  r.regime = classify_inertial(inertial, options_.bounds);
}

void LayerAnalysis::bin_pass(const double* p1, const double* p2, std::size_t n, double c, double s, double xmin,
                             double xmax, double width, std::vector<Bin>& out) {
  out.clear();
  const double kd = std::max(1.0, std::ceil((xmax - xmin) / width));
  const double cap = std::max(1024.0, 4.0 * static_cast<double>(n));
  if (kd <= cap) {
    const auto K = static_cast<std::size_t>(kd);
    cells_.assign(K, Cell{kInf, -kInf, 0});
    Cell* cell = cells_.data();
    const double inv = 1.0 / width;
    for (std::size_t i = 0; i < n; ++i) {
      const double x = c * p1[i] + s * p2[i];
      const double z = -s * p1[i] + c * p2[i];
      const double u = (x - xmin) * inv;
      std::size_t j = u > 0.0 ? static_cast<std::size_t>(u) : 0;
      if (j >= K) j = K - 1;
      Cell& b = cell[j];
      b.zmin = std::min(b.zmin, z);
      b.zmax = std::max(b.zmax, z);
      ++b.count;
    }
    for (std::size_t j = 0; j < K; ++j) {
      if (cell[j].count != 0) {
        out.push_back(
            {static_cast<std::int64_t>(j), static_cast<std::uint32_t>(cell[j].count), cell[j].zmin, cell[j].zmax});
      }
    }
    return;
  }
  // sparse fallback (far more bins than particles): sort (bin, z) pairs
  constexpr double kMaxIndex = 4.0e18;
  const double last = std::min(kd, kMaxIndex) - 1.0;
  sparse_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = c * p1[i] + s * p2[i];
    const double u = std::min(std::max(0.0, std::floor((x - xmin) / width)), last);
    sparse_[i] = {static_cast<std::int64_t>(u), -s * p1[i] + c * p2[i]};
  }
  std::sort(sparse_.begin(), sparse_.end());
  for (const auto& [j, z] : sparse_) {
    if (!out.empty() && out.back().index == j) {
      auto& b = out.back();
      ++b.count;
      b.zmin = std::min(b.zmin, z);
      b.zmax = std::max(b.zmax, z);
    } else {
      out.push_back({j, 1, z, z});
    }
  }
}

void LayerAnalysis::merge_bins(const std::vector<Bin>& base, std::int64_t factor, std::vector<Bin>& out) {
  out.clear();
  for (const auto& b : base) {
    const std::int64_t j = b.index / factor;
    if (!out.empty() && out.back().index == j) {
      auto& o = out.back();
      o.count += b.count;
      o.zmin = std::min(o.zmin, b.zmin);
      o.zmax = std::max(o.zmax, b.zmax);
    } else {
      out.push_back({j, b.count, b.zmin, b.zmax});
    }
  }
}

void LayerAnalysis::finish_profile(LayerResult& r, const std::vector<Bin>& bins, double xmin, double width) {
  r.profile_width = width;
  double sx = 0.0, sy = 0.0, m = 0.0;
  for (const auto& b : bins) {
    if (b.count < 2) continue;
    sx += xmin + (static_cast<double>(b.index) + 0.5) * width;
    sy += b.zmax - b.zmin;
    m += 1.0;
  }
  if (m >= 2.0) {
    const double mx = sx / m;
    const double my = sy / m;
    double sxx = 0.0, sxy = 0.0;
    for (const auto& b : bins) {
      if (b.count < 2) continue;
      const double dx = xmin + (static_cast<double>(b.index) + 0.5) * width - mx;
      sxx += dx * dx;
      sxy += dx * (b.zmax - b.zmin - my);
    }
    if (sxx > 0.0) r.thickness_slope = sxy / sxx;
  }
  if (options_.keep_profiles) {
    r.profile.reserve(bins.size());
    for (const auto& b : bins) {
      r.profile.push_back({xmin + (static_cast<double>(b.index) + 0.5) * width, b.zmax - b.zmin, b.count});
    }
  }
}

// ---------------------------------------------------------------------------------------------

LayerResult flowing_layer(const Frame& frame, const Interval& interval, const LayerOptions& options) {
  LayerAnalysis a(options);
  const Interval ivs[1] = {interval};
  return a.compute(frame, ivs).front();
}

FlowingView flowing_view(const Frame& frame, const Interval& interval, const LayerOptions& options) {
  options.validate();
  interval.validate();
  FlowingView out;
  const std::size_t n = frame.size();
  out.v_norm.assign(n, 0.0);
  out.flowing.assign(n, 0);
  if (n == 0) return out;
  const Resolved res = resolve(frame.setup, options);
  out.axis1 = res.a1;
  out.axis2 = res.a2;
  const double* P = frame.position.data();
  const double* V = frame.velocity.data();
  const bool sel3d = options.normalise_by == SpeedMeasure::Full3D;
  auto speed = [&](std::size_t i) {
    const double* v = V + 3 * i;
    return sel3d ? std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
                 : std::sqrt(v[res.a1] * v[res.a1] + v[res.a2] * v[res.a2]);
  };
  double vmax = 0.0;
  for (std::size_t i = 0; i < n; ++i) vmax = std::max(vmax, speed(i));
  out.max_speed = vmax;
  if (!(vmax > 0.0)) return out;
  for (std::size_t i = 0; i < n; ++i) {
    const double vn = speed(i) / vmax;
    out.v_norm[i] = vn;
    out.flowing[i] = (interval.vmin <= vn && vn <= interval.vmax && passes(res, P + 3 * i, V + 3 * i))
                         ? std::uint8_t{1}
                         : std::uint8_t{0};
  }
  return out;
}

// ---------------------------------------------------------------------------------------------

SweepAccumulator::SweepAccumulator(std::vector<Interval> intervals)
    : intervals_(std::move(intervals)), acc_(intervals_.size()) {}

void SweepAccumulator::add(std::span<const LayerResult> results) {
  if (results.size() != intervals_.size()) {
    throw std::invalid_argument("sweep: " + std::to_string(results.size()) + " results for " +
                                std::to_string(intervals_.size()) + " intervals");
  }
  for (std::size_t k = 0; k < results.size(); ++k) {
    const LayerResult& r = results[k];
    if (!(r.interval == intervals_[k])) throw std::invalid_argument("sweep: results are not in the interval order");
    Acc& a = acc_[k];
    a.n_flowing_sum += static_cast<double>(r.n_flowing);
    switch (r.regime) {
      case Regime::QuasiStatic:
        ++a.qs;
        break;
      case Regime::Dense:
        ++a.dense;
        break;
      case Regime::Gaseous:
        ++a.gas;
        break;
      case Regime::Undefined:
        ++a.undef;
        break;
    }
    if (r.h && *r.h > 0.0) {
      a.h_sum += *r.h;
      a.h_min = a.n_h == 0 ? *r.h : std::min(a.h_min, *r.h);
      a.h_max = a.n_h == 0 ? *r.h : std::max(a.h_max, *r.h);
      ++a.n_h;
    }
    if (r.inertial) {
      a.i_sum += *r.inertial;
      a.i_min = a.defined == 0 ? *r.inertial : std::min(a.i_min, *r.inertial);
      a.i_max = a.defined == 0 ? *r.inertial : std::max(a.i_max, *r.inertial);
      ++a.defined;
    }
    if (r.v_mean) {
      a.v_sum += *r.v_mean;
      ++a.n_v;
    }
    if (r.theta) {
      a.theta_sum += *r.theta;
      ++a.n_theta;
    }
    if (r.thickness_slope && r.h && *r.h > 0.0) {
      a.slope_sum += *r.thickness_slope;
      a.slope_min = a.n_slope == 0 ? *r.thickness_slope : std::min(a.slope_min, *r.thickness_slope);
      a.slope_max = a.n_slope == 0 ? *r.thickness_slope : std::max(a.slope_max, *r.thickness_slope);
      ++a.n_slope;
    }
  }
  ++frames_;
}

std::vector<SweepRow> SweepAccumulator::rows() const {
  std::vector<SweepRow> out(intervals_.size());
  for (std::size_t k = 0; k < intervals_.size(); ++k) {
    const Acc& a = acc_[k];
    SweepRow& s = out[k];
    s.interval = intervals_[k];
    s.frames = frames_;
    s.defined = a.defined;
    if (a.n_h > 0) {
      s.h_mean = a.h_sum / static_cast<double>(a.n_h);
      s.h_min = a.h_min;
      s.h_max = a.h_max;
    }
    if (a.defined > 0) {
      s.i_mean = a.i_sum / static_cast<double>(a.defined);
      s.i_min = a.i_min;
      s.i_max = a.i_max;
    }
    if (a.n_v > 0) s.v_mean = a.v_sum / static_cast<double>(a.n_v);
    if (a.n_theta > 0) s.theta_mean = a.theta_sum / static_cast<double>(a.n_theta);
    if (a.n_slope > 0) {
      s.slope_mean = a.slope_sum / static_cast<double>(a.n_slope);
      s.slope_min = a.slope_min;
      s.slope_max = a.slope_max;
    }
    if (frames_ > 0) {
      const double f = static_cast<double>(frames_);
      s.n_flowing_mean = a.n_flowing_sum / f;
      s.frac_quasi_static = static_cast<double>(a.qs) / f;
      s.frac_dense = static_cast<double>(a.dense) / f;
      s.frac_gaseous = static_cast<double>(a.gas) / f;
      s.frac_undefined = static_cast<double>(a.undef) / f;
    }
  }
  return out;
}

}  // namespace fl::analysis
