// flowlayer DEM — contact laws: Hertz–Mindlin (no slip) with tangential history, and rolling
// resistance (dem/rolling.hpp: models C and A of Ai et al. 2011, LIGGGHTS' epsd2 and epsd3).
//
// Reference: van Benten, Padding, Schott, "Modelling free-flowing sodium borohydride in the
// dense flow regime using DEM", eqs. 1–13. SI units.
//
// Sign conventions: n is the unit normal pointing from j to i; delta > 0 is the overlap;
// v_rel is the velocity of i relative to j at the contact point; the returned force acts on i
// (j receives its negative). Evaluation order, written once in hertz_mindlin(): normal
// (elastic + damping) -> cohesion (SJKR, dem/cohesion.hpp, where the pair's cohesion energy
// density k > 0) -> tangential (spring + damping, Coulomb cap) -> rolling.
//
// Choices the paper leaves open are explicit options of ContactLaw (defaults in brackets):
//  * attractive_normal [true]: the damped normal force F_n = F_n^k + F_n^d (eq. 1) may turn
//    negative at the end of an impact, as eq. 1 is written (and LIGGGHTS' default,
//    limitForce off). Only then does eq. 7 give the rebound restitution e (within 0.2 %,
//    tests/dem/test_contact_normal.cpp); clamping F_n at 0 raises it (e = 0.5 -> 0.55). With
//    the clamp, use restitution_mapping = Thornton2013 to recover e.
//  * tangential_damping [true]: eq. 6 is applied while sticking; never while sliding.
//  * history_keep_magnitude [true]: the tangential spring is rotated into the current
//    tangent plane keeping its length (LIGGGHTS only projects, which shrinks it).
//  * The Coulomb cap uses mu_s * max(F_n, 0), F_n the total (elastic + damped) normal force;
//    on sliding the history is truncated to mu_s F_n / k_t (eq. 5). While sticking, if the
//    spring plus damping force exceeds the cap, the applied force is scaled onto the cap
//    (the history is kept): |F_t| <= mu_s F_n always holds.
//  * Cohesion (F = k A, attractive, while delta > 0) is added to the applied normal force only:
//    the Coulomb cap and the rolling limit use the repulsive F_n without it, as LIGGGHTS'
//    cohesion sjkr with its default tangential_reduce = off.
//  * rolling_stiffness [Paper]: k_r = lambda_r k_n mu_r^2 R_r^2 with the tangent stiffness
//    k_n of eq. 8 (Paper); LIGGGHTS' epsd uses the secant 4/3 E* sqrt(R* delta) (Secant);
//    LIGGGHTS' epsd2 uses k_r = k_t R_r^2 (Epsd2, no damping). Model C only: the models
//    epsd2 and epsd3 have their own stiffness (dem/rolling.hpp).
//  * Rolling C: theta_r is integrated from the relative angular velocity omega_i - omega_j
//    (for walls omega_i - Omega_wall) with the torsional part removed; the spring torque is
//    kept in the tangent plane; at the limit mu_r R_r F_n the damping is switched off (Ai's
//    f = 0). I_r = [1/(I_i + m_i r_i^2) + 1/(I_j + m_j r_j^2)]^-1 (Ai 2011), R_r = R*.
#pragma once

#include "dem/cohesion.hpp"
#include "dem/rolling.hpp"
#include "dem/vec.hpp"

#include <cmath>
#include <stdexcept>

