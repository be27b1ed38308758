// flowlayer campaign — the record of one run (DIR/runs/ID/record.json): what was run (run id,
// case, setup hash, factor values, seed), with what (the provenance of its last execution:
// command, flowlayer version and commit, threads, pair kernel, compile flags, -march=native, time
// step, host, start date; sim/provenance.hpp), how it went (status, wall time, simulated time, the error of a failed
// run) and its KPIs. Small, committed with the campaign; the run file itself is not.
#pragma once

#include "analysis/io/provenance.hpp"
#include "sim/campaign/task.hpp"

#include <filesystem>
#include <map>
#include <optional>
#include <string>

namespace fl::sim::campaign {

struct Record {
  std::string run_id, case_name, setup_hash;
  std::map<std::string, double> factors;
  std::uint64_t seed = 0;
  /// The last execution's (a run that failed before it started: the build, command, host and
  /// date only). Records written before the full provenance lack its newer fields: defaults.
  io::Provenance provenance;
  std::string status;   ///< "done" or "failed"
  std::string error;    ///< a failed run's message
  double wall_s = 0.0;  ///< summed over the executions that made the run (resumes included)
  int executions = 0;   ///< processes that worked on the run (1 + the resumes)
  double simulated_s = 0.0;
  std::map<std::string, double> kpis;
  std::string finished_utc;  ///< ISO 8601
};

/// The record of a task before it ran.
Record record_for(const Task& t);
void write_record(const std::filesystem::path& run_dir, const Record& r);
/// nullopt when run_dir/record.json does not exist; fl::InputError when it is malformed.
std::optional<Record> read_record(const std::filesystem::path& run_dir);

}  // namespace fl::sim::campaign
