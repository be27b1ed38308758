// flowlayer campaign — execute one prepared run (DIR/runs/ID): simulate its setup through the
// driver on one thread, resuming from its checkpoint when one is there, take its KPIs from the
// run file and write its record. What a local worker and a Slurm array task both run
// (`flowlayer campaign exec DIR ID`).
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace fl::sim::campaign {

struct ExecResult {
  enum class End { Done, AlreadyDone, Failed, Interrupted };
  End end = End::Done;
  int exit_code = 0;  ///< 0 done, 1 failed, 128 + signal when interrupted (checkpoint written)
};

/// `command` is stored in the record (how to re-run this step).
ExecResult execute(const std::filesystem::path& run_dir, const std::string& command);

/// The KPIs `names` of a complete run file of `kind` ("drum", "ledge", "incline").
std::map<std::string, double> run_kpis(const std::filesystem::path& run_file, const std::string& kind,
                                       const std::vector<std::string>& names);

}  // namespace fl::sim::campaign
