#include "dem/material.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fl::dem {

namespace {
[[noreturn]] void bad(const std::string& what, const std::string& field, double value, const char* need) {
  throw std::invalid_argument(what + ": " + field + " = " + std::to_string(value) + " is impossible (" + need + ")");
}
}  // namespace

void Material::validate() const {
  const std::string what = "material '" + name + "'";
  if (!(std::isfinite(density) && density > 0.0)) bad(what, "density", density, "need rho > 0 kg/m^3");
  if (!(std::isfinite(shear_modulus) && shear_modulus > 0.0))
    bad(what, "shear_modulus", shear_modulus, "need G > 0 Pa");
  if (!(std::isfinite(poisson) && poisson > -1.0 && poisson < 0.5)) bad(what, "poisson", poisson, "need -1 < nu < 0.5");
}

void Interaction::validate(const std::string& pair_name) const {
  const std::string what = "interaction " + pair_name;
  if (!(std::isfinite(restitution) && restitution > 0.0 && restitution <= 1.0))
    bad(what, "restitution", restitution, "need 0 < e <= 1");
  if (!(std::isfinite(mu_s) && mu_s >= 0.0)) bad(what, "mu_s", mu_s, "need mu_s >= 0");
  if (!(std::isfinite(mu_r) && mu_r >= 0.0)) bad(what, "mu_r", mu_r, "need mu_r >= 0");
  if (!(std::isfinite(cohesion_energy_density) && cohesion_energy_density >= 0.0))
    bad(what, "cohesion_energy_density", cohesion_energy_density, "need k >= 0 J/m^3");
}

void InteractionTable::resize(std::size_t n_materials) {
  n_ = n_materials;
  table_.assign(n_ * n_, Interaction{});
}

bool InteractionTable::any_cohesion() const {
  return std::any_of(table_.begin(), table_.end(),
                     [](const Interaction& i) { return i.cohesion_energy_density > 0.0; });
}

void InteractionTable::set(std::size_t a, std::size_t b, const Interaction& i) {
  if (a >= n_ || b >= n_) throw std::out_of_range("InteractionTable::set: material index out of range");
  table_[a * n_ + b] = i;
  table_[b * n_ + a] = i;
}

}  // namespace fl::dem
