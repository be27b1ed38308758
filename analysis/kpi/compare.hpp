// flowlayer — the comparison table of simulated KPIs with measured / reference values that every
// `flowlayer kpi` verb prints (drum, ledge, incline): the simulated mean +- 95 % CI beside the
// measured mean +- CI, with the paper's criteria (doc/kpi.md "Statistics"): the relative error
// (validated below 5 %, Table 12), the relative error accounting for the CIs (Table 12) and the
// Table 11 agreement (within the measured CI, or CI overlap).
#pragma once

#include "analysis/kpi/measured.hpp"
#include "analysis/kpi/stats.hpp"

#include <optional>
#include <string>

namespace fl::kpi {

/// "mean ± half" with `prec` significant digits for the mean and `half_prec` for the half-width;
/// the mean alone without a half-width; "undefined" for a non-finite number.
std::string format_ci(double mean, std::optional<double> half, int prec = 4, int half_prec = 2);

/// The lines above a comparison table: "compared with FILE (provenance)" and the column names.
std::string comparison_header(const std::string& file, const MeasuredData& data);

/// One row of the table: `label`, the simulated mean ± CI and the measured entry's mean ± CI
/// (4 significant digits, half-widths 3), the
/// relative error, the relative error accounting for the CIs and the Table 11 verdict ("; < 5 %"
/// when the relative error is below the validation tolerance). A second line follows when the
/// entry is marked uncertain.
std::string comparison_row(const std::string& label, const MeanCI& simulated, const MeasuredKpi& measured);

/// A row saying that the file holds no entry for `label` (`why` says what was looked for).
std::string comparison_missing(const std::string& label, const std::string& why);

}  // namespace fl::kpi
