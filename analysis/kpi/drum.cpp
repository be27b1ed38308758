// flowlayer — drum KPIs as the GranuDrum image analysis computes them (see drum.hpp, doc/kpi.md).
#include "analysis/kpi/drum.hpp"

#include "analysis/io/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <stdexcept>

namespace fl::kpi {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDeg = 180.0 / std::numbers::pi;

/// Pixel abscissa of column i relative to the image centre: i + 0.5 - px/2.
double column_u(std::size_t i, int px) { return static_cast<double>(i) + 0.5 - 0.5 * px; }

/// Jenkins' rotate_and_integerise: rotate the finite points (u_i, w_i) by -angle about the
/// centre, put each on the nearest column, average per column, fill interior empty columns by
/// linear interpolation; NaN outside the occupied column range. Values are heights relative to
/// the image centre (w).
std::vector<double> rotate_and_integerise(const std::vector<double>& w, int px, double angle) {
  const auto n = static_cast<std::size_t>(px);
  std::vector<double> sum(n, 0.0);
  std::vector<int> count(n, 0);
  const double c = std::cos(angle), s = std::sin(angle);
  long lo = px, hi = -1;
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (!std::isfinite(w[i])) continue;
    const double u = column_u(i, px);
    const double ur = c * u + s * w[i];
    const double wr = -s * u + c * w[i];
    const long col = std::lround(ur + 0.5 * px - 0.5);
    if (col < 0 || col >= px) continue;
    sum[static_cast<std::size_t>(col)] += wr;
    ++count[static_cast<std::size_t>(col)];
    lo = std::min(lo, col);
    hi = std::max(hi, col);
  }
  std::vector<double> out(n, kNaN);
  if (hi < lo) return out;
  for (auto i = static_cast<std::size_t>(lo); i <= static_cast<std::size_t>(hi); ++i) {
    if (count[i] > 0) out[i] = sum[i] / count[i];
  }
  // Interior gaps: linear between the nearest filled columns (Jenkins averages the previous and
  // the next finite value, which is the same for one-column gaps).
  std::size_t prev = static_cast<std::size_t>(lo);
  for (auto i = static_cast<std::size_t>(lo) + 1; i <= static_cast<std::size_t>(hi); ++i) {
    if (count[i] == 0) continue;
    for (std::size_t g = prev + 1; g < i; ++g) {
      const double t = static_cast<double>(g - prev) / static_cast<double>(i - prev);
      out[g] = out[prev] + t * (out[i] - out[prev]);
    }
    prev = i;
  }
  return out;
}

}  // namespace

DrumGeometry drum_geometry(const analysis::SetupMeta& setup, const std::string& where) {
  if (setup.kind == "generic" && setup.setup_text.empty()) {  // no setup of its own: another code's file
    throw InputError(where, 0, "--drum-radius",
                     "a drum analysis needs the drum's geometry, which the file does not carry: give --drum-radius R "
                     "(and --drum-center X,Z when the axis is not at 0,0)");
  }
  if (setup.kind != "drum") {
    throw InputError(where, 0, "setup.kind", "drum KPIs need a drum setup (give --drum-radius for other codes' files)",
                     setup.kind);
  }
  if (!(setup.drum_radius > 0.0) || !std::isfinite(setup.drum_radius)) {
    throw InputError(where, 0, "setup.drum_radius", "must be a positive length [m]",
                     fmt::format("{}", setup.drum_radius));
  }
  return DrumGeometry{setup.drum_center_x, setup.drum_center_z, setup.drum_radius};
}

DrumImage::DrumImage(int px, const DrumGeometry& g) : px_(px), g_(g), pixel_(2.0 * g.radius / px) {
  if (px < 10) throw std::invalid_argument(fmt::format("DrumImage: image size must be >= 10 px, got {}", px));
  if (!(g.radius > 0.0)) throw std::invalid_argument("DrumImage: drum radius must be > 0");
  data_.assign(static_cast<std::size_t>(px) * static_cast<std::size_t>(px), 0);
}

double DrumImage::column_x(int col) const { return g_.center_x - g_.radius + (col + 0.5) * pixel_; }

void DrumImage::fill_disc(double x, double z, double r) {
  if (!(r > 0.0)) return;
  const double x0 = g_.center_x - g_.radius;    // left edge
  const double ztop = g_.center_z + g_.radius;  // top edge
  const long c0 = std::max(0L, static_cast<long>(std::ceil((x - r - x0) / pixel_ - 0.5)));
  const long c1 = std::min(static_cast<long>(px_) - 1, static_cast<long>(std::floor((x + r - x0) / pixel_ - 0.5)));
  for (long c = c0; c <= c1; ++c) {
    const double dx = x0 + (static_cast<double>(c) + 0.5) * pixel_ - x;
    const double h2 = r * r - dx * dx;
    if (h2 < 0.0) continue;
    const double h = std::sqrt(h2);
    const long r0 = std::max(0L, static_cast<long>(std::ceil((ztop - (z + h)) / pixel_ - 0.5)));
    const long r1 =
        std::min(static_cast<long>(px_) - 1, static_cast<long>(std::floor((ztop - (z - h)) / pixel_ - 0.5)));
    for (long row = r0; row <= r1; ++row) {
      data_[static_cast<std::size_t>(row) * static_cast<std::size_t>(px_) + static_cast<std::size_t>(c)] = 1;
    }
  }
}

