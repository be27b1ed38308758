#include "sim/export/law_map.hpp"

#include <boost/math/tools/roots.hpp>

#include <cmath>
#include <cstdint>

namespace fl::sim::exporting {

double restitution_for_beta(double beta) {
  if (beta <= 0.0) return 1.0;
  return std::exp(-M_PI * beta / std::sqrt(1.0 - beta * beta));
}

LiggghtsLaw liggghts_law(const dem::ContactLaw& law) {
  LiggghtsLaw l;
  l.limit_force = !law.attractive_normal;
  l.tangential_damping = law.tangential_damping;
  switch (law.rolling) {
    case dem::RollingModel::None:
      break;
    case dem::RollingModel::A:
      l.rolling = "cdt";
      break;
    case dem::RollingModel::Epsd2:
      l.rolling = "epsd2";
      break;
    case dem::RollingModel::Epsd3:
      l.rolling = "epsd3";
      l.roll_stiffness = law.lambda_r;
      l.roll_viscous = law.eta_r;
      break;
    case dem::RollingModel::C:
      if (law.rolling_stiffness == dem::RollingStiffness::Epsd2) {
        l.rolling = "epsd2";
      } else {
        l.rolling = "epsd3";
        l.roll_stiffness = law.rolling_stiffness == dem::RollingStiffness::Paper ? 1.5 * law.lambda_r : law.lambda_r;
        l.roll_viscous = law.eta_r;
      }
      break;
  }
  return l;
}

double tsuji_alpha(double e) {
  return 1.2728 - 4.2783 * e + 11.087 * e * e - 22.348 * std::pow(e, 3) + 27.467 * std::pow(e, 4) -
         18.022 * std::pow(e, 5) + 4.8218 * std::pow(e, 6);
}

namespace {

/// The e in [0, 1] with tsuji_alpha(e) = alpha (alpha is decreasing there).
double tsuji_inverse(double alpha, bool& clamped) {
  clamped = alpha >= tsuji_alpha(0.0);
  if (clamped) return 0.0;
  if (alpha <= 0.0) return 1.0;
  std::uintmax_t iterations = 200;
  const auto r = boost::math::tools::toms748_solve([&](double e) { return tsuji_alpha(e) - alpha; }, 0.0, 1.0,
                                                   boost::math::tools::eps_tolerance<double>(50), iterations);
  return 0.5 * (r.first + r.second);
}

double mass_mean_diameter(const dem::Psd& psd) {
  double w = 0.0, wd = 0.0;
  for (const auto& c : psd.classes) {
    w += c.mass_fraction;
    wd += c.mass_fraction * c.scale * psd.base_diameter;
  }
  return wd / w;
}

}  // namespace

RepresentativeContact representative_contact(const dem::Psd& psd, double density, double E_star, double g, bool wall) {
  const double d = mass_mean_diameter(psd), r = 0.5 * d;
  const double m = density * M_PI * d * d * d / 6.0, I = 0.4 * m * r * r;
  RepresentativeContact c;
  c.R_star = wall ? r : 0.5 * r;
  c.m_star = wall ? m : 0.5 * m;
  c.I_r = wall ? I + m * r * r : 0.5 * (I + m * r * r);
  // 4/3 E* sqrt(R*) delta^1.5 = m g
  c.delta = std::pow(3.0 * m * g / (4.0 * E_star * std::sqrt(c.R_star)), 2.0 / 3.0);
  return c;
}

LammpsPair lammps_pair(const dem::ContactLaw& law, const dem::Material& a, const dem::Material& b,
                       const dem::Interaction& inter, const RepresentativeContact& rc) {
  const dem::PairConstants pc =
      dem::make_pair_constants(a.youngs_modulus(), a.poisson, b.youngs_modulus(), b.poisson, inter.restitution,
                               inter.mu_s, inter.mu_r, law.restitution_mapping);
  LammpsPair p;
  p.E = 2.0 * pc.E_star;
  p.nu = 0.0;
  p.tsuji_e = tsuji_inverse(std::sqrt(5.0) * pc.beta, p.tsuji_clamped);
  p.kt = 8.0 * pc.G_star;
  p.xgamma_t = law.tangential_damping ? std::sqrt(4.0 * pc.G_star / pc.E_star) : 0.0;
  p.mu_s = inter.mu_s;
  if (law.rolling == dem::RollingModel::None || inter.mu_r <= 0.0) return p;
  const double a_c = std::sqrt(rc.R_star * rc.delta);
  const double k_n = 2.0 * pc.E_star * a_c, k_t = 8.0 * pc.G_star * a_c;
  const double mu2R2 = inter.mu_r * inter.mu_r * rc.R_star * rc.R_star;
  double k_r = k_t * rc.R_star * rc.R_star;  // epsd2 (and model A's stiff stand-in)
  bool damped = false;
  if (law.rolling == dem::RollingModel::Epsd3 ||
      (law.rolling == dem::RollingModel::C && law.rolling_stiffness == dem::RollingStiffness::Secant)) {
    k_r = law.lambda_r * (2.0 / 3.0) * k_n * mu2R2;
    damped = true;
  } else if (law.rolling == dem::RollingModel::C && law.rolling_stiffness == dem::RollingStiffness::Paper) {
    k_r = law.lambda_r * k_n * mu2R2;
    damped = true;
  }
  const double R2 = rc.R_star * rc.R_star;
  p.k_roll = k_r / R2;
  p.gamma_roll = damped ? 2.0 * law.eta_r * std::sqrt(rc.I_r * k_r) / R2 : 0.0;
  p.mu_roll = inter.mu_r;
  return p;
}

}  // namespace fl::sim::exporting
