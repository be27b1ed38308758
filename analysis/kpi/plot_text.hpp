// flowlayer — what the plot scripts share inside analysis/kpi: numbers as script text and the
// head of a `flowlayer plot` script (the comment naming the input, script_head, the title).
#pragma once

#include "analysis/kpi/plot.hpp"

#include <filesystem>
#include <string>

namespace fl::kpi::detail {

/// %.9g, or NaN (the scripts' missing value) for a non-finite value.
std::string num(double v);
/// The head of a `flowlayer plot VERB` script in o.format (PNG when unset) with its title
/// (o.title, else `title`) as a gp_string, noenhanced.
std::string preamble(const std::string& verb, const std::filesystem::path& csv, const PlotOptions& o,
                     const std::string& title);

}  // namespace fl::kpi::detail