void DrumImage::write_pbm(const std::string& path) const {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw InputError(path, 0, "", "cannot open for writing");
  out << "P4\n" << px_ << ' ' << px_ << '\n';
  const int bytes = (px_ + 7) / 8;
  std::vector<char> line(static_cast<std::size_t>(bytes));
  for (int r = 0; r < px_; ++r) {
    std::fill(line.begin(), line.end(), 0);
    for (int c = 0; c < px_; ++c) {
      if (filled(r, c)) line[static_cast<std::size_t>(c / 8)] |= static_cast<char>(0x80 >> (c % 8));
    }
    out.write(line.data(), bytes);
  }
}

DrumImage render_drum(const analysis::Frame& f, const DrumGeometry& g, int px) {
  DrumImage img(px, g);
  for (std::size_t i = 0; i < f.size(); ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    img.fill_disc(f.position(r, 0), f.position(r, 2), 0.5 * f.diameter(r));
  }
  return img;
}

std::vector<double> find_interface(const DrumImage& img, double crop) {
  const int px = img.size();
  const double rc = 0.5 * px * (1.0 - crop);
  std::vector<double> y(static_cast<std::size_t>(px), kNaN);
  for (int c = 0; c < px; ++c) {
    for (int r = 0; r < px; ++r) {
      if (!img.filled(r, c)) continue;
      const double v = px - r;
      const double u = column_u(static_cast<std::size_t>(c), px);
      const double w = v - 0.5 * px;
      if (u * u + w * w <= rc * rc) y[static_cast<std::size_t>(c)] = v;
      break;
    }
  }
  return y;
}

std::vector<std::size_t> select_frames(std::size_t total, long n) {
  std::vector<std::size_t> idx;
  if (n <= 0 || static_cast<std::size_t>(n) >= total) {
    for (std::size_t i = 0; i < total; ++i) idx.push_back(i);
    return idx;
  }
  const auto nn = static_cast<std::size_t>(n);
  for (std::size_t k = 1; k <= nn; ++k) idx.push_back(k * total / nn - 1);
  return idx;
}

std::vector<double> average_interface(const std::vector<std::vector<double>>& interfaces, int px, double* mean_angle) {
  if (interfaces.empty()) throw std::invalid_argument("average_interface: no interfaces");
  const auto n = static_cast<std::size_t>(px);
  std::vector<double> u(n);
  for (std::size_t i = 0; i < n; ++i) u[i] = column_u(i, px);
  double angle = 0.0;
  std::vector<std::vector<double>> w(interfaces.size());
  for (std::size_t k = 0; k < interfaces.size(); ++k) {
    if (interfaces[k].size() != n) throw std::invalid_argument("average_interface: interface length differs from px");
    w[k].resize(n);
    for (std::size_t i = 0; i < n; ++i) w[k][i] = interfaces[k][i] - 0.5 * px;
    LineFit f;
    try {
      f = fit_line(u, w[k]);
    } catch (const std::invalid_argument&) {
      throw std::invalid_argument(fmt::format("average_interface: interface {} has fewer than two points", k));
    }
    angle += std::atan(f.slope);
  }
  angle /= static_cast<double>(interfaces.size());
  if (mean_angle != nullptr) *mean_angle = angle;
  std::vector<double> sum(n, 0.0);
  std::vector<int> count(n, 0);
  for (const auto& wk : w) {
    const auto rot = rotate_and_integerise(wk, px, angle);
    for (std::size_t i = 0; i < n; ++i) {
      if (std::isfinite(rot[i])) {
        sum[i] += rot[i];
        ++count[i];
      }
    }
  }
  std::vector<double> mean_rot(n, kNaN);
  for (std::size_t i = 0; i < n; ++i) {
    if (count[i] > 0) mean_rot[i] = sum[i] / count[i];
  }
  auto avg = rotate_and_integerise(mean_rot, px, -angle);
  for (double& v : avg) v += 0.5 * px;
  return avg;
}

std::vector<double> column_sigma(const std::vector<std::vector<double>>& interfaces, const std::vector<double>& avg) {
  std::vector<double> s(avg.size(), kNaN);
  for (std::size_t i = 0; i < avg.size(); ++i) {
    if (!std::isfinite(avg[i])) continue;
    double ss = 0.0;
    int n = 0;
    for (const auto& y : interfaces) {
      if (i < y.size() && std::isfinite(y[i])) {
        ss += (avg[i] - y[i]) * (avg[i] - y[i]);
        ++n;
      }
    }
    if (n > 0) s[i] = std::sqrt(ss / n);
  }
  return s;
}

double cohesive_index(const std::vector<double>& sigma, int px, double crop) {
  double sum = 0.0;
  for (double s : sigma) {
    if (std::isfinite(s)) sum += s;
  }
  return sum / (px * (1.0 - crop)) * (800.0 / px);
}