namespace fl::dem {

enum class RestitutionMapping {
  LogFormula,    ///< beta = -ln e / sqrt(ln^2 e + pi^2), paper eq. 7
  Thornton2013,  ///< Thornton, Cummins & Cleary (2013) fit for Hertz without attraction
};

/// Critical damping ratio beta of eq. 7 (positive for e < 1, zero for e = 1).
inline double beta_from_restitution(double e, RestitutionMapping mapping = RestitutionMapping::LogFormula) {
  if (!(e > 0.0 && e <= 1.0)) throw std::invalid_argument("coefficient of restitution e must be in (0, 1]");
  if (e >= 1.0) return 0.0;
  if (mapping == RestitutionMapping::LogFormula) {
    const double l = std::log(e);
    return -l / std::sqrt(l * l + M_PI * M_PI);
  }
  // Thornton et al. (2013), as used in yade's Chung–Ooi scripts (yade merge request 919).
  // The fit gives the damping ratio for c_n = 2 beta sqrt(m* k_n) with the tangent stiffness;
  // our damping carries the extra sqrt(5/6), so divide it out.
  // The fit does not reach beta = 0 at e = 1; above e = 0.93 eq. 7 is within 0.25 % of the
  // target without attraction, so use it there.
  if (e > 0.93) return beta_from_restitution(e, RestitutionMapping::LogFormula);
  static constexpr double h[10] = {-6.918798, -16.41105, 146.8049,  -796.4559, 2928.711,
                                   -7206.864, 11494.29,  -11342.18, 6276.757,  -1489.915};
  double poly = h[9];
  for (int k = 8; k >= 0; --k) poly = h[k] + e * poly;
  const double alpha = e * poly;
  const double b = std::sqrt(1.0 / (1.0 - (1.0 + e) * (1.0 + e) * std::exp(alpha)) - 1.0);
  return b / std::sqrt(5.0 / 6.0);
}

/// Options of the contact model: see the header comment for what each one decides.
struct ContactLaw {
  bool attractive_normal = true;
  bool tangential_damping = true;
  bool history_keep_magnitude = true;
  RollingModel rolling = RollingModel::C;
  RollingStiffness rolling_stiffness = RollingStiffness::Paper;
  double lambda_r = 3.0;  ///< rolling stiffness coefficient (eq. 13), paper default 3
  double eta_r = 0.3;     ///< rolling viscous damping ratio (eq. 12), paper default 0.3
  RestitutionMapping restitution_mapping = RestitutionMapping::LogFormula;
  /// Throws std::invalid_argument naming the field and value if impossible.
  void validate() const;
};

/// Constants of a material pair, computed once (see make_pair_constants).
struct PairConstants {
  double E_star = 0.0;  ///< 1/E* = (1-nu_i^2)/E_i + (1-nu_j^2)/E_j
  double G_star = 0.0;  ///< 1/G* = 2(2-nu_i)(1+nu_i)/E_i + 2(2-nu_j)(1+nu_j)/E_j
  double beta = 0.0;    ///< eq. 7 (or the chosen mapping)
  double mu_s = 0.0;
  double mu_r = 0.0;
  double cohesion = 0.0;  ///< SJKR cohesion energy density k [J/m^3] (0 = none)
};

inline PairConstants make_pair_constants(double E_i, double nu_i, double E_j, double nu_j, double restitution,
                                         double mu_s, double mu_r,
                                         RestitutionMapping mapping = RestitutionMapping::LogFormula,
                                         double cohesion = 0.0) {
  PairConstants c;
  c.E_star = 1.0 / ((1.0 - nu_i * nu_i) / E_i + (1.0 - nu_j * nu_j) / E_j);
  c.G_star = 1.0 / (2.0 * (2.0 - nu_i) * (1.0 + nu_i) / E_i + 2.0 * (2.0 - nu_j) * (1.0 + nu_j) / E_j);
  c.beta = beta_from_restitution(restitution, mapping);
  c.mu_s = mu_s;
  c.mu_r = mu_r;
  c.cohesion = cohesion;
  return c;
}

/// Per-contact geometry and effective properties.
struct ContactGeometry {
  Vec3 n;               ///< unit normal, from j to i
  double delta = 0.0;   ///< overlap > 0
  double R_star = 0.0;  ///< R_i R_j/(R_i+R_j); R_i for walls
  double m_star = 0.0;  ///< m_i m_j/(m_i+m_j); m_i for walls
  double I_r = 0.0;     ///< rolling inertia (see header); I_i + m_i R_i^2 for walls
  double arm_i = 0.0;   ///< lever arm from centre i to the contact point (R_i - delta/2)
  double arm_j = 0.0;   ///< lever arm from centre j (R_j - delta/2); 0 for walls
};

/// History carried with a contact for its lifetime (dropped when it ends).
struct ContactState {
  Vec3 shear = Vec3::Zero();        ///< tangential spring displacement delta_t [m]
  Vec3 roll_torque = Vec3::Zero();  ///< rolling spring torque M_r^k [N m] (model C)
  /// No history to carry (every component exactly zero: a contact that has not started).
  [[nodiscard]] bool empty() const { return shear.isZero(0.0) && roll_torque.isZero(0.0); }
};

struct ContactForces {
  Vec3 force_i = Vec3::Zero();   ///< total force on i (j gets -force_i)
  Vec3 torque_i = Vec3::Zero();  ///< torque on i about its centre
  Vec3 torque_j = Vec3::Zero();  ///< torque on j about its centre (unused for walls)
  double fn = 0.0;               ///< normal force applied along n (after clamping, with cohesion)
  double k_n = 0.0;              ///< tangent normal stiffness of eq. 8 at this overlap [N/m]
  double ft = 0.0;               ///< tangential force magnitude applied
  bool sliding = false;
};

/// The rolling torque on i (j gets its negative) of the law's model (dem/rolling.hpp), for the
/// repulsive normal force fn_pos; `spring` is the contact's rolling history (spring models).
inline Vec3 rolling_torque(const ContactLaw& law, const PairConstants& pc, const ContactGeometry& g,
                           const EpsdInput& stiffness, double fn_pos, const Vec3& omega_rel, double dt, Vec3& spring) {
  const Vec3& n = g.n;
  const Vec3 w_r = omega_rel - omega_rel.dot(n) * n;
  const double m_max = pc.mu_r * g.R_star * fn_pos;
  if (law.rolling == RollingModel::A) return rolling_torque_cdt(m_max, w_r);
  const double k_r = epsd_stiffness(law.rolling, law.rolling_stiffness, stiffness);
  return rolling_torque_epsd(k_r, m_max, epsd_damped(law.rolling, law.rolling_stiffness), law.eta_r, g.I_r, n, w_r, dt,
                             spring);
}

/// Hertz–Mindlin (no slip) with rolling resistance: eqs. 1–13, and SJKR cohesion where
/// pc.cohesion > 0. Pure function of its inputs
/// except for `state`, the contact's own history, which it updates.
/// v_rel: velocity of i relative to j at the contact point; omega_rel: omega_i - omega_j.
inline ContactForces hertz_mindlin(const ContactLaw& law, const PairConstants& pc, const ContactGeometry& g,
                                   const Vec3& v_rel, const Vec3& omega_rel, double dt, ContactState& state) {
  constexpr double two_sqrt_5_6 = 1.8257418583505538;  // 2 sqrt(5/6)
  ContactForces out;
  const Vec3& n = g.n;
  const double sqrt_Rd = std::sqrt(g.R_star * g.delta);

  // Normal: eq. 2 (elastic), eq. 8 (tangent stiffness), eq. 3 (damping).
  const double k_n = 2.0 * pc.E_star * sqrt_Rd;
  const double fn_elastic = (4.0 / 3.0) * pc.E_star * sqrt_Rd * g.delta;
  const double v_n = v_rel.dot(n);
  double fn = fn_elastic - two_sqrt_5_6 * pc.beta * std::sqrt(k_n * g.m_star) * v_n;
  if (!law.attractive_normal && fn < 0.0) fn = 0.0;
  out.k_n = k_n;
  const double fn_pos = fn > 0.0 ? fn : 0.0;  // the friction and rolling limits' normal force

  // Cohesion (SJKR): attractive, on the normal force applied only.
  if (pc.cohesion > 0.0) fn -= sjkr_force(pc.cohesion, g.delta, g.arm_i, g.arm_j);
  out.fn = fn;

  // Tangential: eq. 9 (stiffness), eq. 5 (spring with Coulomb cap), eq. 6 (damping).
  const double k_t = 8.0 * pc.G_star * sqrt_Rd;
  const Vec3 v_t = v_rel - v_n * n;
  Vec3 shear = state.shear;
  const double s_old2 = shear.squaredNorm();
  if (s_old2 > 0.0) {
    shear -= shear.dot(n) * n;  // keep the spring in the current tangent plane
    if (law.history_keep_magnitude) {
      const double s_new2 = shear.squaredNorm();
      if (s_new2 > 0.0) shear *= std::sqrt(s_old2 / s_new2);
    }
  }
  shear += v_t * dt;
  Vec3 f_t = -k_t * shear;
  // The cap tests compare squares, so the square roots are taken only where a force is scaled
  // (a sqrt before an unpredictable branch would sit on the critical path).
  const double f_cap = pc.mu_s * fn_pos;
  const double f_cap2 = f_cap * f_cap;
  const double f_spring2 = f_t.squaredNorm();
  if (f_spring2 > f_cap2) {
    // Sliding: force on the cap, history truncated to the cap, no damping.
    f_t *= f_cap / std::sqrt(f_spring2);
    shear = -f_t / k_t;
    out.sliding = true;
  } else if (law.tangential_damping) {
    f_t -= two_sqrt_5_6 * pc.beta * std::sqrt(k_t * g.m_star) * v_t;
    const double f_tot2 = f_t.squaredNorm();
    if (f_tot2 > f_cap2) f_t *= f_cap / std::sqrt(f_tot2);
  }
  state.shear = shear;
  out.ft = f_t.norm();
  out.force_i = fn * n + f_t;
  // Contact point from i is -arm_i n, from j +arm_j n; force on j is -f_t.
  out.torque_i = (-g.arm_i * n).cross(f_t);
  out.torque_j = (-g.arm_j * n).cross(f_t);

  // Rolling resistance (dem/rolling.hpp).
  if (law.rolling != RollingModel::None && pc.mu_r > 0.0) {
    const Vec3 m_r =
        rolling_torque(law, pc, g, EpsdInput{law.lambda_r, pc.mu_r, g.R_star, pc.E_star, sqrt_Rd, k_n, k_t}, fn_pos,
                       omega_rel, dt, state.roll_torque);
    out.torque_i += m_r;
    out.torque_j -= m_r;
  }
  return out;
}

}  // namespace fl::dem
