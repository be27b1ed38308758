#include "sim/campaign/slurm.hpp"

#include "analysis/io/error.hpp"

#include <fmt/format.h>

#include <array>
#include <cstddef>
#include <string>

namespace fl::sim::campaign {

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

long slurm_time_seconds(const std::string& limit) {
  if (limit == "UNLIMITED" || limit == "INFINITE") return -1;
  const auto bad = [&] {
    return InputError("command line", 0, "--time", "is not a Slurm time (MM, MM:SS, HH:MM:SS, D-HH[:MM[:SS]])", limit);
  };
  std::string rest = limit;
  long days = -1;
  if (const auto dash = rest.find('-'); dash != std::string::npos) {
    const std::string d = rest.substr(0, dash);
    if (d.empty() || d.size() > 6 || d.find_first_not_of("0123456789") != std::string::npos) throw bad();
    days = std::stol(d);
    rest = rest.substr(dash + 1);
  }
  std::array<long, 3> f{};
  std::size_t n = 0;
  for (std::size_t at = 0;;) {
    const std::size_t colon = rest.find(':', at);
    const std::string part = rest.substr(at, colon == std::string::npos ? std::string::npos : colon - at);
    if (n == f.size() || part.empty() || part.size() > 6 || part.find_first_not_of("0123456789") != std::string::npos)
      throw bad();
    f[n++] = std::stol(part);
    if (colon == std::string::npos) break;
    at = colon + 1;
  }
  if (days >= 0) {  // D-HH, D-HH:MM, D-HH:MM:SS
    const long h = f[0], m = n > 1 ? f[1] : 0, sec = n > 2 ? f[2] : 0;
    return ((days * 24 + h) * 60 + m) * 60 + sec;
  }
  if (n == 1) return f[0] * 60;           // MM
  if (n == 2) return f[0] * 60 + f[1];    // MM:SS
  return (f[0] * 60 + f[1]) * 60 + f[2];  // HH:MM:SS
}

void check_slurm_options(const SlurmOptions& o) {
  if (o.max_parallel < 0)
    throw InputError("command line", 0, "--max-parallel", "must be >= 0", std::to_string(o.max_parallel));
  if (const long t = slurm_time_seconds(o.time_limit); t >= 0 && t < kMinSlurmTimeS)
    throw InputError("command line", 0, "--time",
                     fmt::format("must be at least {} s: Slurm warns 120 s before the limit and the task requeues "
                                 "itself, so a shorter limit makes no progress",
                                 kMinSlurmTimeS),
                     o.time_limit);
}

std::string slurm_script(const std::filesystem::path& dir, std::size_t runs, const std::filesystem::path& exe,
                         const SlurmOptions& o) {
  check_slurm_options(o);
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
