// flowlayer campaign — the screening of a Plackett–Burman campaign (the paper's Appendix B,
// Tables B.1, B.2, Fig. B.2): per case and KPI, the main effect of every column of the 8-run
// matrix (the factors' columns and the unassigned ones) over the done runs and their repetitions,
// and its significance (analysis/calibration/main_effects.hpp); main_effects.csv and the
// report's section.
#pragma once

#include "analysis/calibration/main_effects.hpp"
#include "sim/campaign/campaign_file.hpp"
#include "sim/campaign/record.hpp"

#include <optional>
#include <string>
#include <vector>

namespace fl::sim::campaign {

struct Screening {
  std::string case_name, kpi;
  std::vector<std::size_t> columns;  ///< the matrix column of each effect, in the effects' order
  std::optional<calibration::MainEffects> effects;
  std::size_t runs = 0;  ///< design runs with at least one observation
  std::string note;      ///< why there are no effects (a level without an observation)
};

/// Throws fl::InputError when the campaign's design is not plackett_burman or a record's factor
/// values are none of its points. Failed runs and undefined KPIs are left out.
std::vector<Screening> screen(const Campaign& c, const std::vector<Record>& records, double alpha = 0.05);

/// One row per case, KPI and column: case, kpi, factor, column, assigned, effect, n_plus,
/// n_minus, method (t | lenth), se, dof, t, p, threshold, significant.
std::string main_effects_csv(const std::vector<Screening>& s);
/// A "## Main effects" section: the method, then per case and KPI the effects by |effect|.
std::string screening_markdown(const std::vector<Screening>& s);

}  // namespace fl::sim::campaign
