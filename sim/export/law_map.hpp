// flowlayer export — flowlayer's contact law (dem::ContactLaw) restated in the terms of the
// two engines: which LIGGGHTS 3.8 models and coefficients give the same law or the closest
// one, and the per-pair coefficients of LAMMPS' pair_style granular (hertz/material, damping
// tsuji, tangential mindlin, rolling sds) that reproduce our normal and tangential law.
// doc/export.md derives every mapping.
#pragma once

#include "dem/contact.hpp"
#include "dem/factory.hpp"
#include "dem/material.hpp"

#include <optional>
#include <string>

namespace fl::sim::exporting {

/// The restitution coefficient whose eq. 7 damping ratio is beta (the inverse of eq. 7:
/// e = exp(-pi beta / sqrt(1 - beta^2))); restates a Thornton-mapped e for LIGGGHTS.
[[nodiscard]] double restitution_for_beta(double beta);

struct LiggghtsLaw {
  std::string rolling;          ///< "cdt", "epsd2", "epsd3" or "" (none)
  double roll_stiffness = 0.0;  ///< epsd3's rollingStiffness
  double roll_viscous = 0.0;    ///< epsd3's coefficientRollingViscousDamping
  bool limit_force = false;     ///< limitForce on (flowlayer's attractive_normal = false)
  bool tangential_damping = true;
  bool exact = true;  ///< the rolling model is ours (not only the closest)
};

/// Model C with the paper's tangent stiffness is LIGGGHTS' epsd3 with rollingStiffness =
/// 1.5 lambda_r (its k_n is the secant 4/3 E* sqrt(R* delta), two thirds of eq. 8's); with the
/// secant stiffness epsd3 with lambda_r; with epsd2 stiffness epsd2. Model A is cdt.
[[nodiscard]] LiggghtsLaw liggghts_law(const dem::ContactLaw& law);

/// One type pair of LAMMPS' pair_style granular (or a fix wall/gran/region).
struct LammpsPair {
  double E = 0.0;  ///< hertz/material E with nu = 0: LAMMPS' 4/3 E/(2(1-nu^2)) = 4/3 E*
  double nu = 0.0;
  double tsuji_e = 0.0;        ///< the e whose Tsuji alpha(e) equals sqrt(5) beta (our damping)
  bool tsuji_clamped = false;  ///< sqrt(5) beta exceeds alpha(0) = 1.2728: e = 0, less damping than ours
  double kt = 0.0;             ///< tangential mindlin k_t = 8 G* (times the contact radius a)
  double xgamma_t = 0.0;       ///< tangential damping / normal damping = sqrt(4 G*/E*)
  double mu_s = 0.0;
  double k_roll = 0.0;  ///< rolling sds spring [N/m] at the representative contact (0: no rolling)
  double gamma_roll = 0.0;
  double mu_roll = 0.0;
};

/// Tsuji's alpha(e) as LAMMPS computes it from the restitution it is given.
[[nodiscard]] double tsuji_alpha(double e);

/// The representative contact of the approximate rolling spring: two spheres of the PSD's
/// mass-mean diameter d (one and a wall when `wall`), pressed by one particle's weight.
struct RepresentativeContact {
  double R_star = 0.0, m_star = 0.0, I_r = 0.0, delta = 0.0;
};
[[nodiscard]] RepresentativeContact representative_contact(const dem::Psd& psd, double density, double E_star, double g,
                                                           bool wall);

/// The LAMMPS coefficients of materials a (particle) and b under `inter` and `law`.
[[nodiscard]] LammpsPair lammps_pair(const dem::ContactLaw& law, const dem::Material& a, const dem::Material& b,
                                     const dem::Interaction& inter, const RepresentativeContact& rc);

}  // namespace fl::sim::exporting
