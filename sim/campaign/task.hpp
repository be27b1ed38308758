// flowlayer campaign — one run of a campaign as the runner hands it to `campaign exec`: the
// resolved setup, the seed, the factor values that made it, the KPIs to compute and how frames
// are taken. Stored as DIR/runs/ID/task.json (+ setup.toml) when a campaign is prepared, so a
// run can be executed (or resumed) by any process on any machine that sees DIR: a local worker
// or a Slurm array task.
#pragma once

#include "sim/setup.hpp"

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace fl::sim::campaign {

struct Task {
  std::string id;                         ///< stable run id (a file-name-safe word)
  std::string case_name;                  ///< the campaign case it belongs to
  std::string setup_toml;                 ///< the resolved setup (kind, every parameter, the seed)
  std::map<std::string, double> factors;  ///< design factor -> value
  std::uint64_t seed = 1;
  std::vector<std::string> kpis;   ///< drum: coi, daor; ledge: saor; incline: psi1, psi2, psi3, psimax
  double frame_interval = 0.05;    ///< [s]
  double skip = 0.25;              ///< [s] drum: frames from this long after the rotation starts
  double checkpoint_every = 0.25;  ///< [s] of simulated time
  bool keep_run_file = false;      ///< keep runs/ID/run.h5 after the KPIs are taken
};

/// fnv1a64 of the text as 16 hex digits: the setup's identity in tasks and records.
std::string text_hash(const std::string& text);

/// task.json (and setup.toml beside it) written atomically into `run_dir`.
void write_task(const std::filesystem::path& run_dir, const Task& t);
/// Read run_dir/task.json and run_dir/setup.toml; fl::InputError naming the file and field.
Task read_task(const std::filesystem::path& run_dir);

/// The KPIs a setup kind can give, and the check that a task asks only for those.
std::vector<std::string> kpi_names(SetupKind kind);
void check_kpis(SetupKind kind, const std::vector<std::string>& kpis, const std::string& where);

}  // namespace fl::sim::campaign
