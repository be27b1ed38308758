// flowlayer tests — a two-body harness for the contact law (dem/contact.hpp).
//
// Integrates two spheres, or one sphere and a fixed plane, with the scheme the engine uses:
// velocity Verlet for translation (half-kick, drift, force, half-kick) and the same for rotation
// with the scalar moment of inertia of a solid sphere, I = 0.4 m R^2. Each step calls
// fl::dem::hertz_mindlin with
//   n        unit normal from j (or the plane) to i,
//   delta    overlap R_i + R_j - |x_i - x_j| (plane: R_i - (x_i - p).n_wall),
//   R*, m*   R_i R_j/(R_i+R_j), m_i m_j/(m_i+m_j)   (plane: R_i, m_i),
//   arm      R_i - delta/2, R_j - delta/2            (plane: arm_j = 0),
//   I_r      [1/(I_i + m_i R_i^2) + 1/(I_j + m_j R_j^2)]^-1   (plane: I_i + m_i R_i^2),
//   v_rel    v_i - v_j - (arm_i w_i + arm_j w_j) x n,  w_rel = w_i - w_j (plane: w_j = 0).
// The contact history is dropped when the overlap ends. SI units.
//
// Also: closed-form Hertz impact values and the Rayleigh time, used to set expectations and
// time steps independently of the code under test.
#pragma once

#include <Eigen/Geometry>  // cross(): dem/vec.hpp includes only <Eigen/Core> (see the report)
#include <cctype>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <ostream>
#include <string>

#include "dem/contact.hpp"

namespace fl::dem::testing {

struct Material {
  double E = 0.0;    ///< Young's modulus [Pa]
  double nu = 0.0;   ///< Poisson's ratio
  double rho = 0.0;  ///< density [kg/m^3]
};

/// GoogleTest prints a Material parameter as "E = 4.8e+10 Pa, nu = 0.2, rho = 2800 kg/m^3".
inline void PrintTo(const Material& m, std::ostream* os) {
  *os << "E = " << m.E << " Pa, nu = " << m.nu << ", rho = " << m.rho << " kg/m^3";
}

/// A case name as one word of a GoogleTest parameter name: "Al_alloy" -> "AlAlloy",
/// "glass" -> "Glass" (each '_'-separated part capitalised, the '_' dropped).
inline std::string camel_case(const std::string& s) {
  std::string out;
  bool up = true;
  for (char ch : s) {
    if (ch == '_') {
      up = true;
      continue;
    }
    out += up ? static_cast<char>(std::toupper(static_cast<unsigned char>(ch))) : ch;
    up = false;
  }
  return out;
}

inline double sphere_mass(double R, double rho) { return rho * 4.0 / 3.0 * M_PI * R * R * R; }

/// Rayleigh time T_R = pi R sqrt(rho/G)/(0.1631 nu + 0.8766), G = E/(2(1+nu)) (physics-facts §7).
inline double rayleigh_time(const Material& mat, double R) {
  const double G = mat.E / (2.0 * (1.0 + mat.nu));
  return M_PI * R * std::sqrt(mat.rho / G) / (0.1631 * mat.nu + 0.8766);
}

/// Effective modulus 1/E* = (1-nu_1^2)/E_1 + (1-nu_2^2)/E_2 (independent of make_pair_constants).
inline double effective_E(const Material& a, const Material& b) {
  return 1.0 / ((1.0 - a.nu * a.nu) / a.E + (1.0 - b.nu * b.nu) / b.E);
}

/// Closed-form Hertz values for an elastic normal impact at relative normal speed v
/// (physics-facts §4): delta_max = (15 m* v^2/(16 E* sqrt(R*)))^(2/5),
/// F_max = 4/3 E* sqrt(R*) delta_max^(3/2), t_c = 2 sqrt(pi) Gamma(7/5)/Gamma(9/10) delta_max/v
/// (= 2.9433 delta_max/v, i.e. 2.868 (m*^2/(R* E*^2 v))^(1/5)).
struct HertzImpact {
  double delta_max = 0.0;
  double f_max = 0.0;
  double t_c = 0.0;
};
inline HertzImpact hertz_impact(double E_star, double R_star, double m_star, double v) {
  HertzImpact h;
  h.delta_max = std::pow(15.0 * m_star * v * v / (16.0 * E_star * std::sqrt(R_star)), 0.4);
  h.f_max = 4.0 / 3.0 * E_star * std::sqrt(R_star) * std::pow(h.delta_max, 1.5);
  h.t_c = 2.0 * std::sqrt(M_PI) * std::tgamma(1.4) / std::tgamma(0.9) * h.delta_max / v;
  return h;
}

struct Sphere {
  double R = 0.0;
  double m = 0.0;
  double I = 0.0;  ///< 0.4 m R^2
  Vec3 x = Vec3::Zero();
  Vec3 v = Vec3::Zero();
  Vec3 w = Vec3::Zero();
};

inline Sphere make_sphere(double R, double rho, const Vec3& x, const Vec3& v = Vec3::Zero(),
                          const Vec3& w = Vec3::Zero()) {
  Sphere s;
  s.R = R;
  s.m = sphere_mass(R, rho);
  s.I = 0.4 * s.m * R * R;
  s.x = x;
  s.v = v;
  s.w = w;
  return s;
}

/// A fixed infinite plane through `point` with unit `normal` pointing to the side of the sphere.
struct Plane {
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();
};

/// What the law saw and returned in one evaluation (only while in contact).
struct ContactSample {
  double t = 0.0;
  ContactGeometry g;
  Vec3 v_rel = Vec3::Zero();
  Vec3 omega_rel = Vec3::Zero();
  ContactForces f;
};

class TwoBody {
 public:
  /// Sphere i against sphere j.
  TwoBody(const ContactLaw& law, const PairConstants& pc, const Sphere& i, const Sphere& j, double dt)
      : law_(law), pc_(pc), i_(i), j_(j), dt_(dt) {
    compute_forces();
    prev_gap_ = gap_;
  }
  /// Sphere i against a fixed plane.
  TwoBody(const ContactLaw& law, const PairConstants& pc, const Sphere& i, const Plane& wall, double dt)
      : law_(law), pc_(pc), i_(i), wall_(wall), dt_(dt) {
    compute_forces();
    prev_gap_ = gap_;
  }

