#include "analysis/diagnose/drum_observables.hpp"

#include "analysis/io/error.hpp"
#include "analysis/io/reader.hpp"
#include "analysis/kpi/drum_run.hpp"
#include "analysis/layer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <numeric>
#include <unordered_map>

namespace fl::diagnose {

namespace {

using analysis::Frame;

/// The particles of `f` at the given rows, with f's time and setup.
Frame subset(const Frame& f, const std::vector<std::size_t>& rows) {
  Frame s;
  s.time = f.time;
  s.step = f.step;
  s.setup = f.setup;
  s.resize(rows.size(), false);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const std::size_t i = rows[k];
    s.id[k] = f.id[i];
    s.position.row(static_cast<Eigen::Index>(k)) = f.position.row(static_cast<Eigen::Index>(i));
    s.velocity.row(static_cast<Eigen::Index>(k)) = f.velocity.row(static_cast<Eigen::Index>(i));
    s.diameter[static_cast<Eigen::Index>(k)] = f.diameter[static_cast<Eigen::Index>(i)];
    s.mass[static_cast<Eigen::Index>(k)] = f.mass[static_cast<Eigen::Index>(i)];
  }
  return s;
}

double mean_of(const std::vector<double>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

/// Mean speed of the free-surface particles of `f` over the central half of the drum's width
/// across the flow (|x - cx| < R / 2): a particle is at the surface when it lies within one mean
/// diameter of the highest particle top in its column (columns one mean diameter wide).
std::optional<double> surface_speed(const Frame& f, const kpi::DrumGeometry& g) {
  if (f.size() == 0) return std::nullopt;
  const double d = f.diameter.mean();
  std::unordered_map<long, double> top;
  const auto column = [&](Eigen::Index i) { return std::lround(std::floor((f.position(i, 0) - g.center_x) / d)); };
  for (Eigen::Index i = 0; i < f.position.rows(); ++i) {
    const double z = f.position(i, 2) + 0.5 * f.diameter[i];
    auto [it, fresh] = top.try_emplace(column(i), z);
    if (!fresh) it->second = std::max(it->second, z);
  }
  double sum = 0.0;
  std::size_t n = 0;
  for (Eigen::Index i = 0; i < f.position.rows(); ++i) {
    if (std::abs(f.position(i, 0) - g.center_x) >= 0.5 * g.radius) continue;
    if (f.position(i, 2) + 0.5 * f.diameter[i] < top.at(column(i)) - d) continue;
    sum += f.velocity.row(i).norm();
    ++n;
  }
  if (n == 0) return std::nullopt;
  return sum / static_cast<double>(n);
}

double interpolate_at(const std::vector<double>& x, const std::vector<double>& z, double at) {
  for (std::size_t k = 1; k < x.size(); ++k) {
    if ((x[k - 1] - at) * (x[k] - at) > 0.0) continue;
    const double w = x[k] == x[k - 1] ? 0.0 : (at - x[k - 1]) / (x[k] - x[k - 1]);
    return z[k - 1] + w * (z[k] - z[k - 1]);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

void put_if_finite(Observables& out, const std::string& name, double value) {
  if (std::isfinite(value)) out[name] = value;
}

void put_mean(Observables& out, const std::string& name, const std::vector<double>& values) {
  if (!values.empty()) put_if_finite(out, name, mean_of(values));
}

std::optional<kpi::DrumKpiResult> try_finish(const kpi::DrumKpiAnalysis& a, const std::string& where) {
  if (a.frames() == 0) return std::nullopt;
  try {
    return a.finish(where);
  } catch (const InputError&) {
    return std::nullopt;
  }
}

}  // namespace

const std::vector<ObservableInfo>& drum_observable_info() {
  static const std::vector<ObservableInfo> info = {
      {"coi", "px800", true, true, "cohesive index (instrument image analysis)"},
      {"daor", "deg", true, true, "dynamic angle of repose (instrument image analysis)"},
      {"daor_plates", "deg", false, true, "dynamic angle of the particles next to the end plates"},
      {"daor_middle", "deg", false, true, "dynamic angle of the particles in the middle of the width"},
      {"vsurf_plates", "m/s", false, true, "free-surface speed next to the end plates"},
      {"vsurf_middle", "m/s", false, true, "free-surface speed in the middle of the width"},
      {"daor_plate_excess", "deg", false, true, "dynamic angle next to the end plates minus that in the middle"},
      {"vsurf_plate_ratio", "-", false, true, "free-surface speed next to the end plates over that in the middle"},
      {"shell_ratio", "-", false, true, "bed speed at the shell over the shell's speed (1: no slip)"},
      {"surface_rise", "mm", false, false, "free surface at x = -R/2 above the drum axis (upstream)"},
      {"surface_mid", "mm", false, false, "free surface at the drum axis above the axis"},
      {"surface_fall", "mm", false, false, "free surface at x = +R/2 above the drum axis (downstream)"},
      {"layer_h", "d", false, false, "flowing-layer thickness (Algorithm 1, 0.1-1.0) in mean diameters"},
      {"layer_i", "-", false, false, "inertial number of the flowing layer (Algorithm 1, 0.1-1.0)"},
  };
  return info;
}

const ObservableInfo* find_observable(const std::string& name) {
  const auto& all = drum_observable_info();
  const auto it = std::find_if(all.begin(), all.end(), [&](const ObservableInfo& i) { return i.name == name; });
  return it == all.end() ? nullptr : &*it;
}

DrumObservables::DrumObservables(DrumObservableOptions o)
    : o_(o), whole_(kpi::DrumKpiOptions{}), plates_(kpi::DrumKpiOptions{}), middle_(kpi::DrumKpiOptions{}) {
  if (!(o_.plate_band > 0.0 && o_.plate_band <= 0.5))
    throw std::invalid_argument("plate band " + std::to_string(o_.plate_band) + " must lie in (0, 0.5]");
}

void DrumObservables::add(const Frame& f, const std::string& where) {
  const kpi::DrumGeometry g = kpi::drum_geometry(f.setup, where);
  whole_.add(f, where);
  add_bands(f, g, where);
  add_shell(f, g, where);
  add_layer(f);
}

void DrumObservables::add_bands(const Frame& f, const kpi::DrumGeometry& g, const std::string& where) {
  if (f.size() == 0) return;
  const Eigen::ArrayXd r = 0.5 * f.diameter.array();
  const double lo = (f.position.col(1).array() - r).minCoeff();
  const double hi = (f.position.col(1).array() + r).maxCoeff();
  const double band = o_.plate_band * (hi - lo), mid = 0.5 * (lo + hi);
  std::vector<std::size_t> at_plates, in_middle;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double y = f.position(static_cast<Eigen::Index>(i), 1);
    if (y < lo + band || y > hi - band) at_plates.push_back(i);
    if (std::abs(y - mid) < band) in_middle.push_back(i);
  }
  const Frame p = subset(f, at_plates), m = subset(f, in_middle);
  if (p.size() > 0) plates_.add(p, where);
  if (m.size() > 0) middle_.add(m, where);
  if (const auto v = surface_speed(p, g)) vsurf_plates_.push_back(*v);
  if (const auto v = surface_speed(m, g)) vsurf_middle_.push_back(*v);
}

void DrumObservables::add_shell(const Frame& f, const kpi::DrumGeometry& g, const std::string& where) {
  std::optional<double> rpm = kpi::rpm_from_setup(f.setup.setup_text, where);
  if (!rpm) rpm = o_.rpm;
  if (!rpm || *rpm == 0.0) return;
  const double omega = *rpm * 2.0 * std::numbers::pi / 60.0;
  double sum = 0.0;
  std::size_t n = 0;
  for (Eigen::Index i = 0; i < f.position.rows(); ++i) {
    const double rx = f.position(i, 0) - g.center_x, rz = f.position(i, 2) - g.center_z;
    const double dist = std::hypot(rx, rz), radius = 0.5 * f.diameter[i];
    if (rz >= 0.0 || dist + 1.25 * radius < g.radius || dist == 0.0) continue;
    const double vt = (f.velocity(i, 0) * rz - f.velocity(i, 2) * rx) / dist;
    sum += vt / (omega * dist);
    ++n;
  }
  if (n > 0) shell_ratio_.push_back(sum / static_cast<double>(n));
}

void DrumObservables::add_layer(const Frame& f) {
  static const std::array<analysis::Interval, 1> intervals = {analysis::Interval{0.1, 1.0}};
  const analysis::LayerResult& r = layer_.compute(f, intervals).front();
  if (!r.defined() || !r.h || !r.d_mean || !r.inertial) return;
  layer_h_.push_back(*r.h / *r.d_mean);
  layer_i_.push_back(*r.inertial);
}

Observables DrumObservables::finish(const std::string& where) const {
  const kpi::DrumKpiResult w = whole_.finish(where);
  Observables out;
  put_if_finite(out, "coi", w.coi);
  put_if_finite(out, "daor", w.daor_deg);
  const auto p = try_finish(plates_, where), m = try_finish(middle_, where);
  if (p) put_if_finite(out, "daor_plates", p->daor_deg);
  if (m) put_if_finite(out, "daor_middle", m->daor_deg);
  put_mean(out, "vsurf_plates", vsurf_plates_);
  put_mean(out, "vsurf_middle", vsurf_middle_);
  if (p && m) put_if_finite(out, "daor_plate_excess", p->daor_deg - m->daor_deg);
  if (!vsurf_plates_.empty() && !vsurf_middle_.empty() && mean_of(vsurf_middle_) > 0.0)
    put_if_finite(out, "vsurf_plate_ratio", mean_of(vsurf_plates_) / mean_of(vsurf_middle_));
  put_mean(out, "shell_ratio", shell_ratio_);
  const double cx = w.geometry.center_x, cz = w.geometry.center_z, half = 0.5 * w.geometry.radius;
  put_if_finite(out, "surface_rise", 1e3 * (interpolate_at(w.x, w.z, cx - half) - cz));
  put_if_finite(out, "surface_mid", 1e3 * (interpolate_at(w.x, w.z, cx) - cz));
  put_if_finite(out, "surface_fall", 1e3 * (interpolate_at(w.x, w.z, cx + half) - cz));
  put_mean(out, "layer_h", layer_h_);
  put_mean(out, "layer_i", layer_i_);
  return out;
}

Observables drum_observables(const std::string& file, const DrumObservableOptions& o, const io::ReadOptions& read) {
  DrumObservables a(o);
  auto reader = io::open_frames(file, read);
  analysis::Frame f;
  while (reader->next(f)) a.add(f, file);
  return a.finish(file);
}

}  // namespace fl::diagnose
