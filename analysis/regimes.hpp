// flowlayer — flow-regime numbers: the inertial number of a free-surface flowing layer (paper
// eq. 14) with its quasi-static / dense / gaseous bands, and the rotating-drum Froude numbers
// (eq. 15), critical Froude number and speed (eqs. 17-18, Santos et al.) and Mellmann's
// regime ranges. SI units (m, s, rad/s); rpm only in the helpers that say so.
// Conventions and the choices the paper leaves open: doc/analysis.md.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace fl::analysis {

// ---------------------------------------------------------------------------------------------
// Inertial number (eq. 14) and its regime bands
// ---------------------------------------------------------------------------------------------

/// Flow regime of a flowing layer from its inertial number I.
enum class Regime { QuasiStatic, Dense, Gaseous, Undefined };

/// "quasi-static", "dense", "gaseous", "undefined" (the spellings used in CSV output).
std::string_view to_string(Regime r);

/// Regime bands: quasi-static I < quasi_static_below, gaseous I > gaseous_above, dense in
/// between (both bounds inclusive for dense). Defaults: GDR MiDi / paper §5.1 (1e-3, 0.3).
struct InertialBounds {
  double quasi_static_below = 1e-3;
  double gaseous_above = 0.3;
  /// Throws std::invalid_argument naming the value unless 0 < quasi_static_below <= gaseous_above.
  void validate() const;
};

/// Classify I (finite, >= 0) into a regime; a non-finite or negative I gives Regime::Undefined.
Regime classify_inertial(double inertial, const InertialBounds& bounds = {});

/// Eq. 14: I = 5/2 * V d / (h sqrt(g h |cos theta|)). |cos theta| because theta is the signed
/// atan2 flow angle (negative for a downward flow; cos is even, and |.| also covers flows
/// directed along the negative in-plane axis). Returns NaN unless V >= 0, d > 0, h > 0, g > 0
/// and |cos theta| > 0; callers turn that into an explicit "undefined" result.
double inertial_number(double v_mean, double d_mean, double h, double theta, double gravity = 9.81);

// ---------------------------------------------------------------------------------------------
// Rotating drum: Froude numbers, critical speed, regimes
// ---------------------------------------------------------------------------------------------

/// rpm -> rad/s and back.
constexpr double rpm_to_rad_s(double rpm) { return rpm * 2.0 * 3.14159265358979323846 / 60.0; }
constexpr double rad_s_to_rpm(double omega) { return omega * 60.0 / (2.0 * 3.14159265358979323846); }

/// Eq. 15 (the paper's convention): Fr = sqrt(omega^2 D / (2 g)).
double froude(double omega, double drum_diameter, double gravity = 9.81);
/// Mellmann's convention: Fr_M = omega^2 R / g = omega^2 D / (2 g) = froude()^2.
double froude_mellmann(double omega, double drum_diameter, double gravity = 9.81);
/// Eq. 17 (Santos et al., with sphericity): Fr_c = 2 d_v phi / D, in the convention of eq. 15.
double critical_froude(double d_v, double sphericity, double drum_diameter);
/// Eq. 18: omega_c = sqrt(8 g / D^3) d_v phi, i.e. eq. 15 solved for omega at Fr = Fr_c.
double critical_omega(double d_v, double sphericity, double drum_diameter, double gravity = 9.81);

/// Mellmann's (2001) forms of transverse motion. Their Froude ranges overlap (they also depend
/// on fill degree and wall friction), see mellmann_ranges().
enum class DrumRegime { Slipping, Slumping, Rolling, Cascading, Cataracting, Centrifuging };
std::string_view to_string(DrumRegime r);

/// One of Mellmann's ranges on Fr_M = omega^2 R / g: lower <= Fr_M < upper.
struct MellmannRange {
  DrumRegime regime;
  double lower;
  double upper;  ///< +inf for centrifuging
};
/// slipping [0, 1e-4) (f < 0.1 and low wall friction), slumping [1e-5, 1e-3), rolling
/// [1e-4, 1e-2), cascading [1e-3, 1e-1), cataracting [0.1, 1), centrifuging [1, inf).
const std::vector<MellmannRange>& mellmann_ranges();

/// Every Mellmann regime whose range contains Fr_M (ascending order).
std::vector<DrumRegime> mellmann_candidates(double fr_mellmann);

/// One Mellmann regime for Fr_M: overlaps are split at the geometric mean of the overlap
/// (slumping|rolling at 10^-3.5, rolling|cascading at 10^-2.5); slipping is chosen only where
/// it is the sole candidate (Fr_M < 1e-5) or when `fill_below_0_1` says the fill degree is below
/// 0.1 (Mellmann's condition for slipping) and Fr_M < 1e-4.
DrumRegime mellmann_regime(double fr_mellmann, bool fill_below_0_1 = false);

/// The rolling-cascading transition of §5.2: the rotating speed against the critical speed of
/// eq. 18. Transitional inside [band_lo * omega_c, band_hi * omega_c]; centrifuging when
/// Fr_M >= 1 (no flowing layer left).
enum class DrumTransition { Rolling, Transitional, Cascading, Centrifuging };
std::string_view to_string(DrumTransition t);

struct DrumInput {
  double diameter = 0.0;    ///< [m] drum inner diameter D
  double d_v = 0.0;         ///< [m] volume-equivalent particle diameter
  double sphericity = 1.0;  ///< phi in (0, 1]
  double gravity = 9.81;    ///< [m/s^2]
  double band_lo = 0.5;     ///< transitional band, lower edge as a multiple of omega_c
  double band_hi = 2.0;     ///< transitional band, upper edge as a multiple of omega_c
  bool fill_below_0_1 = false;
  /// Throws std::invalid_argument naming the offending value.
  void validate() const;
};

struct DrumClassification {
  double omega = 0.0;  ///< [rad/s]
  double rpm = 0.0;
  double froude = 0.0;           ///< eq. 15
  double froude_mellmann = 0.0;  ///< Fr^2 = omega^2 R / g
  double froude_c = 0.0;         ///< eq. 17 (eq. 15 convention)
  double froude_c_mellmann = 0.0;
  double omega_c = 0.0;  ///< [rad/s] eq. 18
  double rpm_c = 0.0;
  double band_lo = 0.0;  ///< [rad/s]
  double band_hi = 0.0;  ///< [rad/s]
  DrumTransition transition = DrumTransition::Rolling;
  DrumRegime mellmann = DrumRegime::Rolling;
  std::vector<DrumRegime> mellmann_candidates;
};

/// Classify a drum at rotating speed omega [rad/s] (> 0). Throws std::invalid_argument.
DrumClassification classify_drum(double omega, const DrumInput& input);

}  // namespace fl::analysis
