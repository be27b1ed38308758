#include "sim/wall_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

namespace fl::sim {

namespace {

using dem::Vec3;
using dem::Wall;

struct MeshBuilder {
  std::vector<Vec3> vertices;
  std::vector<std::array<std::int32_t, 3>> triangles;
  std::vector<std::int32_t> wall;
  std::int32_t current = 0;

  std::int32_t vertex(const Vec3& p) {
    vertices.push_back(p);
    return static_cast<std::int32_t>(vertices.size() - 1);
  }
  void triangle(std::int32_t a, std::int32_t b, std::int32_t c) {
    triangles.push_back({a, b, c});
    wall.push_back(current);
  }
};

/// A unit vector perpendicular to unit `a`, as close to `u` as possible.
Vec3 perpendicular(const Vec3& a, const Vec3& u) {
  Vec3 p = u - u.dot(a) * a;
  if (p.norm() < 1e-9) p = a.unitOrthogonal();
  return p.normalized();
}

/// Ring of `k` vertices about `c` in the plane of unit u, v.
std::int32_t ring(MeshBuilder& m, const Vec3& c, const Vec3& u, const Vec3& v, double r, int k) {
  const std::int32_t first = static_cast<std::int32_t>(m.vertices.size());
  for (int i = 0; i < k; ++i) {
    const double phi = 2.0 * std::numbers::pi * i / k;
    m.vertex(c + r * (std::cos(phi) * u + std::sin(phi) * v));
  }
  return first;
}

void add_cylinder(MeshBuilder& m, const Wall& w, int k) {
  const Vec3 a = w.axis().normalized(), u = perpendicular(a, w.u_axis()), v = a.cross(u);
  const double hl = w.half_length() > 0.0 ? w.half_length() : w.radius();
  const std::int32_t r0 = ring(m, w.point() - hl * a, u, v, w.radius(), k);
  const std::int32_t r1 = ring(m, w.point() + hl * a, u, v, w.radius(), k);
  for (int i = 0; i < k; ++i) {
    const int j = (i + 1) % k;
    m.triangle(r0 + i, r0 + j, r1 + i);
    m.triangle(r0 + j, r1 + j, r1 + i);
  }
}

void add_disk(MeshBuilder& m, const Vec3& c, const Wall& w, double r, int k) {
  const Vec3 n = w.normal().normalized(), u = perpendicular(n, w.u_axis()), v = n.cross(u);
  const std::int32_t first = ring(m, c, u, v, r, k);
  const std::int32_t centre = m.vertex(c);
  for (int i = 0; i < k; ++i) m.triangle(centre, first + i, first + (i + 1) % k);
}

void add_rectangle(MeshBuilder& m, const Vec3& c, const Vec3& n, const Vec3& u_in, double hu, double hv) {
  const Vec3 nn = n.normalized(), u = perpendicular(nn, u_in), v = nn.cross(u);
  const std::int32_t a = m.vertex(c - hu * u - hv * v), b = m.vertex(c + hu * u - hv * v);
  const std::int32_t d = m.vertex(c + hu * u + hv * v), e = m.vertex(c - hu * u + hv * v);
  m.triangle(a, b, d);
  m.triangle(a, d, e);
}

/// The cylinder whose axis is along the plane's normal, if any: the plane is its end plate.
const Wall* plate_cylinder(const std::vector<Wall>& walls, const Wall& plane) {
  for (const Wall& w : walls) {
    if (w.shape() == Wall::Shape::Cylinder && std::abs(w.axis().normalized().dot(plane.normal().normalized())) > 0.999)
      return &w;
  }
  return nullptr;
}

double largest_extent(const std::vector<Wall>& walls) {
  double e = 0.0;
  for (const Wall& w : walls) e = std::max({e, w.radius(), w.half_length(), w.half_u(), w.half_v()});
  return e > 0.0 ? e : 0.1;
}

void add_plane(MeshBuilder& m, const std::vector<Wall>& walls, const Wall& w, int k) {
  const Vec3 n = w.normal().normalized();
  if (const Wall* c = plate_cylinder(walls, w)) {
    const Vec3 a = c->axis().normalized();
    const Vec3 centre = c->point() + a * ((w.point() - c->point()).dot(n) / a.dot(n));
    add_disk(m, centre, w, c->radius(), k);
    return;
  }
  const double h = largest_extent(walls);
  add_rectangle(m, w.point(), n, w.u_axis(), h, h);
}

}  // namespace

analysis::WallMesh wall_mesh(const std::vector<dem::Wall>& walls, double t, int segments) {
  std::vector<Wall> posed = walls;
  for (Wall& w : posed) w.update(t);
  MeshBuilder m;
  for (std::size_t i = 0; i < posed.size(); ++i) {
    const Wall& w = posed[i];
    m.current = static_cast<std::int32_t>(i);
    switch (w.shape()) {
      case Wall::Shape::Cylinder:
        add_cylinder(m, w, segments);
        break;
      case Wall::Shape::Rectangle:
        add_rectangle(m, w.point(), w.normal(), w.u_axis(), w.half_u(), w.half_v());
        break;
      case Wall::Shape::Plane:
        add_plane(m, posed, w, segments);
        break;
    }
  }
  analysis::WallMesh out;
  out.vertices.resize(static_cast<Eigen::Index>(m.vertices.size()), 3);
  for (std::size_t i = 0; i < m.vertices.size(); ++i) out.vertices.row(static_cast<Eigen::Index>(i)) = m.vertices[i];
  out.triangles.resize(static_cast<Eigen::Index>(m.triangles.size()), 3);
  for (std::size_t i = 0; i < m.triangles.size(); ++i)
    for (int c = 0; c < 3; ++c)
      out.triangles(static_cast<Eigen::Index>(i), c) = m.triangles[i][static_cast<std::size_t>(c)];
  out.wall = m.wall;
  return out;
}

}  // namespace fl::sim