double dynamic_angle_deg(const std::vector<double>& avg, int px) {
  const auto at = [&](double u) {
    const double c = u + 0.5 * px - 0.5;  // fractional column index
    const double f = std::floor(c);
    const auto i0 = static_cast<long>(f);
    if (i0 < 0 || i0 + 1 >= static_cast<long>(avg.size())) return kNaN;
    const double t = c - f;
    const double a = avg[static_cast<std::size_t>(i0)], b = avg[static_cast<std::size_t>(i0 + 1)];
    if (t == 0.0) return a;
    return a + t * (b - a);
  };
  const double uL = -0.1 * px, uR = 0.1 * px;
  const double zL = at(uL), zR = at(uR);
  if (!std::isfinite(zL) || !std::isfinite(zR)) return kNaN;
  return std::atan2(zL - zR, uR - uL) * kDeg;
}

void DrumKpiOptions::validate() const {
  if (image_px < 50 || image_px > 20000) {
    throw std::invalid_argument(fmt::format("image size must be 50..20000 px, got {}", image_px));
  }
  if (!(crop >= 0.0 && crop < 1.0)) throw std::invalid_argument(fmt::format("crop must be in [0, 1), got {}", crop));
  if (frames < 0) throw std::invalid_argument(fmt::format("number of frames must be >= 0 (0 = all), got {}", frames));
  if (piecewise_segments < 1) throw std::invalid_argument("piecewise segments must be >= 1");
}

DrumKpiAnalysis::DrumKpiAnalysis(DrumKpiOptions o) : o_(o) { o_.validate(); }

void DrumKpiAnalysis::add(const analysis::Frame& f, const std::string& where) {
  const DrumGeometry g = drum_geometry(f.setup, where);
  if (g_) {
    const double tol = 1e-9 * g_->radius;
    if (std::abs(g.radius - g_->radius) > tol || std::abs(g.center_x - g_->center_x) > tol ||
        std::abs(g.center_z - g_->center_z) > tol) {
      throw InputError(where, 0, "setup.drum_radius", "drum geometry differs from the earlier frames",
                       fmt::format("R = {} at ({}, {})", g.radius, g.center_x, g.center_z));
    }
  } else {
    g_ = g;
  }
  const DrumImage img = render_drum(f, g, o_.image_px);
  interfaces_.push_back(find_interface(img, o_.crop));
  times_.push_back(f.time);
}

DrumKpiResult DrumKpiAnalysis::finish(const std::string& where) const {
  if (interfaces_.empty()) throw InputError(where, 0, "", "no frames to compute drum KPIs from");
  DrumKpiResult r;
  r.frames_seen = interfaces_.size();
  r.image_px = o_.image_px;
  r.crop = o_.crop;
  r.geometry = *g_;
  const auto idx = select_frames(interfaces_.size(), o_.frames);
  std::vector<std::vector<double>> sel;
  for (auto i : idx) {
    std::size_t finite = 0;
    for (double v : interfaces_[i]) finite += std::isfinite(v) ? 1 : 0;
    if (finite < 2) {
      throw InputError(where, 0, "",
                       fmt::format("frame at t = {} s has no free surface inside the crop circle", times_[i]));
    }
    sel.push_back(interfaces_[i]);
    r.frame_times.push_back(times_[i]);
  }
  r.frames_used = sel.size();
  double angle = 0.0;
  const auto avg = average_interface(sel, o_.image_px, &angle);
  r.mean_angle_deg = -angle * kDeg;
  const auto sig = column_sigma(sel, avg);
  r.coi = cohesive_index(sig, o_.image_px, o_.crop);
  r.daor_deg = dynamic_angle_deg(avg, o_.image_px);
  DrumImage geom(o_.image_px, *g_);
  const double pxm = geom.pixel();
  std::vector<double> xr;
  for (std::size_t i = 0; i < avg.size(); ++i) {
    if (!std::isfinite(avg[i])) continue;
    r.x.push_back(geom.column_x(static_cast<int>(i)));
    xr.push_back(r.x.back() - g_->center_x);
    r.z.push_back(g_->center_z - g_->radius + avg[i] * pxm);
    r.sigma.push_back(std::isfinite(sig[i]) ? sig[i] * pxm : kNaN);
    int n = 0;
    for (const auto& y : sel) n += std::isfinite(y[i]) ? 1 : 0;
    r.n_frames.push_back(n);
  }
  if (xr.size() >= 4) r.cubic = fit_polynomial(xr, r.z, 3);
  if (xr.size() >= 2) r.line_angle_deg = -std::atan(fit_line(xr, r.z).slope) * kDeg;
  if (xr.size() >= static_cast<std::size_t>(4 * o_.piecewise_segments)) {
    try {
      r.piecewise = fit_piecewise_linear(xr, r.z, o_.piecewise_segments);
    } catch (const std::invalid_argument&) {
      r.piecewise.reset();  // a gap in the surface: the profile is still written, without this fit
    }
  }
  return r;
}

}  // namespace fl::kpi