  /// Gravity acting on both bodies (the plane does not move). Only the body forces change;
  /// the contact law is not re-evaluated (its history is untouched).
  void set_gravity(const Vec3& g) {
    f_i_ += i_.m * (g - gravity_);
    if (j_) f_j_ += j_->m * (g - gravity_);
    gravity_ = g;
  }
  /// Called after every force evaluation in contact.
  void set_observer(std::function<void(const ContactSample&)> obs) { observer_ = std::move(obs); }

  /// One velocity-Verlet step: half-kick, drift, force, half-kick (translation and rotation).
  void step() {
    half_kick();
    i_.x += dt_ * i_.v;
    if (j_) j_->x += dt_ * j_->v;
    t_ += dt_;
    prev_gap_ = gap_;
    compute_forces();
    half_kick();
    // Entry / exit times interpolated linearly on the surface gap.
    if (prev_gap_ > 0.0 && gap_ <= 0.0) {
      t_in_ = t_ - dt_ + dt_ * prev_gap_ / (prev_gap_ - gap_);
      ++contacts_started_;
    }
    if (prev_gap_ <= 0.0 && gap_ > 0.0) t_out_ = t_ - dt_ + dt_ * (-prev_gap_) / (gap_ - prev_gap_);
  }

  double time() const { return t_; }
  double dt() const { return dt_; }
  const Sphere& i() const { return i_; }
  const Sphere& j() const { return *j_; }
  bool has_j() const { return j_.has_value(); }
  bool in_contact() const { return gap_ < 0.0; }
  double gap() const { return gap_; }                  ///< surface separation; < 0 is overlap
  const ContactForces& forces() const { return cf_; }  ///< last law output (zero out of contact)
  const ContactState& state() const { return state_; }
  double entry_time() const { return t_in_; }
  double exit_time() const { return t_out_; }
  int contacts_started() const { return contacts_started_; }

  double kinetic_energy() const {
    double k = 0.5 * i_.m * i_.v.squaredNorm() + 0.5 * i_.I * i_.w.squaredNorm();
    if (j_) k += 0.5 * j_->m * j_->v.squaredNorm() + 0.5 * j_->I * j_->w.squaredNorm();
    return k;
  }
  /// Total angular momentum about a fixed point (the plane's share is not counted).
  Vec3 angular_momentum(const Vec3& origin) const {
    Vec3 L = (i_.x - origin).cross(i_.m * i_.v) + i_.I * i_.w;
    if (j_) L += (j_->x - origin).cross(j_->m * j_->v) + j_->I * j_->w;
    return L;
  }
  Vec3 linear_momentum() const {
    Vec3 p = i_.m * i_.v;
    if (j_) p += j_->m * j_->v;
    return p;
  }

