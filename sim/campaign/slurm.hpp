// flowlayer campaign — a Slurm job array for a prepared campaign directory: one array task per
// run, each `flowlayer campaign exec DIR ID` on one CPU (the id is line SLURM_ARRAY_TASK_ID of
// DIR/ids.txt). Slurm sends the batch shell USR1 two minutes before the time limit
// (`--signal=B:USR1@120`): the shell passes the run SIGTERM, the run writes a checkpoint, and
// the task requeues itself (`scontrol requeue`), continuing from the checkpoint. SIGTERM itself
// (scancel, the limit reached) is passed on the same way and the task ends; submitting the same
// script again continues every unfinished run and leaves the finished ones. The records are the
// local runner's.
#pragma once

#include <filesystem>
#include <string>

namespace fl::sim::campaign {

struct SlurmOptions {
  std::string job_name = "flowlayer";
  std::string time_limit = "24:00:00";  ///< #SBATCH --time
  std::string partition;                ///< empty: the cluster's default
  int max_parallel = 0;                 ///< %N on the array (0: no limit)
};

/// The sbatch script for the `runs` runs of `dir`, run with `exe`.
std::string slurm_script(const std::filesystem::path& dir, std::size_t runs, const std::filesystem::path& exe,
                         const SlurmOptions& o);

/// A word quoted for the shell (single quotes; ' written as '\'').
std::string shell_quote(const std::string& s);

}  // namespace fl::sim::campaign
