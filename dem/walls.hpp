// flowlayer DEM — walls: shapes (infinite plane, bounded rectangle, inner surface of a
// cylinder) with kinematics (fixed, rotation about an axis with omega(t), translation with
// v(t)). A wall is one query returning an optional contact; the contact sees the wall's
// surface velocity at the contact point. Poses are computed in closed form from t (the angle
// is the exact integral of the piecewise-linear omega(t)), so there is no drift.
#pragma once

#include "dem/vec.hpp"

#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace fl::dem {

/// Piecewise-linear function of time through (t, value) points, constant outside them.
/// A repeated time gives a jump. Empty: identically zero.
class Schedule {
 public:
  Schedule() = default;
  explicit Schedule(std::vector<std::pair<double, double>> points);
  static Schedule constant(double value) { return Schedule({{0.0, value}}); }
  /// 0 before t_on, `value` from t_on on.
  static Schedule step(double t_on, double value) { return Schedule({{t_on, 0.0}, {t_on, value}}); }
  /// 0 before t0, linear to `value` at t1, constant after.
  static Schedule ramp(double t0, double t1, double value) { return Schedule({{t0, 0.0}, {t1, value}}); }
  [[nodiscard]] double value(double t) const;
  /// Integral of value from 0 to t (exact for the piecewise-linear function; t >= 0).
  [[nodiscard]] double integral(double t) const;
  [[nodiscard]] const std::vector<std::pair<double, double>>& points() const { return points_; }

 private:
  std::vector<std::pair<double, double>> points_;
};

struct Kinematics {
  enum class Type { Fixed, Rotation, Translation };
  Type type = Type::Fixed;
  Vec3 axis_point = Vec3::Zero();  ///< rotation: a point on the axis
  Vec3 axis = Vec3::UnitY();       ///< rotation: axis direction (normalised on use)
  Schedule omega;                  ///< rotation: angular speed [rad/s] about `axis` (right hand)
  Vec3 direction = Vec3::UnitZ();  ///< translation: direction (normalised on use)
  Schedule speed;                  ///< translation: speed [m/s] along `direction`

  static Kinematics fixed() { return {}; }
  static Kinematics rotation(const Vec3& point, const Vec3& axis, Schedule omega);
  static Kinematics translation(const Vec3& direction, Schedule speed);
};

struct WallContact {
  Vec3 n;              ///< unit normal from the wall to the particle centre
  double delta = 0.0;  ///< overlap > 0
  Vec3 point;          ///< contact point (on the wall surface)
};

class Wall {
 public:
  enum class Shape { Plane, Rectangle, Cylinder };

  /// Infinite plane through `point` with unit `normal` facing the particles (one-sided).
  static Wall plane(std::string name, const Vec3& point, const Vec3& normal, int material);
  /// Rectangle centred at `center` with normal `normal`, in-plane axis `u` (half extent
  /// half_u) and v = normal x u (half extent half_v). Two-sided; edges and corners handled by
  /// the closest point on the rectangle.
  static Wall rectangle(std::string name, const Vec3& center, const Vec3& normal, const Vec3& u, double half_u,
                        double half_v, int material);
  /// Inner surface of a cylinder (axis through `point` along `axis`, radius `radius`); the
  /// particles are inside. half_length > 0 bounds it axially (|s| <= half_length), 0 = infinite.
  static Wall cylinder(std::string name, const Vec3& point, const Vec3& axis, double radius, double half_length,
                       int material);

  Wall& with_motion(Kinematics k);
  /// Move the wall to its pose at time t.
  void update(double t);
  [[nodiscard]] std::optional<WallContact> contact(const Vec3& x, double r) const;
  /// Velocity of the wall's material point at p (current pose, time of the last update()).
  [[nodiscard]] Vec3 velocity_at(const Vec3& p) const;
  /// Angular velocity vector of the wall (zero unless rotating).
  [[nodiscard]] Vec3 angular_velocity() const;

  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] Shape shape() const { return shape_; }
  [[nodiscard]] int material() const { return material_; }
  [[nodiscard]] const Kinematics& motion() const { return motion_; }
  [[nodiscard]] const Vec3& point() const { return cur_point_; }
  [[nodiscard]] const Vec3& normal() const { return cur_normal_; }
  [[nodiscard]] const Vec3& u_axis() const { return cur_u_; }
  [[nodiscard]] const Vec3& axis() const { return cur_axis_; }
  [[nodiscard]] double radius() const { return radius_; }
  [[nodiscard]] double half_u() const { return half_u_; }
  [[nodiscard]] double half_v() const { return half_v_; }
  [[nodiscard]] double half_length() const { return half_length_; }

 private:
  std::string name_;
  Shape shape_ = Shape::Plane;
  int material_ = 0;
  // Reference geometry (t = 0).
  Vec3 point_ = Vec3::Zero(), normal_ = Vec3::UnitZ(), u_ = Vec3::UnitX(), axis_ = Vec3::UnitY();
  double half_u_ = 0.0, half_v_ = 0.0, radius_ = 0.0, half_length_ = 0.0;
  Kinematics motion_;
  // Current pose.
  Vec3 cur_point_ = Vec3::Zero(), cur_normal_ = Vec3::UnitZ(), cur_u_ = Vec3::UnitX(), cur_axis_ = Vec3::UnitY();
  Vec3 cur_omega_ = Vec3::Zero(), cur_translation_velocity_ = Vec3::Zero(), cur_pivot_ = Vec3::Zero();
};

}  // namespace fl::dem
