#include "sim/export/stl.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <utility>

namespace fl::sim::exporting {

using dem::Vec3;

namespace {

void facet(std::string& s, const Vec3& a, const Vec3& b, const Vec3& c) {
  Vec3 n = (b - a).cross(c - a);
  if (n.norm() > 0.0) n.normalize();
  fmt::format_to(std::back_inserter(s),
                 "facet normal {:.9g} {:.9g} {:.9g}\n outer loop\n  vertex {:.12g} {:.12g} {:.12g}\n"
                 "  vertex {:.12g} {:.12g} {:.12g}\n  vertex {:.12g} {:.12g} {:.12g}\n endloop\nendfacet\n",
                 n.x(), n.y(), n.z(), a.x(), a.y(), a.z(), b.x(), b.y(), b.z(), c.x(), c.y(), c.z());
}

void quad(std::string& s, const Vec3& c, const Vec3& u, const Vec3& v) {
  // Corners c -u -v, c +u -v, c +u +v, c -u +v: counter-clockwise about u x v.
  facet(s, c - u - v, c + u - v, c + u + v);
  facet(s, c - u - v, c + u + v, c - u + v);
}

/// Two unit vectors spanning the plane normal to n.
std::array<Vec3, 2> plane_basis(const Vec3& n) {
  const Vec3 helper = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 u = n.cross(helper).normalized();
  return {u, n.cross(u)};
}

/// An infinite plane as the rectangle where it cuts the domain (LIGGGHTS drops mesh elements
/// outside its box): for a plane normal to x, y or z the box's face, shrunk by 1e-9 of its size;
/// otherwise a square of half the domain's smallest extent about the domain centre's foot point.
void plane(std::string& s, const dem::Wall& w, const dem::Domain& d) {
  const Vec3 n = w.normal().normalized();
  const Vec3 centre = 0.5 * (d.lo + d.hi), half_box = 0.5 * (1.0 - 1e-9) * d.length();
  const Vec3 foot = centre - (centre - w.point()).dot(n) * n;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(std::abs(n[k]) - 1.0) > 1e-12) continue;
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    Vec3 u = Vec3::Zero(), v = Vec3::Zero();
    u[i] = half_box[i];
    v[j] = half_box[j];
    if (u.cross(v).dot(n) < 0.0) std::swap(u, v);
    quad(s, foot, u, v);
    return;
  }
  const auto [u, v] = plane_basis(n);
  const double half = half_box.minCoeff();
  quad(s, foot, half * u, half * v);
}

void cylinder(std::string& s, const dem::Wall& w, const dem::Domain& d, int n) {
  const Vec3 a = w.axis().normalized();
  const auto [e1, e2] = plane_basis(a);
  const double half = w.half_length() > 0.0 ? w.half_length() : d.length().norm();
  const Vec3 lo = w.point() - half * a, hi = w.point() + half * a;
  // Circumscribed: facet k is tangent to the circle at angle 2 pi k / n (its middle line lies on
  // the cylinder), its vertex lines at R / cos(pi / n), the largest deviation, outside it.
  const double Rv = w.radius() / std::cos(M_PI / n);
  for (int k = 0; k < n; ++k) {
    const double t0 = 2.0 * M_PI * (k - 0.5) / n, t1 = 2.0 * M_PI * (k + 0.5) / n;
    const Vec3 r0 = Rv * (std::cos(t0) * e1 + std::sin(t0) * e2);
    const Vec3 r1 = Rv * (std::cos(t1) * e1 + std::sin(t1) * e2);
    facet(s, lo + r0, hi + r1, lo + r1);  // normals face the axis (the particles' side)
    facet(s, lo + r0, hi + r0, hi + r1);
  }
}

}  // namespace

int cylinder_facets(double R, double max_deviation) {
  const double c = std::clamp(R / (R + max_deviation), -1.0, 1.0);
  return std::max(24, static_cast<int>(std::ceil(M_PI / std::acos(c))));
}

std::string wall_stl(const dem::Wall& w, const std::string& name, const dem::Domain& d, int facets) {
  std::string s = "solid " + name + "\n";
  switch (w.shape()) {
    case dem::Wall::Shape::Rectangle: {
      const Vec3 u = w.u_axis().normalized(), v = w.normal().cross(u).normalized();
      quad(s, w.point(), w.half_u() * u, w.half_v() * v);
      break;
    }
    case dem::Wall::Shape::Plane:
      plane(s, w, d);
      break;
    case dem::Wall::Shape::Cylinder:
      cylinder(s, w, d, facets);
      break;
  }
  return s + "endsolid " + name + "\n";
}

}  // namespace fl::sim::exporting
