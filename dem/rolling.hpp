// flowlayer DEM — rolling resistance: the torque a contact's rolling model adds to the
// Hertz–Mindlin forces (dem/contact.hpp evaluates it last). Setup key `[contact] rolling_model`:
//
//  "C"      Ai et al. (2011), "Assessment of rolling resistance models in discrete element
//           simulations", Powder Technology 206, model C (elastic–plastic spring–dashpot, EPSD;
//           eqs. 10–13 of the paper the engine follows): the spring torque M^k is integrated,
//           dM^k = -k_r w_r dt, and limited to mu_r R* F_n; the viscous torque -c_r w_r,
//           c_r = 2 eta_r sqrt(I_r k_r), is off at the limit (Ai's f = 0). k_r as chosen by
//           `rolling_stiffness` (epsd_stiffness below): lambda_r k_n mu_r^2 R*^2 by default.
//  "A"      Ai et al. (2011) model A, constant directional torque (LIGGGHTS `rolling_friction
//           cdt`): M = -mu_r R* F_n w_r/|w_r|. The direction is undefined only at w_r = 0
//           exactly, where the torque is zero; there is no threshold (as LIGGGHTS' cdt, which
//           applies the torque whenever |w_r| > 0), so a contact at rest sees the full torque
//           flip sign from step to step: model A oscillates about w_r = 0 in static piles
//           (as Ai et al. 2011 found; they recommend model C for them).
//  "epsd2"  LIGGGHTS `rolling_friction epsd2` (LIGGGHTS documentation "gran rolling_friction
//           epsd2 model", after Iwashita & Oda): the EPSD spring with k_r = k_t R*^2 (k_t the
//           tangential stiffness 8 G* sqrt(R* delta)), limited to mu_r R* F_n, no viscous torque.
//  "epsd3"  LIGGGHTS `rolling_friction epsd3` (LIGGGHTS documentation "gran rolling_friction
//           epsd3 model"): the EPSD spring with k_r = lambda_r k_n^H mu_r^2 R*^2, k_n^H =
//           4/3 E* sqrt(R* delta) the stiffness LIGGGHTS' Hertz model reports (F_n = k_n^H
//           delta), lambda_r its `coeffRollStiffness`; the viscous torque 2 eta_r sqrt(I_r k_r)
//           w_r (eta_r its `coeffRollVisc`) while below the limit, none at it.
//
// For every model w_r is the relative angular velocity with its torsional part (along n)
// removed, F_n the repulsive normal force (elastic + damping, without cohesion), R* the
// effective radius (R_i for walls) and I_r = [1/(I_i + m_i R_i^2) + 1/(I_j + m_j R_j^2)]^-1.
// `rolling_stiffness` applies to model C only. "epsd2" gives the torques of model C with
// rolling_stiffness = "epsd2", and "epsd3" those of model C with "secant", bit for bit.
#pragma once

#include "dem/vec.hpp"

#include <cmath>

namespace fl::dem {

enum class RollingModel { None, A, C, Epsd2, Epsd3 };
enum class RollingStiffness { Paper, Secant, Epsd2 };

/// What the EPSD stiffness of a contact depends on.
struct EpsdInput {
  double lambda_r = 0.0;
  double mu_r = 0.0;
  double R_star = 0.0;
  double E_star = 0.0;
  double sqrt_Rd = 0.0;  ///< sqrt(R* delta)
  double k_n = 0.0;      ///< tangent normal stiffness 2 E* sqrt(R* delta) (eq. 8)
  double k_t = 0.0;      ///< tangential stiffness 8 G* sqrt(R* delta) (eq. 9)
};

/// Rolling stiffness k_r [N m/rad] of the spring models (C with its stiffness option, epsd2, epsd3).
inline double epsd_stiffness(RollingModel model, RollingStiffness option, const EpsdInput& c) {
  if (model == RollingModel::Epsd2) option = RollingStiffness::Epsd2;
  if (model == RollingModel::Epsd3) option = RollingStiffness::Secant;
  switch (option) {
    case RollingStiffness::Paper:
      return c.lambda_r * c.k_n * c.mu_r * c.mu_r * c.R_star * c.R_star;
    case RollingStiffness::Secant:
      return c.lambda_r * (4.0 / 3.0) * c.E_star * c.sqrt_Rd * c.mu_r * c.mu_r * c.R_star * c.R_star;
    case RollingStiffness::Epsd2:
      return c.k_t * c.R_star * c.R_star;
  }
  return 0.0;
}

/// Whether the spring model has the viscous torque below the limit (epsd2 and C with the epsd2
/// stiffness have none).
inline bool epsd_damped(RollingModel model, RollingStiffness option) {
  if (model == RollingModel::Epsd2) return false;
  if (model == RollingModel::Epsd3) return true;
  return option != RollingStiffness::Epsd2;
}

/// Model A: -m_max w_r/|w_r|, zero where w_r = 0 (see the header).
inline Vec3 rolling_torque_cdt(double m_max, const Vec3& w_r) {
  const double w = w_r.norm();
  if (w > 0.0) return -(m_max / w) * w_r;
  return Vec3::Zero();
}

/// The EPSD spring-dashpot: the spring torque `spring` (the contact's history) is kept in the
/// tangent plane of n, advanced by -k_r w_r dt and limited to m_max; the returned torque adds
/// -2 eta_r sqrt(I_r k_r) w_r below the limit when `damped`.
inline Vec3 rolling_torque_epsd(double k_r, double m_max, bool damped, double eta_r, double I_r, const Vec3& n,
                                const Vec3& w_r, double dt, Vec3& spring) {
  Vec3 m_k = spring;
  m_k -= m_k.dot(n) * n;
  m_k -= k_r * dt * w_r;  // eq. 11, incremental: dM = -k_r dtheta_r
  Vec3 m_r;
  const double mk2 = m_k.squaredNorm();
  if (mk2 > m_max * m_max) {
    m_k *= m_max / std::sqrt(mk2);
    m_r = m_k;  // at the limit: no damping (f = 0)
  } else {
    m_r = m_k;
    if (damped) m_r -= 2.0 * eta_r * std::sqrt(I_r * k_r) * w_r;  // eq. 12
  }
  spring = m_k;
  return m_r;
}

}  // namespace fl::dem
