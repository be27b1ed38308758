#include "dem/wall_reach.hpp"

#include <algorithm>
#include <cmath>

namespace fl::dem::detail {

namespace {
/// A lower bound on how far a sphere (centre x, radius r) must move before it can touch the
/// wall in its current pose (<= 0: it may touch now). Each is a distance to a set, so it
/// changes by at most the distance the centre moves.
double wall_gap(const Wall& w, const Vec3& x, double r) {
  switch (w.shape()) {
    case Wall::Shape::Plane: {
      const double d = (x - w.point()).dot(w.normal());
      return std::abs(d) - r;
    }
    case Wall::Shape::Rectangle: {
      const Vec3 rel = x - w.point();
      const Vec3 v_axis = w.normal().cross(w.u_axis());
      const double su = std::clamp(rel.dot(w.u_axis()), -w.half_u(), w.half_u());
      const double sv = std::clamp(rel.dot(v_axis), -w.half_v(), w.half_v());
      return (x - (w.point() + su * w.u_axis() + sv * v_axis)).norm() - r;
    }
    case Wall::Shape::Cylinder: {
      const Vec3 rel = x - w.point();
      const double s = rel.dot(w.axis());
      const double radial = w.radius() - r - (rel - s * w.axis()).norm();
      return w.half_length() > 0.0 ? std::max(radial, std::abs(s) - w.half_length()) : radial;
    }
  }
  return 0.0;
}

/// True when the wall's surface does not move through space (fixed, or turning about an axis
/// that maps the surface onto itself: a cylinder about its own axis, a plane about its normal),
/// so a particle far from it stays out of reach until it has moved that far.
bool wall_surface_is_static(const Wall& w) {
  const Kinematics& k = w.motion();
  if (k.type == Kinematics::Type::Fixed) return true;
  if (k.type != Kinematics::Type::Rotation) return false;
  const Vec3 a = k.axis.normalized();
  const double tol = 1e-12;
  if (w.shape() == Wall::Shape::Plane) return w.normal().cross(a).norm() < tol;
  if (w.shape() == Wall::Shape::Cylinder) {
    const Vec3 off = w.point() - k.axis_point;
    return w.axis().cross(a).norm() < tol && off.cross(a).norm() <= tol * std::max(1.0, off.norm());
  }
  return false;
}
}  // namespace

void WallReach::update(const std::vector<Wall>& walls, const Vec3* x, const double* rad, std::size_t n, double skin,
                       WallSlotTable& slots, int nthreads) {
  const auto nwalls = walls.size();
  always = 0;
  mask.assign(n, 0u);
  const double reach = 1.25 * skin;
  std::uint32_t tested = 0;  // walls with a reach test (bit w)
  for (std::size_t wi = 0; wi < nwalls && wi < 32; ++wi) {
    const auto bit = static_cast<std::uint32_t>(1u) << wi;
    if (!wall_surface_is_static(walls[wi]) || !(reach > 0.0)) {
      always |= bit;
    } else {
      tested |= bit;
    }
  }
  // (walls from the 33rd on have no mask bit and are always tested)
  const bool every = always != 0u || nwalls > 32;  // the pass visits every particle
  if (tested == 0u) {
    candidates.clear();
    slots.hold(candidates, every);
    return;
  }
  std::uint32_t* m_out = mask.data();
  const Wall* w = walls.data();
  const auto ni = static_cast<std::int64_t>(n);
#pragma omp parallel for num_threads(nthreads) schedule(static)
  for (std::int64_t ii = 0; ii < ni; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    std::uint32_t m = 0;
    for (std::size_t wi = 0; wi < nwalls && wi < 32; ++wi) {
      const auto bit = static_cast<std::uint32_t>(1u) << wi;
      if (!(tested & bit)) continue;
      if (wall_gap(w[wi], x[i], rad[i]) < reach) {
        m |= bit;
      } else {
        WallSlot* my = slots.of(i);
        for (int sl = 0; my != nullptr && sl < kWallSlots; ++sl)
          if (my[sl].wall == static_cast<std::int32_t>(wi)) my[sl] = WallSlot{};
      }
    }
    m_out[i] = m;
  }
  // The particles in reach of some tested wall, in index order (the pass visits only these).
  candidates.clear();
  for (std::size_t i = 0; i < n; ++i)
    if (m_out[i] != 0u) candidates.push_back(static_cast<std::uint32_t>(i));
  slots.hold(candidates, every);
}

}  // namespace fl::dem::detail
