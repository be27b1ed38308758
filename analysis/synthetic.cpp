#include "analysis/synthetic.hpp"

#include <cmath>
#include <stdexcept>

namespace fl::analysis::synthetic {

namespace {
constexpr double kPi = 3.14159265358979323846;

std::uint64_t splitmix(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

void set_particle(Frame& f, std::size_t i, double x, double y, double z, double vx, double vy, double vz, double d) {
  const auto k = static_cast<Eigen::Index>(i);
  f.id[i] = static_cast<std::int64_t>(i) + 1;
  f.position(k, 0) = x;
  f.position(k, 1) = y;
  f.position(k, 2) = z;
  f.velocity(k, 0) = vx;
  f.velocity(k, 1) = vy;
  f.velocity(k, 2) = vz;
  f.diameter[k] = d;
  f.mass[k] = 1500.0 * kPi * d * d * d / 6.0;
  f.material[i] = 0;
}
}  // namespace

Rng::Rng(std::uint64_t seed) {
  std::uint64_t x = seed;
  for (auto& s : s_) s = splitmix(x);
}

std::uint64_t Rng::next() {
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double Rng::uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
double Rng::uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

double bagnold_shape(double s) { return 1.0 - std::pow(1.0 - s, 1.5); }
double bagnold_depth(double v) { return 1.0 - std::pow(1.0 - v, 2.0 / 3.0); }
double bagnold_surface_speed(double inertial, double d, double h, double theta0, double gravity) {
  return (2.0 / 3.0) * (inertial / d) * std::sqrt(gravity * h * h * h * std::cos(theta0));
}

Frame incline_layer(const InclineParams& p, std::uint64_t seed) {
  if (!(p.h0 > 0.0 && p.length > 0.0 && p.width >= 0.0 && p.d > 0.0 && p.bed >= 0.0)) {
    throw std::invalid_argument("incline_layer: h0, length, d must be > 0 and width, bed >= 0");
  }
  if (std::abs(p.taper) >= 2.0) throw std::invalid_argument("incline_layer: |taper| must be < 2");
  Rng rng(seed);
  const std::size_t n = p.n_layer + p.n_bed + p.n_sub;
  Frame f;
  f.resize(n, false);
  f.time = 0.0;
  f.setup.kind = "incline";
  f.setup.gravity = p.gravity;
  const double ct = std::cos(p.theta0);
  const double st = std::sin(p.theta0);
  const double us = bagnold_surface_speed(p.inertial, p.d, p.h0, p.theta0, p.gravity);
  auto diameter = [&] { return p.d * (1.0 + p.d_spread * rng.uniform(-1.0, 1.0)); };
  auto put = [&](std::size_t i, double a, double nu, double y, double u) {
    const double x = p.origin_x + a * ct + nu * st;
    const double z = p.origin_z - a * st + nu * ct;
    double vx = u * ct;
    double vy = 0.0;
    double vz = -u * st;
    if (p.fluctuation > 0.0) {
      vx += p.fluctuation * us * rng.uniform(-1.0, 1.0);
      vy += p.fluctuation * us * rng.uniform(-1.0, 1.0);
      vz += p.fluctuation * us * rng.uniform(-1.0, 1.0);
    }
    set_particle(f, i, x, y, z, vx, vy, vz, diameter());
  };
  std::size_t i = 0;
  for (std::size_t k = 0; k < p.n_layer; ++k, ++i) {
    const double a = rng.uniform(0.0, p.length);
    const double hloc = p.h0 * (1.0 + p.taper * (a / p.length - 0.5));
    const double s = rng.uniform();
    const double y = rng.uniform(0.0, p.width);
    put(i, a, s * hloc, y, us * bagnold_shape(s));
  }
  for (std::size_t k = 0; k < p.n_bed; ++k, ++i) {
    const double a = rng.uniform(0.0, p.length);
    const double nu = -p.bed * (1.0 - rng.uniform());  // in [-bed, 0): strictly below the layer
    const double y = rng.uniform(0.0, p.width);
    const double x = p.origin_x + a * ct + nu * st;
    const double z = p.origin_z - a * st + nu * ct;
    set_particle(f, i, x, y, z, 0.0, 0.0, 0.0, diameter());
  }
  for (std::size_t k = 0; k < p.n_sub; ++k, ++i) {
    const double a = rng.uniform(0.0, p.length);
    const double hloc = p.h0 * (1.0 + p.taper * (a / p.length - 0.5));
    const double nu = hloc + p.sub_thickness * rng.uniform();
    const double y = rng.uniform(0.0, p.width);
    put(i, a, nu, y, p.sub_speed * rng.uniform(1.0 - p.sub_spread, 1.0));
  }
  return f;
}

Frame drum_frame(const DrumParams& p, std::uint64_t seed) {
  if (!(p.radius > 0.0 && p.layer_thickness > 0.0 && p.layer_thickness < p.radius && p.d > 0.0)) {
    throw std::invalid_argument("drum_frame: need radius > layer_thickness > 0 and d > 0");
  }
  Rng rng(seed);
  Frame f;
  f.resize(p.n_bed + p.n_layer, false);
  f.setup.kind = "drum";
  f.setup.drum_radius = p.radius;
  f.setup.drum_center_x = p.center_x;
  f.setup.drum_center_z = p.center_z;
  const double cb = std::cos(p.surface_angle);
  const double sb = std::sin(p.surface_angle);
  const double r2 = p.radius * p.radius;
  std::size_t i = 0;
  while (i < p.n_bed) {
    const double dx = rng.uniform(-p.radius, p.radius);
    const double dz = rng.uniform(-p.radius, p.radius);
    if (dx * dx + dz * dz >= r2) continue;
    const double nu = dx * sb + dz * cb;
    if (nu >= -p.layer_thickness) continue;
    const double y = rng.uniform(0.0, p.width);
    set_particle(f, i, p.center_x + dx, y, p.center_z + dz, p.omega * dz, 0.0, -p.omega * dx, p.d);
    ++i;
  }
  while (i < p.n_bed + p.n_layer) {
    const double a = rng.uniform(-p.radius, p.radius);
    const double nu = -p.layer_thickness * rng.uniform();
    const double dx = a * cb + nu * sb;
    const double dz = -a * sb + nu * cb;
    if (dx * dx + dz * dz >= r2) continue;
    const double y = rng.uniform(0.0, p.width);
    const double u = p.layer_speed * rng.uniform(1.0 - p.speed_spread, 1.0);
    set_particle(f, i, p.center_x + dx, y, p.center_z + dz, u * cb, 0.0, -u * sb, p.d);
    ++i;
  }
  return f;
}

void rotate_about_y(Frame& f, double angle, double cx, double cz) {
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  for (Eigen::Index i = 0; i < f.position.rows(); ++i) {
    const double dx = f.position(i, 0) - cx;
    const double dz = f.position(i, 2) - cz;
    f.position(i, 0) = cx + c * dx - s * dz;
    f.position(i, 2) = cz + s * dx + c * dz;
    const double vx = f.velocity(i, 0);
    const double vz = f.velocity(i, 2);
    f.velocity(i, 0) = c * vx - s * vz;
    f.velocity(i, 2) = s * vx + c * vz;
  }
}

HiddenCase hidden_case(HiddenEffect effect, std::uint64_t seed, std::size_t frames) {
  Rng rng(seed * 0x9E3779B97F4A7C15ULL + 12345);
  HiddenCase out;
  out.truth.present = (rng.next() >> 63) != 0;
  InclineParams p;
  p.d = 0.001;
  p.length = 0.1;
  p.width = 0.02;
  p.theta0 = rng.uniform(20.0, 30.0) * kPi / 180.0;
  p.n_layer = 20000;
  p.n_bed = 4000;
  p.bed = 0.005;
  p.fluctuation = 0.0;
  if (effect == HiddenEffect::Stratified) {
    p.h0 = rng.uniform(20.0, 25.0) * p.d;
    if (out.truth.present) {
      p.inertial = rng.uniform(0.003, 0.005);
      const double us = bagnold_surface_speed(p.inertial, p.d, p.h0, p.theta0, p.gravity);
      p.sub_thickness = rng.uniform(1.5, 2.5) * p.d;
      out.truth.sub_speed_ratio = rng.uniform(3.5, 4.5);
      p.sub_speed = out.truth.sub_speed_ratio * us;
      p.sub_spread = 0.15;
      p.n_sub = static_cast<std::size_t>(static_cast<double>(p.n_layer) * p.sub_thickness / p.h0 / 3.0);
    } else {
      p.inertial = rng.uniform(0.002, 0.004);
    }
  } else {
    p.h0 = rng.uniform(15.0, 25.0) * p.d;
    p.inertial = rng.uniform(0.005, 0.02);
    if (out.truth.present) {
      const double mag = rng.uniform(0.3, 0.6);
      p.taper = (rng.next() >> 63) != 0 ? mag : -mag;
    }
    out.truth.layer_slope = p.taper * p.h0 / p.length;
  }
  out.truth.inertial = p.inertial;
  for (std::size_t k = 0; k < frames; ++k) {
    out.frames.push_back(incline_layer(p, rng.next()));
    out.frames.back().time = 0.1 * static_cast<double>(k);
  }
  return out;
}

}  // namespace fl::analysis::synthetic
