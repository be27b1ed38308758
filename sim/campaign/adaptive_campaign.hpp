// flowlayer campaign — the directory side of an adaptive design: the points DIR holds so far,
// the records of its runs and the measured targets of the design's KPIs. campaign run and
// campaign propose build each step from these (doc/campaigns.md, "Adaptive designs").
#pragma once

#include "sim/campaign/calibrate.hpp"
#include "sim/campaign/campaign_file.hpp"
#include "sim/campaign/record.hpp"

#include <filesystem>
#include <vector>

namespace fl::sim::campaign {

/// The distinct factor values of DIR's prepared runs, in the order of DIR/ids.txt (the design's
/// point order); empty when DIR is not prepared.
std::vector<DesignPoint> prepared_points(const std::filesystem::path& dir);

/// The records of DIR's runs in ids.txt order (runs without one left out).
std::vector<Record> directory_records(const std::filesystem::path& dir);

/// targets_from the design's measured file, for the design's KPIs only.
std::vector<Target> adaptive_targets(const Campaign& c, const std::filesystem::path& dir,
                                     const std::vector<Record>& records);

/// The campaign with its points: DIR's when it holds more than the initial design (a resumed
/// campaign), else the initial design. DIR's points must begin with the initial design
/// (fl::InputError otherwise: another campaign's directory).
Campaign with_prepared_points(Campaign c, const std::filesystem::path& dir);

}  // namespace fl::sim::campaign
