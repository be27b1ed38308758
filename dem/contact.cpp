#include "dem/contact.hpp"

#include <stdexcept>
#include <string>

namespace fl::dem {

void ContactLaw::validate() const {
  if (!(std::isfinite(lambda_r) && lambda_r > 0.0))
    throw std::invalid_argument("contact law: lambda_r = " + std::to_string(lambda_r) + " is impossible (need > 0)");
  if (!(std::isfinite(eta_r) && eta_r >= 0.0))
    throw std::invalid_argument("contact law: eta_r = " + std::to_string(eta_r) + " is impossible (need >= 0)");
}

}  // namespace fl::dem
