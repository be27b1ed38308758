// flowlayer — the heap KPIs of the ledge test (static angle of repose, sAoR) and of the inclined
// surface test (Psi_1, Psi_3, and Psi_2 / Psi_max from the discharge history): paper §2.2, §3.2,
// §3.4, Tables 1, 2, 11, 12. From a frame stream or a run file to one result per run (the mean
// +- CI over runs is kpi::mean_ci). Lengths scale with the D50 of the run's own PSD (bins of
// 2 D50; the toe, plateau and tent tolerances; the gate). The surface line fits are
// analysis/heap.hpp; conventions and every open choice: doc/heap.md.
#pragma once

#include "analysis/frame.hpp"
#include "analysis/heap.hpp"
#include "analysis/kpi/measured.hpp"
#include "dem/factory.hpp"
#include "dem/setups/incline.hpp"
#include "dem/setups/ledge.hpp"

#include <cstddef>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace fl::kpi {

/// Mass-median diameter D50 of a discrete PSD: classes sorted by diameter, the cumulative mass
/// fraction at a class's diameter includes that class, and D50 is where the cumulative reaches
/// 50 %, interpolated linearly in diameter between class diameters (the smallest diameter when its
/// class alone holds 50 % or more). Fractions are normalised. For the paper's Table 4 PSD this is
/// 1.5213 mm (the paper's "D50 = 1.52 mm", Fig. 5). Throws std::invalid_argument for no classes,
/// mismatched sizes, a non-positive diameter, a negative fraction or fractions summing to 0.
double mass_median_diameter(std::span<const double> diameters, std::span<const double> mass_fractions);
double mass_median_diameter(const dem::Psd& psd);
double mass_median_diameter(const Psd& psd);  ///< datasets/measured/table4_psd.csv (load_psd)

// ---------------------------------------------------------------------------------------------
// Ledge test: sAoR

struct LedgeKpiOptions {
  double window_lo = 0.1, window_hi = 0.9;                     ///< fit window, fractions of back plate (0) -> ledge (1)
  std::optional<double> bin_width;                             ///< [m]; default 2 D50 of the run's PSD
  double max_speed = std::numeric_limits<double>::infinity();  ///< ignore faster particles [m/s]
};

struct LedgeKpi {
  std::string run;                  ///< the run's file or series (heap_run.hpp); empty from a frame
  double time = 0.0;                ///< of the frame used (the final state)
  std::size_t particles = 0;        ///< in that frame
  double d50 = 0.0;                 ///< [m] of the run's PSD
  analysis::SurfaceOptions window;  ///< the fit window (axis y, [lo, hi], bin width)
  analysis::HeapAngle fit;          ///< fit.angle_deg is the sAoR
  [[nodiscard]] double saor_deg() const { return fit.angle_deg; }
};

/// The sAoR of the final frame of a ledge run with parameters `p`. Throws std::invalid_argument
/// when fewer than two surface bins hold particles.
LedgeKpi ledge_kpi(const analysis::Frame& final_frame, const dem::LedgeParams& p, const LedgeKpiOptions& o);
/// From a run's files (our run file or another code's series): heap_run.hpp.

/// `kpi ledge --profile-out` CSV: the header, and the rows "run,s_m,top_m,fit_m" of one run's
/// fitted bins.
inline constexpr const char* kLedgeProfileHeader = "run,s_m,top_m,fit_m\n";
std::string ledge_profile_rows(const std::string& run, const LedgeKpi& k);

// ---------------------------------------------------------------------------------------------
// Inclined surface test: Psi_1, Psi_3, Psi_2, Psi_max

struct InclineKpiOptions {
  double psi3_fraction = 0.6;       ///< central fraction of the receiving bin for Psi_3 (Table 2)
  std::optional<double> bin_width;  ///< [m]; default 2 D50 of the run's PSD
  double initiation_fraction = 0.005, collapse_rate_fraction = 0.5;  ///< analysis::DischargeOptions
};

struct InclineKpi {
  std::string run;                          ///< the run's source name
  double rate = 0.0;                        ///< tilting rate of the run [deg/s]
  double d50 = 0.0;                         ///< [m] of the run's PSD
  double psi1 = 0.0, psi3 = 0.0;            ///< [deg]
  double psi1_time = 0.0, psi3_time = 0.0;  ///< of the frames used
  analysis::SurfaceOptions psi1_window, psi3_window;
  analysis::HeapAngle psi1_fit, psi3_fit;
  /// Discharge history: the mass past the gate (surface-frame x, two D50 past the Psi_1 heap's
  /// toe) per frame from the tilt start; heap_mass is the mass at the tilt start.
  double gate = 0.0, heap_mass = 0.0;
  std::vector<double> history_time, history_mass;
  analysis::DischargeAngles discharge;
  std::optional<analysis::PeakFlanks> psi3_peak;       ///< the Psi_3 window's surface is a tent
  std::optional<analysis::FallingFlank> psi3_falling;  ///< its flank from the highest bin on
  double psi3_peak_fraction = 0.0;                     ///< where that bin lies along the receiving bin (0..1)
  /// `kpi incline --profile-out` rows (kInclineProfileHeader): both surfaces, fit windows, lines.
  std::string profile_rows;
};

inline constexpr const char* kInclineProfileHeader = "run,kpi,time_s,s_m,top_m,in_fit,fit_m\n";

/// The incline KPIs of one run, frame by frame: Psi_1 from the frame written at the tilt start,
/// the discharge history from every frame from then on, Psi_3 from the last frame. `source`
/// names the run in errors and in the profile rows.
class InclineKpiAnalysis {
 public:
  InclineKpiAnalysis(const dem::InclineParams& p, const InclineKpiOptions& o, std::string source);
  /// Frames in time order. Throws fl::InputError (naming the source) when the Psi_1 surface
  /// cannot be fitted.
  void add(const analysis::Frame& frame);
  /// Throws fl::InputError naming the source when no frame was added, none was at the tilt start,
  /// or the receiving bin holds no surface to fit.
  [[nodiscard]] InclineKpi finish() const;

 private:
  dem::InclineParams p_;
  InclineKpiOptions o_;
  std::string source_;
  double bin_ = 0.0;
  analysis::Frame before_tilt_, last_;
  bool have_before_ = false, any_ = false;
  InclineKpi k_;
  std::optional<double> gate_;
};

/// From a run's files (our run file or another code's series): heap_run.hpp.

}  // namespace fl::kpi
