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

/// A Slurm time limit in seconds ("MM", "MM:SS", "HH:MM:SS", "D-HH", "D-HH:MM", "D-HH:MM:SS");
/// -1 for "UNLIMITED" or "INFINITE". An `fl::InputError` (key `--time`) for anything else.
long slurm_time_seconds(const std::string& limit);

/// The shortest time limit the script accepts: USR1 comes 120 s before the limit, so a task
/// needs more than that to make progress between requeues.
inline constexpr long kMinSlurmTimeS = 300;

/// An `fl::InputError` for a time limit under kMinSlurmTimeS or not a Slurm time, or a negative
/// --max-parallel.
void check_slurm_options(const SlurmOptions& o);

/// The sbatch script for the `runs` runs of `dir`, run with `exe` (check_slurm_options first).
std::string slurm_script(const std::filesystem::path& dir, std::size_t runs, const std::filesystem::path& exe,
                         const SlurmOptions& o);

/// A word quoted for the shell (single quotes; ' written as '\'').
std::string shell_quote(const std::string& s);

}  // namespace fl::sim::campaign
