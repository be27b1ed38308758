#include "dem/particles.hpp"

#include <cmath>

namespace fl::dem {

void Particles::add(std::int64_t pid, const Vec3& x, const Vec3& v, double r, double density, std::int32_t mat) {
  const double m = density * (4.0 / 3.0) * M_PI * r * r * r;
  id.push_back(pid);
  position.push_back(x);
  velocity.push_back(v);
  angular_velocity.push_back(Vec3::Zero());
  radius.push_back(r);
  mass.push_back(m);
  inertia.push_back(0.4 * m * r * r);
  material.push_back(mat);
  force.push_back(Vec3::Zero());
  torque.push_back(Vec3::Zero());
}

void Particles::reserve(std::size_t n) {
  id.reserve(n);
  position.reserve(n);
  velocity.reserve(n);
  angular_velocity.reserve(n);
  radius.reserve(n);
  mass.reserve(n);
  inertia.reserve(n);
  material.reserve(n);
  force.reserve(n);
  torque.reserve(n);
}

namespace {
template <class T>
void apply_order(std::vector<T>& v, const std::vector<std::size_t>& order) {
  std::vector<T> out;
  out.reserve(order.size());
  for (std::size_t k : order) out.push_back(v[k]);
  v.swap(out);
}
}  // namespace

void Particles::permute(const std::vector<std::size_t>& order) {
  apply_order(id, order);
  apply_order(position, order);
  apply_order(velocity, order);
  apply_order(angular_velocity, order);
  apply_order(radius, order);
  apply_order(mass, order);
  apply_order(inertia, order);
  apply_order(material, order);
  apply_order(force, order);
  apply_order(torque, order);
}

void Particles::remove_if(const std::vector<char>& remove) {
  std::vector<std::size_t> keep;
  keep.reserve(size());
  for (std::size_t i = 0; i < size(); ++i)
    if (!remove[i]) keep.push_back(i);
  permute(keep);
}

}  // namespace fl::dem
