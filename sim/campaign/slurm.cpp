#include "sim/campaign/slurm.hpp"

#include <fmt/format.h>

namespace fl::sim::campaign {

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string slurm_script(const std::filesystem::path& dir, std::size_t runs, const std::filesystem::path& exe,
                         const SlurmOptions& o) {
  const std::string d = std::filesystem::absolute(dir).lexically_normal().string();
  std::string s = "#!/bin/bash\n";
  s += "# flowlayer campaign: one array task per run of the prepared campaign directory below; each\n";
  s += "# task runs `flowlayer campaign exec DIR ID` for the id on line SLURM_ARRAY_TASK_ID of ids.txt.\n";
  s += "# USR1 from Slurm 120 s before the time limit: the run writes a checkpoint and the task requeues\n";
  s += "# itself, continuing from it. TERM (scancel, the limit): the run writes a checkpoint and the task\n";
  s += "# ends; sbatch of this script again continues it. Records: DIR/runs/ID/record.json.\n";
  s += fmt::format("#SBATCH --job-name={}\n", o.job_name);
  s += fmt::format("#SBATCH --array=1-{}{}\n", runs, o.max_parallel > 0 ? fmt::format("%{}", o.max_parallel) : "");
  s += "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n";
  s += fmt::format("#SBATCH --time={}\n", o.time_limit);
  if (!o.partition.empty()) s += fmt::format("#SBATCH --partition={}\n", o.partition);
  s += "#SBATCH --signal=B:USR1@120\n#SBATCH --requeue\n#SBATCH --open-mode=append\n";
  s += fmt::format("#SBATCH --output={}/runs/slurm-%A_%a.out\n", d);
  s += "set -euo pipefail\n";
  s += fmt::format("dir={}\n", shell_quote(d));
  s += "id=$(sed -n \"${SLURM_ARRAY_TASK_ID}p\" \"$dir/ids.txt\")\n";
  s += "[ -n \"$id\" ] || { echo \"no run for array task ${SLURM_ARRAY_TASK_ID}\" >&2; exit 2; }\n";
  s += "export OMP_NUM_THREADS=1\n";
  s += "warned=0\nrun=\n";
  s += "trap 'warned=1; [ -z \"$run\" ] || kill -TERM \"$run\" 2>/dev/null || true' USR1\n";
  s += "trap '[ -z \"$run\" ] || kill -TERM \"$run\" 2>/dev/null || true' TERM INT\n";
  s += fmt::format("{} campaign exec \"$dir\" \"$id\" &\n", shell_quote(std::filesystem::absolute(exe).string()));
  s += "run=$!\n";
  s += "while kill -0 \"$run\" 2>/dev/null; do wait \"$run\" || true; done\n";
  s += "rc=0\nwait \"$run\" || rc=$?\n";
  s += "if [ \"$warned\" = 1 ] && [ ! -e \"$dir/runs/$id/record.json\" ]; then\n";
  s += "  echo \"run $id: time limit near, checkpoint written; requeued to continue from it\" >&2\n";
  s += "  scontrol requeue \"$SLURM_JOB_ID\"\n";
  s += "  exit 0\n";
  s += "fi\n";
  s += "exit \"$rc\"\n";
  return s;
}

}  // namespace fl::sim::campaign
