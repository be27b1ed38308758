// flowlayer campaign — the local runner: a campaign directory holds one folder per run
// (runs/ID: task.json, setup.toml, and once done record.json); `run` keeps up to `workers`
// one-thread `flowlayer campaign exec DIR ID` processes busy until every run has a record.
//
// Resumable: a run is done when its record exists; a run whose process was stopped (the runner
// killed, even with SIGKILL: its workers get SIGTERM from the kernel and write a checkpoint, or a
// batch scheduler's time limit) continues from its checkpoint on the next `run`; a run without
// checkpoint starts anew. One runner per directory (a lock). SIGINT/SIGTERM to the runner stop
// its workers with a checkpoint each.
#pragma once

#include "sim/campaign/task.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace fl::sim::campaign {

/// Write every task into DIR/runs/ID and the run list DIR/ids.txt (one id per line, the order of
/// `tasks`, which a Slurm array indexes). A task already there must be the same task (same
/// setup hash and factors): fl::InputError otherwise (DIR holds another campaign).
void prepare(const std::filesystem::path& dir, const std::vector<Task>& tasks);
/// prepare's check alone, writing nothing: each task already in DIR must be the same task.
/// Returns the ids of the tasks not in DIR.
std::vector<std::string> check_prepared(const std::filesystem::path& dir, const std::vector<Task>& tasks);

/// The run ids of DIR in order (DIR/ids.txt).
std::vector<std::string> run_ids(const std::filesystem::path& dir);

struct RunnerOptions {
  int workers = 0;                    ///< 0: one per core
  std::filesystem::path exe;          ///< the flowlayer executable (default: this process's)
  bool retry_failed = false;          ///< run again the runs whose record says failed
  int max_interruptions_per_run = 3;  ///< a worker stopped this often by others is left pending
  bool quiet = false;
};

struct RunnerResult {
  int done = 0, failed = 0, pending = 0;
  bool interrupted = false;  ///< the runner itself was stopped (SIGINT/SIGTERM)
};

RunnerResult run_campaign(const std::filesystem::path& dir, const RunnerOptions& o);

struct Status {
  int total = 0, done = 0, failed = 0, resumable = 0, not_started = 0;
};
Status campaign_status(const std::filesystem::path& dir);

}  // namespace fl::sim::campaign
