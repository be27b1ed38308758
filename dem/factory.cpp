#include "dem/factory.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <unordered_map>

namespace fl::dem {

void Psd::validate() const {
  if (!(base_diameter > 0.0 && std::isfinite(base_diameter)))
    throw std::invalid_argument("PSD: base_diameter = " + std::to_string(base_diameter) + " m (need > 0)");
  if (classes.empty()) throw std::invalid_argument("PSD: no size classes");
  double sum = 0.0;
  for (std::size_t k = 0; k < classes.size(); ++k) {
    if (!(classes[k].scale > 0.0 && std::isfinite(classes[k].scale)))
      throw std::invalid_argument("PSD: class " + std::to_string(k) + " scale = " + std::to_string(classes[k].scale));
    if (!(classes[k].mass_fraction >= 0.0 && std::isfinite(classes[k].mass_fraction)))
      throw std::invalid_argument("PSD: class " + std::to_string(k) +
                                  " mass_fraction = " + std::to_string(classes[k].mass_fraction));
    sum += classes[k].mass_fraction;
  }
  if (!(sum > 0.0)) throw std::invalid_argument("PSD: mass fractions sum to 0");
}

double Psd::min_diameter() const {
  double s = classes.at(0).scale;
  for (const auto& c : classes)
    if (c.mass_fraction > 0.0) s = std::min(s, c.scale);
  return s * base_diameter;
}

double Psd::max_diameter() const {
  double s = 0.0;
  for (const auto& c : classes)
    if (c.mass_fraction > 0.0) s = std::max(s, c.scale);
  return s * base_diameter;
}

std::vector<double> Psd::expected_counts(double total_mass, double density) const {
  double sum = 0.0;
  for (const auto& c : classes) sum += c.mass_fraction;
  std::vector<double> out;
  for (const auto& c : classes) {
    const double d = c.scale * base_diameter;
    out.push_back(total_mass * c.mass_fraction / sum / (density * M_PI / 6.0 * d * d * d));
  }
  return out;
}

Psd Psd::paper_nabh4() {
  // Table 4 (scale factor, mass fraction %) and Table 3 (base diameter 1.862 mm).
  return Psd{1.862e-3,
             {{0.459, 3.061}, {0.644, 13.134}, {0.913, 52.559}, {1.289, 26.184}, {1.598, 3.433}, {1.920, 1.629}}};
}

bool InsertionRegion::contains(const Vec3& x, double r) const {
  for (int k = 0; k < 3; ++k)
    if (x[k] - r < lo[k] || x[k] + r > hi[k]) return false;
  if (cylinder_point) {
    const Vec3 a = cylinder_axis.normalized();
    const Vec3 rel = x - *cylinder_point;
    const Vec3 radial = rel - rel.dot(a) * a;
    if (radial.norm() + r > cylinder_radius) return false;
  }
  return true;
}

Factory::Factory(FactoryConfig cfg) : cfg_(std::move(cfg)), rng_(cfg_.seed) {
  cfg_.psd.validate();
  if (!(cfg_.total_mass > 0.0)) throw std::invalid_argument("factory: total_mass = " + std::to_string(cfg_.total_mass));
  if (!(cfg_.mass_rate > 0.0)) throw std::invalid_argument("factory: mass_rate = " + std::to_string(cfg_.mass_rate));
  if (!(cfg_.interval > 0.0)) throw std::invalid_argument("factory: interval = " + std::to_string(cfg_.interval));
  for (int k = 0; k < 3; ++k)
    if (!(cfg_.region.hi[k] > cfg_.region.lo[k]))
      throw std::invalid_argument("factory: insertion region is empty along axis " + std::to_string(k));
  double sum = 0.0;
  for (const auto& c : cfg_.psd.classes) sum += c.mass_fraction;
  for (const auto& c : cfg_.psd.classes) {
    class_fraction_.push_back(c.mass_fraction / sum);
    st_.class_mass.push_back(0.0);
    st_.class_count.push_back(0);
    const double d = c.scale * cfg_.psd.base_diameter;
    class_particle_mass_.push_back(M_PI / 6.0 * d * d * d);  // times density later
  }
  st_.next_event = cfg_.t_start;
}

int Factory::next_class() const {
  // The class furthest behind its target, measured in particles of that class.
  int best = -1;
  double best_deficit = -1e300;
  const double total_after = st_.inserted_mass;
  for (std::size_t k = 0; k < class_fraction_.size(); ++k) {
    if (class_fraction_[k] <= 0.0) continue;
    const double deficit = (class_fraction_[k] * total_after - st_.class_mass[k]) / class_particle_mass_[k] +
                           class_fraction_[k];  // tie-break toward the larger mass fraction
    if (deficit > best_deficit) {
      best_deficit = deficit;
      best = static_cast<int>(k);
    }
  }
  return best;
}

std::size_t Factory::insert_due(System& sys) {
  if (st_.done || sys.time() + 1e-12 < st_.next_event) return 0;
  st_.next_event += cfg_.interval;
  const double density = sys.materials().at(static_cast<std::size_t>(cfg_.material)).density;
  const double due = std::min(cfg_.total_mass, cfg_.mass_rate * (sys.time() - cfg_.t_start + cfg_.interval));

  // Spatial hash of the particles near the region (existing and newly placed).
  const double dmax = cfg_.psd.max_diameter();
  const double cell = dmax;
  const Vec3 lo = cfg_.region.lo - Vec3::Constant(dmax), hi = cfg_.region.hi + Vec3::Constant(dmax);
  auto key = [&](const Vec3& x) {
    const auto ix = static_cast<std::int64_t>(std::floor((x.x() - lo.x()) / cell));
    const auto iy = static_cast<std::int64_t>(std::floor((x.y() - lo.y()) / cell));
    const auto iz = static_cast<std::int64_t>(std::floor((x.z() - lo.z()) / cell));
    return (iz * 4096 + iy) * 4096 + ix;
  };
  struct Ball {
    Vec3 x;
    double r;
  };
  std::unordered_map<std::int64_t, std::vector<Ball>> grid;
  const Particles& p = sys.particles();
  const Domain& dom = sys.config().domain;
  // Every particle and, across periodic axes, its images: a new particle must not overlap an
  // image either (it would be born overlapping its neighbour through the boundary).
  auto add_ball = [&](const Vec3& x, double r) {
    const Vec3 len = dom.length();
    for (int sx = -1; sx <= 1; ++sx)
      for (int sy = -1; sy <= 1; ++sy)
        for (int sz = -1; sz <= 1; ++sz) {
          const int s[3] = {sx, sy, sz};
          bool ok = true;
          Vec3 y = x;
          for (int k = 0; k < 3 && ok; ++k) {
            if (s[k] == 0) continue;
            ok = dom.periodic[static_cast<std::size_t>(k)];
            y[k] += s[k] * len[k];
          }
          if (ok && (y.array() >= lo.array()).all() && (y.array() <= hi.array()).all()) grid[key(y)].push_back({y, r});
        }
  };
  for (std::size_t i = 0; i < p.size(); ++i) add_ball(p.position[i], p.radius[i]);
  std::array<bool, 3> wraps{};
  for (std::size_t k = 0; k < 3; ++k) {
    const auto c = static_cast<Eigen::Index>(k);
    wraps[k] = dom.periodic[k] && cfg_.region.lo[c] <= dom.lo[c] && cfg_.region.hi[c] >= dom.hi[c];
  }
  auto free_at = [&](const Vec3& x, double r) {
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const Vec3 probe = x + cell * Vec3(dx, dy, dz);
          auto it = grid.find(key(probe));
          if (it == grid.end()) continue;
          for (const Ball& b : it->second)
            if ((b.x - x).squaredNorm() < (b.r + r) * (b.r + r)) return false;
        }
    return true;
  };

  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::size_t placed = 0;
  st_.backlog = 0;
  while (st_.inserted_mass < due) {
    const int k = next_class();
    if (k < 0) break;
    const double d = cfg_.psd.classes[static_cast<std::size_t>(k)].scale * cfg_.psd.base_diameter;
    const double r = 0.5 * d;
    const double m = density * class_particle_mass_[static_cast<std::size_t>(k)];
    if (st_.inserted_mass + 0.5 * m > cfg_.total_mass) {  // the last particle would overshoot by more than half
      st_.done = true;
      break;
    }
    bool ok = false;
    Vec3 x;
    for (int attempt = 0; attempt < cfg_.max_attempts && !ok; ++attempt) {
      InsertionRegion reg = cfg_.region;
      for (int c = 0; c < 3; ++c) {
        const auto axis = static_cast<std::size_t>(c);
        if (wraps[axis]) {  // the region spans a whole periodic axis: anywhere along it, images checked
          x[c] = dom.lo[c] + (dom.hi[c] - dom.lo[c]) * u01(rng_);
          reg.lo[c] = -std::numeric_limits<double>::infinity();
          reg.hi[c] = std::numeric_limits<double>::infinity();
          continue;
        }
        const double a = cfg_.region.lo[c] + r, b = cfg_.region.hi[c] - r;
        x[c] = a < b ? a + (b - a) * u01(rng_) : 0.5 * (a + b);
      }
      ok = reg.contains(x, r) && free_at(x, r);
    }
    if (!ok) {
      st_.backlog = 1;  // region crowded: the rest waits for the next event
      break;
    }
    sys.add_particle(x, cfg_.velocity, r, cfg_.material);
    add_ball(x, r);
    st_.inserted_mass += m;
    st_.class_mass[static_cast<std::size_t>(k)] += m;
    ++st_.class_count[static_cast<std::size_t>(k)];
    ++st_.inserted_count;
    ++placed;
  }
  if (st_.inserted_mass >= cfg_.total_mass) st_.done = true;
  return placed;
}

}  // namespace fl::dem
