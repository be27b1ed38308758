// flowlayer campaign — the tables of a campaign's records: runs.csv (one row per run: run id,
// case, status, each factor, seed, each KPI) and summary.csv (per case and factor combination:
// the number of done runs and each KPI's mean with its 95 % CI over the repetitions).
#pragma once

#include "sim/campaign/record.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace fl::sim::campaign {

/// The records of DIR in run order; runs without a record are skipped (counted in `missing`).
std::vector<Record> load_records(const std::filesystem::path& dir, std::size_t* missing = nullptr);

std::string runs_csv(const std::vector<Record>& records);
std::string summary_csv(const std::vector<Record>& records);

}  // namespace fl::sim::campaign
