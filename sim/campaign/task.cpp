#include "sim/campaign/task.hpp"

#include "analysis/diagnose/drum_observables.hpp"

#include "analysis/io/error.hpp"
#include "sim/campaign/campaign_file.hpp"
#include "sim/campaign/json_file.hpp"
#include "sim/setup_io.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <nlohmann/json.hpp>

namespace fl::sim::campaign {

namespace fs = std::filesystem;
using nlohmann::json;

std::string text_hash(const std::string& text) { return fmt::format("{:016x}", fnv1a64(text)); }

void write_task(const fs::path& run_dir, const Task& t) {
  fs::create_directories(run_dir);
  write_text_atomic(run_dir / "setup.toml", t.setup_toml);
  const json j = {{"format", "flowlayer-campaign-task"},
                  {"version", 1},
                  {"run_id", t.id},
                  {"case", t.case_name},
                  {"setup_hash", text_hash(t.setup_toml)},
                  {"factors", t.factors},
                  {"seed", t.seed},
                  {"kpis", t.kpis},
                  {"frame_interval", t.frame_interval},
                  {"skip", t.skip},
                  {"checkpoint_every", t.checkpoint_every},
                  {"keep_run_file", t.keep_run_file}};
  write_text_atomic(run_dir / "task.json", j.dump(2) + "\n");
}

Task read_task(const fs::path& run_dir) {
  const fs::path file = run_dir / "task.json";
  const json j = read_json(file, "flowlayer-campaign-task");
  const std::string f = file.string();
  Task t;
  t.id = json_get<std::string>(j, "run_id", f);
  t.case_name = json_get<std::string>(j, "case", f);
  t.factors = json_get<std::map<std::string, double>>(j, "factors", f);
  t.seed = json_get<std::uint64_t>(j, "seed", f);
  t.kpis = json_get<std::vector<std::string>>(j, "kpis", f);
  t.frame_interval = json_get<double>(j, "frame_interval", f);
  t.skip = json_get<double>(j, "skip", f);
  t.checkpoint_every = json_get<double>(j, "checkpoint_every", f);
  t.keep_run_file = json_get<bool>(j, "keep_run_file", f);
  t.setup_toml = sim::read_text_file(run_dir / "setup.toml");
  const std::string hash = json_get<std::string>(j, "setup_hash", f);
  if (hash != text_hash(t.setup_toml))
    throw InputError((run_dir / "setup.toml").string(), 0, "setup_hash",
                     "the setup file was changed after the task was written", hash);
  return t;
}

std::vector<std::string> kpi_names(SetupKind kind) {
  switch (kind) {
    case SetupKind::Drum: {
      std::vector<std::string> names;  // coi, daor, then the fields diagnose compares
      for (const auto& o : diagnose::drum_observable_info()) names.push_back(o.name);
      return names;
    }
    case SetupKind::Ledge:
      return {"saor"};
    case SetupKind::Incline:
      return {"psi1", "psi2", "psi3", "psimax"};
  }
  return {};
}

void check_kpis(SetupKind kind, const std::vector<std::string>& kpis, const std::string& where) {
  const auto names = kpi_names(kind);
  for (const auto& k : kpis) {
    if (std::find(names.begin(), names.end(), k) == names.end())
      throw InputError(where, 0, "kpis",
                       fmt::format("is not a KPI of the {} (choose from {})", to_string(kind), fmt::join(names, ", ")),
                       k);
  }
  if (kpis.empty()) throw InputError(where, 0, "kpis", "names no KPI");
}

}  // namespace fl::sim::campaign
