#include "sim/campaign/record.hpp"

#include "sim/campaign/json_file.hpp"

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

namespace fl::sim::campaign {

namespace fs = std::filesystem;
using nlohmann::json;

std::string flowlayer_version() { return FLOWLAYER_VERSION; }
std::string flowlayer_commit() { return FLOWLAYER_COMMIT; }

Record record_for(const Task& t) {
  Record r;
  r.run_id = t.id;
  r.case_name = t.case_name;
  r.setup_hash = text_hash(t.setup_toml);
  r.factors = t.factors;
  r.seed = t.seed;
  r.version = flowlayer_version();
  r.commit = flowlayer_commit();
  return r;
}

namespace {

/// NaN (an undefined KPI) is written as null and read back as NaN.
json numbers(const std::map<std::string, double>& m) {
  json j = json::object();
  for (const auto& [k, v] : m) j[k] = std::isfinite(v) ? json(v) : json(nullptr);
  return j;
}

std::map<std::string, double> numbers(const json& j, const char* key, const std::string& file) {
  if (!j.contains(key) || !j.at(key).is_object()) throw InputError(file, 0, key, "is missing or not an object");
  std::map<std::string, double> out;
  for (const auto& [k, v] : j.at(key).items()) {
    if (v.is_null()) {
      out[k] = std::numeric_limits<double>::quiet_NaN();
    } else if (v.is_number()) {
      out[k] = v.get<double>();
    } else {
      throw InputError(file, 0, std::string(key) + "." + k, "is not a number or null", v.dump());
    }
  }
  return out;
}

}  // namespace

void write_record(const fs::path& run_dir, const Record& r) {
  const json j = {{"format", "flowlayer-campaign-record"},
                  {"version", 1},
                  {"run_id", r.run_id},
                  {"case", r.case_name},
                  {"setup_hash", r.setup_hash},
                  {"factors", r.factors},
                  {"seed", r.seed},
                  {"command", r.command},
                  {"flowlayer_version", r.version},
                  {"flowlayer_commit", r.commit},
                  {"threads", r.threads},
                  {"status", r.status},
                  {"error", r.error},
                  {"wall_s", r.wall_s},
                  {"executions", r.executions},
                  {"simulated_s", r.simulated_s},
                  {"kpis", numbers(r.kpis)},
                  {"finished_utc", r.finished_utc}};
  write_text_atomic(run_dir / "record.json", j.dump(2) + "\n");
}

std::optional<Record> read_record(const fs::path& run_dir) {
  const fs::path file = run_dir / "record.json";
  if (!fs::exists(file)) return std::nullopt;
  const json j = read_json(file, "flowlayer-campaign-record");
  const std::string f = file.string();
  Record r;
  r.run_id = json_get<std::string>(j, "run_id", f);
  r.case_name = json_get<std::string>(j, "case", f);
  r.setup_hash = json_get<std::string>(j, "setup_hash", f);
  r.factors = json_get<std::map<std::string, double>>(j, "factors", f);
  r.seed = json_get<std::uint64_t>(j, "seed", f);
  r.command = json_get<std::string>(j, "command", f);
  r.version = json_get<std::string>(j, "flowlayer_version", f);
  r.commit = json_get<std::string>(j, "flowlayer_commit", f);
  r.threads = json_get<int>(j, "threads", f);
  r.status = json_get<std::string>(j, "status", f);
  r.error = json_get<std::string>(j, "error", f);
  r.wall_s = json_get<double>(j, "wall_s", f);
  r.executions = json_get<int>(j, "executions", f);
  r.simulated_s = json_get<double>(j, "simulated_s", f);
  r.kpis = numbers(j, "kpis", f);
  r.finished_utc = json_get<std::string>(j, "finished_utc", f);
  if (r.status != "done" && r.status != "failed") throw InputError(f, 0, "status", "is not done or failed", r.status);
  return r;
}

}  // namespace fl::sim::campaign
