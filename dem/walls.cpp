#include "dem/walls.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fl::dem {

Schedule::Schedule(std::vector<std::pair<double, double>> points) : points_(std::move(points)) {
  for (std::size_t k = 1; k < points_.size(); ++k) {
    if (points_[k].first < points_[k - 1].first)
      throw std::invalid_argument("Schedule: times must be non-decreasing (point " + std::to_string(k) +
                                  " at t = " + std::to_string(points_[k].first) + ")");
  }
  for (const auto& [t, v] : points_)
    if (!std::isfinite(t) || !std::isfinite(v)) throw std::invalid_argument("Schedule: non-finite point");
}

double Schedule::value(double t) const {
  if (points_.empty()) return 0.0;
  if (t < points_.front().first) return points_.front().second;
  // Last point with time <= t (so at a jump, the value after the jump).
  auto it = std::upper_bound(points_.begin(), points_.end(), t,
                             [](double tt, const std::pair<double, double>& p) { return tt < p.first; });
  const auto& a = *(it - 1);
  if (it == points_.end()) return a.second;
  const auto& b = *it;
  if (b.first == a.first) return b.second;
  return a.second + (b.second - a.second) * (t - a.first) / (b.first - a.first);
}

double Schedule::integral(double t) const {
  if (points_.empty() || t <= 0.0) return 0.0;
  double sum = 0.0;
  double a = 0.0;  // integrated up to here
  const auto& first = points_.front();
  if (a < first.first) {
    const double b = std::min(t, first.first);
    sum += first.second * (b - a);
    a = b;
    if (a >= t) return sum;
  }
  for (std::size_t k = 0; k + 1 < points_.size(); ++k) {
    // Plain copies, not structured bindings: clang 14 cannot capture those in a lambda.
    const double ta = points_[k].first, va = points_[k].second;
    const double tb = points_[k + 1].first, vb = points_[k + 1].second;
    const double lo = std::max(a, ta), hi = std::min(t, tb);
    if (hi <= lo) continue;
    const auto f = [&](double s) { return va + (vb - va) * (s - ta) / (tb - ta); };
    sum += 0.5 * (f(lo) + f(hi)) * (hi - lo);
    a = hi;
    if (a >= t) return sum;
  }
  return sum + points_.back().second * (t - a);
}

Kinematics Kinematics::rotation(const Vec3& point, const Vec3& axis_dir, Schedule w) {
  Kinematics k;
  k.type = Type::Rotation;
  k.axis_point = point;
  k.axis = axis_dir.normalized();
  k.omega = std::move(w);
  return k;
}

Kinematics Kinematics::translation(const Vec3& dir, Schedule s) {
  Kinematics k;
  k.type = Type::Translation;
  k.direction = dir.normalized();
  k.speed = std::move(s);
  return k;
}

Wall Wall::plane(std::string name, const Vec3& point, const Vec3& normal, int material) {
  Wall w;
  w.name_ = std::move(name);
  w.shape_ = Shape::Plane;
  w.point_ = point;
  w.normal_ = normal.normalized();
  w.material_ = material;
  w.update(0.0);
  return w;
}

Wall Wall::rectangle(std::string name, const Vec3& center, const Vec3& normal, const Vec3& u, double half_u,
                     double half_v, int material) {
  Wall w;
  w.name_ = std::move(name);
  w.shape_ = Shape::Rectangle;
  w.point_ = center;
  w.normal_ = normal.normalized();
  w.u_ = (u - u.dot(w.normal_) * w.normal_).normalized();
  if (!(half_u > 0.0 && half_v > 0.0))
    throw std::invalid_argument("rectangle wall '" + w.name_ + "': half extents must be > 0");
  w.half_u_ = half_u;
  w.half_v_ = half_v;
  w.material_ = material;
  w.update(0.0);
  return w;
}

Wall Wall::cylinder(std::string name, const Vec3& point, const Vec3& axis, double radius, double half_length,
                    int material) {
  Wall w;
  w.name_ = std::move(name);
  w.shape_ = Shape::Cylinder;
  w.point_ = point;
  w.axis_ = axis.normalized();
  if (!(radius > 0.0)) throw std::invalid_argument("cylinder wall '" + w.name_ + "': radius must be > 0");
  w.radius_ = radius;
  w.half_length_ = half_length;
  w.material_ = material;
  w.update(0.0);
  return w;
}

Wall& Wall::with_motion(Kinematics k) {
  motion_ = std::move(k);
  update(0.0);
  return *this;
}

void Wall::update(double t) {
  cur_omega_.setZero();
  cur_translation_velocity_.setZero();
  switch (motion_.type) {
    case Kinematics::Type::Fixed:
      cur_point_ = point_;
      cur_normal_ = normal_;
      cur_u_ = u_;
      cur_axis_ = axis_;
      break;
    case Kinematics::Type::Rotation: {
      const Vec3 a = motion_.axis.normalized();
      const Eigen::Matrix3d rot = Eigen::AngleAxisd(motion_.omega.integral(t), a).toRotationMatrix();
      cur_pivot_ = motion_.axis_point;
      cur_point_ = cur_pivot_ + rot * (point_ - cur_pivot_);
      cur_normal_ = rot * normal_;
      cur_u_ = rot * u_;
      cur_axis_ = rot * axis_;
      cur_omega_ = motion_.omega.value(t) * a;
      break;
    }
    case Kinematics::Type::Translation: {
      const Vec3 d = motion_.direction.normalized();
      cur_point_ = point_ + motion_.speed.integral(t) * d;
      cur_normal_ = normal_;
      cur_u_ = u_;
      cur_axis_ = axis_;
      cur_translation_velocity_ = motion_.speed.value(t) * d;
      break;
    }
  }
}

Vec3 Wall::velocity_at(const Vec3& p) const { return cur_translation_velocity_ + cur_omega_.cross(p - cur_pivot_); }

Vec3 Wall::angular_velocity() const { return cur_omega_; }

std::optional<WallContact> Wall::contact(const Vec3& x, double r) const {
  switch (shape_) {
    case Shape::Plane: {
      const double d = (x - cur_point_).dot(cur_normal_);
      if (d >= r || d <= -r) return std::nullopt;
      return WallContact{cur_normal_, r - d, x - d * cur_normal_};
    }
    case Shape::Rectangle: {
      const Vec3 rel = x - cur_point_;
      const Vec3 v_axis = cur_normal_.cross(cur_u_);
      const double su = std::clamp(rel.dot(cur_u_), -half_u_, half_u_);
      const double sv = std::clamp(rel.dot(v_axis), -half_v_, half_v_);
      const Vec3 q = cur_point_ + su * cur_u_ + sv * v_axis;
      const Vec3 dq = x - q;
      const double dist2 = dq.squaredNorm();
      if (dist2 >= r * r) return std::nullopt;
      const double dist = std::sqrt(dist2);
      Vec3 n = dist > 1e-15 * r ? Vec3(dq / dist) : cur_normal_;
      return WallContact{n, r - dist, q};
    }
    case Shape::Cylinder: {
      const Vec3 rel = x - cur_point_;
      const double s = rel.dot(cur_axis_);
      if (half_length_ > 0.0 && std::abs(s) > half_length_) return std::nullopt;
      const Vec3 radial = rel - s * cur_axis_;
      const double rho = radial.norm();
      const double delta = rho + r - radius_;
      if (delta <= 0.0 || rho <= 0.0) return std::nullopt;
      const Vec3 outward = radial / rho;
      return WallContact{-outward, delta, cur_point_ + s * cur_axis_ + radius_ * outward};
    }
  }
  return std::nullopt;
}

}  // namespace fl::dem