 private:
  void half_kick() {
    const double h = 0.5 * dt_;
    i_.v += h * f_i_ / i_.m;
    i_.w += h * t_i_ / i_.I;
    if (j_) {
      j_->v += h * f_j_ / j_->m;
      j_->w += h * t_j_ / j_->I;
    }
  }

  void compute_forces() {
    f_i_ = i_.m * gravity_;
    t_i_ = Vec3::Zero();
    if (j_) {
      f_j_ = j_->m * gravity_;
      t_j_ = Vec3::Zero();
    }
    ContactGeometry g;
    Vec3 w_j = Vec3::Zero();
    Vec3 v_j = Vec3::Zero();
    if (j_) {
      const Vec3 d = i_.x - j_->x;
      const double dist = d.norm();
      gap_ = dist - i_.R - j_->R;
      g.n = d / dist;
      g.delta = -gap_;
      g.R_star = i_.R * j_->R / (i_.R + j_->R);
      g.m_star = i_.m * j_->m / (i_.m + j_->m);
      g.I_r = 1.0 / (1.0 / (i_.I + i_.m * i_.R * i_.R) + 1.0 / (j_->I + j_->m * j_->R * j_->R));
      g.arm_i = i_.R - 0.5 * g.delta;
      g.arm_j = j_->R - 0.5 * g.delta;
      w_j = j_->w;
      v_j = j_->v;
    } else {
      gap_ = (i_.x - wall_.point).dot(wall_.normal) - i_.R;
      g.n = wall_.normal;
      g.delta = -gap_;
      g.R_star = i_.R;
      g.m_star = i_.m;
      g.I_r = i_.I + i_.m * i_.R * i_.R;
      g.arm_i = i_.R - 0.5 * g.delta;
      g.arm_j = 0.0;
    }
    if (gap_ >= 0.0) {
      state_ = ContactState{};  // history dropped when the contact ends
      cf_ = ContactForces{};
      return;
    }
    const Vec3 v_rel = i_.v - v_j - (g.arm_i * i_.w + g.arm_j * w_j).cross(g.n);
    const Vec3 w_rel = i_.w - w_j;
    cf_ = hertz_mindlin(law_, pc_, g, v_rel, w_rel, dt_, state_);
    f_i_ += cf_.force_i;
    t_i_ += cf_.torque_i;
    if (j_) {
      f_j_ -= cf_.force_i;
      t_j_ += cf_.torque_j;
    }
    if (observer_) observer_(ContactSample{t_, g, v_rel, w_rel, cf_});
  }

  ContactLaw law_;
  PairConstants pc_;
  Sphere i_;
  std::optional<Sphere> j_;
  Plane wall_;
  double dt_ = 0.0;
  double t_ = 0.0;
  Vec3 gravity_ = Vec3::Zero();
  ContactState state_;
  ContactForces cf_;
  Vec3 f_i_ = Vec3::Zero(), t_i_ = Vec3::Zero(), f_j_ = Vec3::Zero(), t_j_ = Vec3::Zero();
  double gap_ = 0.0;
  double prev_gap_ = 0.0;
  double t_in_ = std::numeric_limits<double>::quiet_NaN();
  double t_out_ = std::numeric_limits<double>::quiet_NaN();
  int contacts_started_ = 0;
  std::function<void(const ContactSample&)> observer_;
};

/// Result of one collision: the bodies after separation plus peak values during contact.
struct ImpactResult {
  bool completed = false;  ///< contact began and ended within the step budget
  double contact_time = 0.0;
  double f_max = 0.0;      ///< peak applied normal force
  double delta_max = 0.0;  ///< peak overlap
  Sphere i, j;             ///< bodies after separation (j meaningless for a plane)
};

/// Steps until the bodies have touched and separated again (or max_steps).
inline ImpactResult run_impact(TwoBody& sim, long max_steps = 10'000'000) {
  ImpactResult r;
  bool touched = false;
  for (long s = 0; s < max_steps; ++s) {
    sim.step();
    if (sim.in_contact()) {
      touched = true;
      r.f_max = std::max(r.f_max, sim.forces().fn);
      r.delta_max = std::max(r.delta_max, -sim.gap());
    } else if (touched) {
      r.completed = true;
      break;
    }
  }
  r.contact_time = sim.exit_time() - sim.entry_time();
  r.i = sim.i();
  if (sim.has_j()) r.j = sim.j();
  return r;
}

}  // namespace fl::dem::testing
