#include "analysis/regimes.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace fl::analysis {

namespace {
std::string num(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}
[[noreturn]] void bad(const char* what, double v, const char* rule) {
  throw std::invalid_argument(std::string(what) + " " + rule + " (value " + num(v) + ")");
}
}  // namespace

std::string_view to_string(Regime r) {
  switch (r) {
    case Regime::QuasiStatic:
      return "quasi-static";
    case Regime::Dense:
      return "dense";
    case Regime::Gaseous:
      return "gaseous";
    case Regime::Undefined:
      break;
  }
  return "undefined";
}

void InertialBounds::validate() const {
  if (!(std::isfinite(quasi_static_below) && quasi_static_below > 0.0)) {
    bad("quasi-static bound", quasi_static_below, "must be finite and > 0");
  }
  if (!(std::isfinite(gaseous_above) && gaseous_above >= quasi_static_below)) {
    bad("gaseous bound", gaseous_above, "must be finite and >= the quasi-static bound");
  }
}

Regime classify_inertial(double inertial, const InertialBounds& bounds) {
  if (!std::isfinite(inertial) || inertial < 0.0) return Regime::Undefined;
  if (inertial < bounds.quasi_static_below) return Regime::QuasiStatic;
  if (inertial > bounds.gaseous_above) return Regime::Gaseous;
  return Regime::Dense;
}

double inertial_number(double v_mean, double d_mean, double h, double theta, double gravity) {
  const double c = std::abs(std::cos(theta));
  if (!(v_mean >= 0.0 && d_mean > 0.0 && h > 0.0 && gravity > 0.0 && c > 0.0)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return 2.5 * v_mean * d_mean / (h * std::sqrt(gravity * h * c));
}

double froude(double omega, double drum_diameter, double gravity) {
  return std::sqrt(omega * omega * drum_diameter / (2.0 * gravity));
}

double froude_mellmann(double omega, double drum_diameter, double gravity) {
  return omega * omega * drum_diameter / (2.0 * gravity);
}

double critical_froude(double d_v, double sphericity, double drum_diameter) {
  return 2.0 * d_v * sphericity / drum_diameter;
}

double critical_omega(double d_v, double sphericity, double drum_diameter, double gravity) {
  return std::sqrt(8.0 * gravity / (drum_diameter * drum_diameter * drum_diameter)) * d_v * sphericity;
}

std::string_view to_string(DrumRegime r) {
  switch (r) {
    case DrumRegime::Slipping:
      return "slipping";
    case DrumRegime::Slumping:
      return "slumping";
    case DrumRegime::Rolling:
      return "rolling";
    case DrumRegime::Cascading:
      return "cascading";
    case DrumRegime::Cataracting:
      return "cataracting";
    case DrumRegime::Centrifuging:
      return "centrifuging";
  }
  return "?";
}

std::string_view to_string(DrumTransition t) {
  switch (t) {
    case DrumTransition::Rolling:
      return "rolling";
    case DrumTransition::Transitional:
      return "transitional";
    case DrumTransition::Cascading:
      return "cascading";
    case DrumTransition::Centrifuging:
      return "centrifuging";
  }
  return "?";
}

const std::vector<MellmannRange>& mellmann_ranges() {
  static const std::vector<MellmannRange> ranges = {
      {DrumRegime::Slipping, 0.0, 1e-4},    {DrumRegime::Slumping, 1e-5, 1e-3},
      {DrumRegime::Rolling, 1e-4, 1e-2},    {DrumRegime::Cascading, 1e-3, 1e-1},
      {DrumRegime::Cataracting, 1e-1, 1.0}, {DrumRegime::Centrifuging, 1.0, std::numeric_limits<double>::infinity()},
  };
  return ranges;
}

std::vector<DrumRegime> mellmann_candidates(double fr_mellmann) {
  std::vector<DrumRegime> out;
  for (const auto& r : mellmann_ranges()) {
    if (fr_mellmann >= r.lower && fr_mellmann < r.upper) out.push_back(r.regime);
  }
  return out;
}

DrumRegime mellmann_regime(double fr, bool fill_below_0_1) {
  if (fr >= 1.0) return DrumRegime::Centrifuging;
  if (fr >= 0.1) return DrumRegime::Cataracting;
  if (fill_below_0_1 && fr < 1e-4) return DrumRegime::Slipping;
  if (fr < 1e-5) return DrumRegime::Slipping;
  if (fr < std::pow(10.0, -3.5)) return DrumRegime::Slumping;
  if (fr < std::pow(10.0, -2.5)) return DrumRegime::Rolling;
  return DrumRegime::Cascading;
}

void DrumInput::validate() const {
  if (!(std::isfinite(diameter) && diameter > 0.0)) bad("drum diameter", diameter, "must be finite and > 0");
  if (!(std::isfinite(d_v) && d_v > 0.0)) bad("particle diameter d_v", d_v, "must be finite and > 0");
  if (!(d_v < diameter)) bad("particle diameter d_v", d_v, "must be smaller than the drum diameter");
  if (!(std::isfinite(sphericity) && sphericity > 0.0 && sphericity <= 1.0)) {
    bad("sphericity", sphericity, "must lie in (0, 1]");
  }
  if (!(std::isfinite(gravity) && gravity > 0.0)) bad("gravity", gravity, "must be finite and > 0");
  if (!(std::isfinite(band_lo) && band_lo > 0.0 && band_lo <= 1.0)) {
    bad("transitional band lower factor", band_lo, "must lie in (0, 1]");
  }
  if (!(std::isfinite(band_hi) && band_hi >= 1.0)) bad("transitional band upper factor", band_hi, "must be >= 1");
}

DrumClassification classify_drum(double omega, const DrumInput& in) {
  in.validate();
  if (!(std::isfinite(omega) && omega > 0.0)) bad("rotating speed omega [rad/s]", omega, "must be finite and > 0");
  DrumClassification c;
  c.omega = omega;
  c.rpm = rad_s_to_rpm(omega);
  c.froude = froude(omega, in.diameter, in.gravity);
  c.froude_mellmann = froude_mellmann(omega, in.diameter, in.gravity);
  c.froude_c = critical_froude(in.d_v, in.sphericity, in.diameter);
  c.froude_c_mellmann = c.froude_c * c.froude_c;
  c.omega_c = critical_omega(in.d_v, in.sphericity, in.diameter, in.gravity);
  c.rpm_c = rad_s_to_rpm(c.omega_c);
  c.band_lo = in.band_lo * c.omega_c;
  c.band_hi = in.band_hi * c.omega_c;
  if (c.froude_mellmann >= 1.0) {
    c.transition = DrumTransition::Centrifuging;
  } else if (omega < c.band_lo) {
    c.transition = DrumTransition::Rolling;
  } else if (omega > c.band_hi) {
    c.transition = DrumTransition::Cascading;
  } else {
    c.transition = DrumTransition::Transitional;
  }
  c.mellmann = mellmann_regime(c.froude_mellmann, in.fill_below_0_1);
  c.mellmann_candidates = mellmann_candidates(c.froude_mellmann);
  return c;
}

}  // namespace fl::analysis
